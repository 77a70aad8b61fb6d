"""The sweep file: its members, their draws, and its errors (one line naming file and field)."""

from pathlib import Path

import pytest
import yaml

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.studies.sweep import spec

ROOT = Path(__file__).resolve().parents[3]
PAPER = str(ROOT / "scenarios" / "paper.yaml")


def write(tmp_path, **fields) -> Path:
    data = {"name": "t", "base": PAPER, "seed": 7, "set": {"duration_s": 0.2}, **fields}
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_points_are_the_product_of_builds_grid_axes_and_samples(tmp_path):
    sw = spec.load(write(tmp_path, plants=["analytic", "jsbsim"], triggers=["fixed", "relative"],
                         axes=[{"path": "triggers.thrust_N.a_rel", "values": [0.3, 0.6]},
                               {"path": "triggers.thrust_N.a_abs", "range": {"start": 0.5, "stop": 2.0, "step": 0.5}},
                               {"path": "uavs.0.V_mps", "uniform": [19.5, 20.5]}],
                         samples=3, members={"count": 2}))
    ms = spec.members(sw)
    assert len(ms) == 2 * 2 * 2 * 4 * 3 * 2
    assert sorted({m.values["triggers.thrust_N.a_abs"] for m in ms}) == [0.5, 1.0, 1.5, 2.0]
    drawn = {m.values["uavs.0.V_mps"] for m in ms}
    assert len(drawn) == 3 and all(19.5 <= v < 20.5 for v in drawn)
    m = ms[-1]
    assert (m.plant, m.trigger) == ("jsbsim", "relative")
    assert m.scenario.triggers.thrust_N.a_rel == m.values["triggers.thrust_N.a_rel"] == 0.6
    assert m.scenario.uavs[0].V_mps == m.values["uavs.0.V_mps"]
    assert m.scenario.duration_s == 0.2


def test_members_share_seed_and_perturbations_across_points(tmp_path):
    sw = spec.load(write(tmp_path, triggers=["fixed", "relative"],
                         members={"count": 4, "perturb": {"uavs.*.V_mps": {"normal": 1e-6}}}))
    ms = spec.members(sw)
    fixed, rel = ms[:4], ms[4:]
    assert [m.values for m in fixed] == [{**m.values, "trigger": "fixed"} for m in rel]
    seeds = [m.scenario.seed for m in fixed]
    assert len(set(seeds)) == 4
    base = sw.base.uavs
    for m in fixed:
        for i in range(3):
            delta = m.values[f"perturb.uavs.{i}.V_mps"]
            assert 0 < abs(delta) < 1e-5
            assert m.scenario.uavs[i].V_mps == pytest.approx(base[i].V_mps + delta, abs=1e-12)


def test_the_sweep_seed_decides_every_draw(tmp_path):
    fields = dict(axes=[{"path": "triggers.thrust_N.a_rel", "choice": [0.2, 0.4, 0.6, 0.8]}], samples=5,
                  members={"count": 3, "perturb": {"uavs.1.phi_deg": {"uniform": 0.01}}})
    a = [m.values for m in spec.members(spec.load(write(tmp_path, **fields)))]
    b = [m.values for m in spec.members(spec.load(write(tmp_path, **fields)))]
    c = [m.values for m in spec.members(spec.load(write(tmp_path, **{**fields, "seed": 8})))]
    assert a == b
    assert a != c


def test_a_nominal_member_is_the_base_scenario(tmp_path):
    sw = spec.load(write(tmp_path, members={"count": 3, "nominal": True,
                                            "perturb": {"uavs.*.V_mps": {"normal": 1e-3}}}))
    ms = spec.members(sw)
    assert ms[0].scenario == sw.base
    assert ms[1].scenario != sw.base


