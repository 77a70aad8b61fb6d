"""The coefficient table: Table 1 values, units checked, errors name the field."""

import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_table
from ptetc_fdm.errors import ConfigError


def test_table1_values():
    p = load_params()
    assert (p.m, p.b, p.cbar, p.S, p.g, p.rho) == (20.64, 1.96, 0.76, 1.37, 9.8, 1.29)
    assert (p.Jx, p.Jy, p.Jz, p.Jxz) == (1.607, 7.51, 7.18, 0.59)
    assert (p.Clp, p.Cmq, p.Cnp, p.Clr, p.Cnr) == (-0.213, -3.449, -0.151, 0.114, -0.195)
    assert p.nondim_rates == 0.0


def test_rate_convention_override():
    assert load_params(rate_convention="nondimensional").nondim_rates == 1.0


def corrupt(tmp_path, old, new):
    text = coefficient_file().read_text()
    assert old in text
    path = tmp_path / "coefficients.yaml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old,new,field", [
    ("m: {value: 20.64, unit: kg", "m: {value: heavy, unit: kg", "mass.m.value"),
    ("b: {value: 1.96, unit: m,", "b: {value: 1.96, unit: ft,", "geometry.b.unit"),
    ("rate_convention: per_rad_s", "rate_convention: sideways", "rate_convention"),
    ("  Cn_dr:", "  Cn_dx:", "aero.Cn_dx"),
])
def test_bad_table(tmp_path, old, new, field):
    with pytest.raises(ConfigError) as info:
        load_table(corrupt(tmp_path, old, new))
    assert info.value.field == field
