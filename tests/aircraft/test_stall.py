"""The blended lift and the drag polar of Beard and McLain eq. (4.9)-(4.11)."""

import math

import numpy as np
import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_stall, load_table
from ptetc_fdm.aircraft.stall import blended_lift, blending, polar_drag
from ptetc_fdm.errors import ConfigError

AEROSONDE = coefficient_file("aerosonde")


def test_blending_is_linear_below_stall_and_a_flat_plate_beyond():
    p, st = load_params(AEROSONDE), load_stall(AEROSONDE)
    small = np.linspace(-0.2, 0.2, 9)
    assert np.all(blending(small, st) < 1e-5)
    assert np.allclose(blended_lift(small, p.CL0, p.CLalpha, st), p.CL0 + p.CLalpha * small, atol=1e-4)
    big = np.array([-1.2, -0.8, 0.8, 1.2])
    assert np.all(blending(big, st) > 1.0 - 1e-6)
    plate = 2 * np.sign(big) * np.sin(big) ** 2 * np.cos(big)
    assert np.allclose(blended_lift(big, p.CL0, p.CLalpha, st), plate, atol=1e-5)
    assert blending(st.alpha0, st) == pytest.approx(0.5, abs=1e-6)       # halfway at the stall angle


def test_lift_peaks_at_stall_and_drag_is_the_polar():
    p, st = load_params(AEROSONDE), load_stall(AEROSONDE)
    a = np.linspace(0.0, 1.0, 1001)
    cl = blended_lift(a, p.CL0, p.CLalpha, st)
    assert st.alpha0 - 0.1 < a[np.argmax(cl)] < st.alpha0           # 2.42 at 0.41 rad: sigma turns before alpha0
    assert blended_lift(st.alpha0 + 0.05, p.CL0, p.CLalpha, st) < 0.5 * cl.max()   # the abrupt stall
    ar = p.b ** 2 / p.S
    assert polar_drag(0.05, p.CL0, p.CLalpha, p.S, p.b, st) == pytest.approx(
        st.CD_p + (p.CL0 + p.CLalpha * 0.05) ** 2 / (math.pi * st.e * ar))


@pytest.mark.parametrize("old,new,field", [
    ("alpha0: {value: 0.47, unit: rad", "alpha0: {value: 2.0, unit: rad", "stall.alpha0.value"),
    ("  M: {value: 50.0,", "  M: {value: -50.0,", "stall.M.value"),
    ("e: {value: 0.9, unit: \"1\", source: supplement e}", "e: {value: 1.5, unit: \"1\", source: s}", "stall.e.value"),
])
def test_bad_stall_refused(tmp_path, old, new, field):
    text = AEROSONDE.read_text()
    assert old in text
    path = tmp_path / "coefficients.yaml"
    path.write_text(text.replace(old, new))
    with pytest.raises(ConfigError) as info:
        load_table(path)
    assert field in [e.field for e in info.value.errors]
