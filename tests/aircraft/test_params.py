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


@pytest.mark.parametrize("old,new,field,reason", [
    ("rate_convention: per_rad_s", "rate_convention: per_rad_s\ncolour: red", "colour", "unknown key; one of name"),
    ("m: {value: 20.64,", "m: {value: 20.64, scale: 2,", "mass.m.scale", "unknown key (value, unit, source)"),
    ("name: ptetc_uav", "name: [ptetc_uav]", "name", "must be a string"),
])
def test_unknown_keys_refused_as_in_a_scenario(tmp_path, old, new, field, reason):
    """Before: a top-level key or an entry key that is not the table's was ignored."""
    with pytest.raises(ConfigError) as info:
        load_table(corrupt(tmp_path, old, new))
    assert [(e.field, reason in e.reason) for e in info.value.errors] == [(field, True)]


@pytest.mark.parametrize("old,new,field,reason", [
    ("m: {value: 20.64,", "m: {value: -20.64,", "mass.m.value", "must be > 0"),
    ("m: {value: 20.64,", "m: {value: 0,", "mass.m.value", "must be > 0"),
    ("S: {value: 1.37,", "S: {value: 0.0,", "geometry.S.value", "must be > 0"),
    ("rho: {value: 1.29,", "rho: {value: -1.29,", "environment.rho.value", "must be > 0"),
    ("Jxz: {value: 0.59,", "Jxz: {value: 5.0,", "mass", "not positive definite"),
    ("Jy: {value: 7.51,", "Jy: {value: -7.51,", "mass", "not positive definite"),
    ("Cmq: {value: -3.449,", "Cmq: {value: .nan,", "aero.Cmq.value", "not a finite number"),
    ("Clp: {value: -0.213,", "Clp: {value: -.inf,", "aero.Clp.value", "not a finite number"),
    ("CD0: {value: 0.5,", "CD0: {value: 1e308,", "aero.CD0.value", "magnitude above"),
    ("CL0: {value: 0.1,", "CL0: {value: true,", "aero.CL0.value", "must be a number"),
])
def test_physically_impossible_or_non_finite_refused(tmp_path, old, new, field, reason):
    with pytest.raises(ConfigError) as info:
        load_params(corrupt(tmp_path, old, new))
    assert info.value.field == field and reason in info.value.reason


def test_every_problem_of_the_table_reported(tmp_path):
    path = corrupt(tmp_path, "CD0: {value: 0.5,", "CD0: {value: .nan,")
    path.write_text(path.read_text().replace("cbar: {value: 0.76, unit: m,", "cbar: {value: 0.76, unit: ft,")
                    .replace("  Cn_dr:", "  Cn_dx:"))
    with pytest.raises(ConfigError) as info:
        load_table(path)
    assert [e.field for e in info.value.errors] == [
        "geometry.cbar.unit", "aero.Cn_dx", "aero.CD0.value", "aero.Cn_dr"]


@pytest.mark.parametrize("text,reason", [
    ("", "is empty"), ("- 1\n", "got a list"), ("m: [\n", "YAML syntax error"),
])
def test_unusable_table_file(tmp_path, text, reason):
    path = tmp_path / "coefficients.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_table(path)
    assert reason in info.value.reason
