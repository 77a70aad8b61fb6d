"""The mismatch section: the controller's copy of the aircraft changes, the plant's does not."""

from __future__ import annotations

import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_params
from ptetc_fdm.cli import main
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.sim import runner

MISMATCH = {"mass": 1.1, "inertia": 0.8, "coefficients": {"CD0": 1.2, "Cm_de": 0.7}}


@pytest.mark.parametrize("law", ["ptetc", "baseline"])
def test_mismatch_scales_the_controllers_params_only(law):
    base = schema.load("scenarios/paper.yaml")
    exact = runner.build(base, plant="analytic", law=law)
    off = runner.build(base.with_changes({"mismatch": MISMATCH}), plant="analytic", law=law)
    true = load_params(coefficient_file("ptetc_uav"))
    # the plant side: the same parameters as without mismatch (and as the file)
    assert off.params == exact.params == true
    assert exact.controller.aircraft == true
    ctrl = off.controller.aircraft
    assert ctrl.m == pytest.approx(1.1 * true.m) and ctrl.Jxz == pytest.approx(0.8 * true.Jxz)
    assert ctrl.Jy == pytest.approx(0.8 * true.Jy)
    assert ctrl.CD0 == pytest.approx(1.2 * true.CD0) and ctrl.Cm_de == pytest.approx(0.7 * true.Cm_de)
    changed = {f for f in true._fields if getattr(ctrl, f) != getattr(true, f)}
    assert changed == {"m", "Jx", "Jy", "Jz", "Jxz", "CD0", "Cm_de"}


def test_mismatch_changes_the_flight(tmp_path):
    """A run with the mismatch flies differently (the controller's commands change)."""
    from ptetc_fdm import api

    base = schema.load("scenarios/paper.yaml").with_changes({"duration_s": 0.05, "plant": "analytic"})
    a = api.simulate(base)
    b = api.simulate(base.with_changes({"mismatch": MISMATCH}))
    assert (a.log["T_cmd_N"] != b.log["T_cmd_N"]).any()
    assert (a.log.loc[0, ["x_m", "V_mps"]] == b.log.loc[0, ["x_m", "V_mps"]]).all()   # the same start


@pytest.mark.parametrize("value, reason", [
    ({"mass": 0.0}, "greater than 0"),
    ({"mass": True}, "expected a number"),
    ({"coefficients": {"CX0": 1.1}}, "unknown coefficient 'CX0'"),
    ({"inertia": 1.0, "spin": 2.0}, "unknown key (allowed: mass, inertia, coefficients)"),
])
def test_bad_mismatch_is_one_line(tmp_path, capsys, value, reason):
    import yaml

    data = yaml.safe_load(open("scenarios/paper.yaml"))
    data["mismatch"] = value
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"ptetc: error: {path}: mismatch") and reason in err[0]


def test_a_quoted_factor_is_a_number_as_everywhere_in_a_scenario():
    """Before: mismatch refused '1.1' (expected a number) where every Real field takes it."""
    base = schema.load("scenarios/paper.yaml")
    quoted = base.with_changes({"mismatch": {"mass": "1.1", "coefficients": {"CD0": "1.2"}}})
    assert quoted.mismatch == base.with_changes({"mismatch": {"mass": 1.1, "coefficients": {"CD0": 1.2}}}).mismatch
    for bad in ("heavy", "nan", "0"):
        with pytest.raises(ConfigError):
            base.with_changes({"mismatch.mass": bad})
