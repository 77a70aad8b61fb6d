"""The realism ladder: rungs from the scenario's sections, the verdict table."""

import json

import pytest

from ptetc_fdm.cli import main
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.studies import ladder as L

from ptetc_fdm.aircraft.params import coefficient_file, load_table

NETWORKED = schema.load("scenarios/networked.yaml")
REALISTIC = schema.load("scenarios/realistic.yaml")
OTHER = {"aircraft", "actuators", "sensors", "network", "mismatch"}


def test_realistic_has_every_effect():
    assert all(L.has_effect(REALISTIC, e) for e in L.EFFECTS)
    assert not L.has_effect(schema.load("scenarios/paper.yaml"), "actuators")


def test_rungs_add_one_effect_each():
    ideal, act, sensed, net, full = (L.rung_scenario(REALISTIC, keep) for _, _, keep in L.RUNGS)
    assert [L.has_effect(ideal, e) for e in L.EFFECTS] == [False] * 4
    assert ideal.aircraft == "ptetc_uav" and act.aircraft == REALISTIC.aircraft
    assert act.sensors is None and sensed.sensors == REALISTIC.sensors and sensed.network is None
    assert net.network == REALISTIC.network and net.mismatch is None
    assert full.mismatch == REALISTIC.mismatch
    for rung in (ideal, act, sensed, net, full):         # the rest of the scenario as it is
        assert rung.model_dump(exclude=OTHER) == REALISTIC.model_dump(exclude=OTHER)


def test_ideal_twin_differs_by_the_actuators_only():
    assert L.IDEAL_AIRCRAFT["aerosonde_actuated"] == "aerosonde"
    for actuated, ideal in L.IDEAL_AIRCRAFT.items():
        a, b = (load_table(coefficient_file(n)) for n in (actuated, ideal))
        assert "actuators" in a and "actuators" not in b
        assert set(a) - {"actuators"} == set(b)
        for section in set(b) - {"name", "source", "rate_convention"}:   # (aerosonde: propulsion, stall, tables too)
            assert {k: v["value"] for k, v in a[section].items()} == {k: v["value"] for k, v in b[section].items()}


def test_aerosonde_realistic_has_every_rung():
    """aerosonde_realistic.yaml flies aerosonde_actuated: its ideal rung the Aerosonde without them."""
    sc = schema.load("scenarios/aerosonde_realistic.yaml")
    assert all(L.has_effect(sc, e) for e in L.EFFECTS)
    ideal, act = (L.rung_scenario(sc, keep) for _, _, keep in L.RUNGS[:2])
    assert ideal.aircraft == "aerosonde" and act.aircraft == "aerosonde_actuated"
    assert not L.has_effect(ideal, "actuators") and L.has_effect(act, "actuators")


def test_ideal_rung_drops_the_command_filter_and_the_actuator_changes():
    filtered = REALISTIC.with_changes({"controller.command_filter.enabled": True,
                                       "actuators.surfaces.rate_limit_degps": 100.0})
    ideal, act = L.rung_scenario(filtered, ()), L.rung_scenario(filtered, ("actuators",))
    assert not ideal.controller.command_filter.enabled and ideal.actuators is None
    assert act.controller.command_filter.enabled and act.actuators == filtered.actuators


def test_rung_without_an_ideal_twin_is_refused(monkeypatch):
    monkeypatch.setattr(L, "IDEAL_AIRCRAFT", {})
    with pytest.raises(ConfigError, match="knows no ideal twin"):
        L.rung_scenario(REALISTIC, ())


def test_ladder_table_has_a_verdict_per_rung_and_plant(tmp_path):
    def claims(verdict):
        return {p: [{"claim": "states within their bands", "measured": f"{p} {verdict}", "verdict": verdict}]
                for p in ("analytic", "jsbsim")}
    rungs = [{"rung": f, "title": t, "absent": [], "claims": claims(v), "figures": ["figures/plants_errors.png"]}
             for (f, t, _), v in zip(L.RUNGS, ("holds", "fails", "fails", "holds", "fails"))]
    L.write_ladder(NETWORKED, tmp_path, rungs, ("analytic", "jsbsim"), 12.0)
    text = (tmp_path / L.LADDER_FILE).read_text()
    assert ("| states within their bands | holds | holds | fails | fails | fails | fails | holds | holds "
            "| fails | fails |") in text
    assert "jsbsim fails" in text and "Wall time: 12 s." in text
    assert "![+ mismatch](4-mismatch/figures/plants_errors.png)" in text
    assert json.loads((tmp_path / "ladder.json").read_text())["rungs"][2]["title"] == "+ sensors"


def test_rungs_without_their_effect_are_not_flown(tmp_path, monkeypatch):
    flown = []

    def compare(scen, out, **kw):
        assert kw["kinds"] == ("relative",)
        flown.append(out.name)
        claims = {p: [{"claim": "c", "measured": out.name, "verdict": "holds"}] for p in kw["plants"]}
        return {"claims": claims, "figures": []}
    monkeypatch.setattr(L.C, "compare", compare)
    report = L.ladder(NETWORKED, tmp_path, plants=("analytic",), progress=False, kinds=("relative",))
    assert flown == ["0-ideal", "1-actuators", "2-sensors", "3-network"]     # networked.yaml: no mismatch
    measured = [r["claims"]["analytic"][0]["measured"] for r in report["rungs"]]
    assert measured == ["0-ideal", "1-actuators", "2-sensors", "3-network", "3-network"]
    assert "the rung below, not flown again" in (tmp_path / L.LADDER_FILE).read_text()


def test_ladder_refuses_unknown_plants(capsys):
    assert main(["ladder", "scenarios/networked.yaml", "--plants", "xplane"]) == 2
    assert "unknown plant(s) xplane" in capsys.readouterr().err


def test_ladder_refuses_unknown_runs(capsys):
    assert main(["ladder", "scenarios/networked.yaml", "--runs", "relative,sometimes"]) == 2
    assert "--runs: unknown run(s) sometimes" in capsys.readouterr().err


@pytest.mark.parametrize("case", [c for c, _ in L.SWEEP])
def test_sweep_cases_are_valid_scenarios(case):
    sections = dict(L.SWEEP)[case]
    L.rung_scenario(NETWORKED, ()).with_changes(**sections)