@pytest.mark.parametrize("fields, where", [
    ({"axes": [{"path": "triggers.thrust_N.a_rel", "values": [2.0]}]}, "axes[0] (triggers.thrust_N.a_rel): triggers.thrust_N.a_rel"),
    ({"axes": [{"path": "uavs.7.V_mps", "values": [1.0]}]}, "axes[0] (uavs.7.V_mps): uavs.7.V_mps"),
    ({"axes": [{"path": "dt_s", "values": [0.1], "uniform": [0, 1]}]}, "axes[0]"),
    ({"axes": [{"path": "dt_s", "uniform": [0.1, 0.2]}]}, "samples"),
    ({"plants": ["xplane"]}, "plants[0]"),
    ({"members": {"count": 0}}, "members.count"),
    ({"members": {"perturb": {"uavs.0.V_mps": {}}}}, "members.perturb.uavs.0.V_mps"),
    ({"set": {"triggers.thrust": 1}}, "set: triggers.thrust"),
    ({"typo": 1}, "typo"),
    ({"axes": [{"path": "plant", "values": ["jsbsim"]}]}, "axes: plant is given by 'plants:'"),
    ({"members": {"perturb": {"uavs.*.speed": {"normal": 1.0}}}}, "members.perturb.uavs.*.speed: no such path"),
    ({"members": {"count": True}}, "members.count: expected a number, got the boolean true"),
    ({"samples": True, "axes": [{"path": "uavs.0.V_mps", "uniform": [19.5, 20.5]}]}, "samples: expected a number"),
    ({"seed": False}, "seed: expected a number, got the boolean false"),
    ({"logs": {"every": True}}, "logs.every: expected a number"),
    ({"axes": [{"path": "dt_s", "range": {"start": 0.001, "stop": 0.002, "num": True}}]}, "axes[0].range.num"),
    ({"members": {"perturb": {"uavs.0.bands.pitch_deg.abs": {"normal": 1.0}}}},
     "members.perturb.uavs.0.bands.pitch_deg.abs: perturbs numbers only"),
])
def test_bad_sweep_files_are_one_line_naming_file_and_field(tmp_path, fields, where):
    path = write(tmp_path, **fields)
    with pytest.raises(ConfigError) as err:
        spec.members(spec.load(path))
    line = str(err.value.errors[0])
    assert line.startswith(f"{path}: {where}"), line
    assert "\n" not in line


def test_a_missing_base_scenario_is_named(tmp_path):
    path = write(tmp_path, base="nowhere.yaml")
    with pytest.raises(ConfigError, match="base: scenario file not found"):
        spec.load(path)


def test_a_base_that_is_a_sweep_file_says_so(tmp_path):
    inner = write(tmp_path)
    outer = tmp_path / "outer.yaml"
    outer.write_text(yaml.safe_dump({"name": "o", "base": inner.name, "members": {"count": 2}}))
    with pytest.raises(ConfigError) as err:
        spec.load(outer)
    assert str(err.value) == (f"{outer}: base: sweep.yaml is a sweep file, not a scenario (base: names the "
                              "scenario file the sweep changes)")


def test_a_sweep_no_member_of_which_can_fly_is_refused_before_it_flies(tmp_path):
    """Before: a wind pole in set: passed the sweep's checks; every member failed at build
    (exit 1, nothing on stderr with --quiet). A member that fails alone stays a failed record."""
    pole = {"duration_s": 0.05, "wind": {"steady_ned_mps": ["1/(t-0.03)", 0, 0]}}
    sw = spec.load(write(tmp_path, set=pole, plants=["analytic"], triggers=["relative"], members={"count": 2}))
    with pytest.raises(ConfigError, match=r"no member can be flown: set \(analytic, relative, ptetc\): "
                                          r"wind.steady_ned_mps\[0\]: the wind towards N is inf m/s at t = 0.03 s"):
        spec.check_builds(sw, spec.members(sw))
    alone = spec.load(write(tmp_path, set={"duration_s": 0.05}, plants=["analytic"],
                            axes=[{"path": "uavs.1.bands.speed_mps.lower", "values": [0.0, 19.6]}]))
    spec.check_builds(alone, spec.members(alone))
