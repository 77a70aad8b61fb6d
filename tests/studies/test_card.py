import json
import math

import pytest

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.studies import card


def test_card_files_and_content(tmp_path):
    c = card.build(speeds=(20.0, 60.0), conventions=("per_rad_s",), jsbsim=False)
    files = card.write(c, tmp_path)
    assert [f.name for f in files] == ["card.md", "card.json", "poles.png"]
    data = json.loads((tmp_path / "card.json").read_text())
    slow, fast = data["conventions"]["per_rad_s"]["speeds"]
    assert "no_trim" in slow and "modes" not in slow
    assert fast["trim"]["thrust_N"] > 0 and len(fast["A"]) == 12 and len(fast["B"][0]) == 4
    names = [m["name"] for m in fast["modes"]]
    assert names[0] == "short period (q)" and names[-1] == "spiral"
    md = (tmp_path / "card.md").read_text()
    assert "no trim: needs alpha" in md and "| 60 | short period (q) |" in md
    verdicts = {a["plant"]: a["verdict"] for a in fast["integrators"]}
    assert verdicts == {"analytic": "ok", "jsbsim matched": "ok", "jsbsim standard": "ok"}
    alt = data["conventions"]["per_rad_s"]["alternatives_ok_up_to_mps"]
    assert 39 < alt["euler at dt/1"] < 41 < 60 < alt["euler at dt/4"]      # why the standard env has 4


def test_bad_speed():
    with pytest.raises(ConfigError, match="--speed"):
        card.build(speeds=(math.nan,))


def test_scenario_warning():
    paper = schema.load("scenarios/paper.yaml")
    assert card.scenario_top_speed(paper) == pytest.approx(60.0, abs=0.1)
    assert card.scenario_warning(paper) is None
    line = card.scenario_warning(paper.with_changes({"dt_s": 0.004}))
    assert "\n" not in line and "analytic (rk4 at dt/1): unstable" in line and "jsbsim matched" in line


def test_the_card_of_an_aircraft_with_a_propeller_has_its_throttle_envelope_and_book(tmp_path):
    """aerosonde: the throttle of every trim, the envelope, the book's values beside ours,
    and JSBSim's FGTrim, which does not trim the brushless motor's udot (docs/aircraft-card.md)."""
    from ptetc_fdm.studies import card

    built = card.build("aerosonde", (25.0, 34.0), ("nondimensional",), jsbsim=True)
    lo, hi = built["envelope_mps"]
    assert 13.5 < lo < 14.0 and 32.0 < hi < 33.0
    at25, at34 = built["conventions"]["nondimensional"]["speeds"]
    assert 0.7 < at25["trim"]["throttle"] < 0.8
    assert "full throttle gives" in at34["trim"]["beyond"]
    b = built["book"]
    assert b["trim"]["book"]["throttle"] == 0.676775
    assert b["trim"]["this project, the book's drag (C_D_p = 0)"]["throttle"] == pytest.approx(0.676775, abs=2e-6)
    assert b["jsbsim"]["converged"] is False and b["jsbsim"]["message"].startswith("Trim Failed")
    md = card.markdown(built)
    assert "## Beside the book (Va = 25 m/s)" in md and "| throttle |" in md
    assert card.default_speeds("aerosonde")[0] == pytest.approx(lo, abs=0.02)
    assert card.default_speeds("ptetc_uav") == card.DEFAULT_SPEEDS_MPS
    card.write(built, tmp_path)         # strict JSON (complex numbers as pairs)


@pytest.mark.parametrize("speed", [0.0, -20.0, math.inf, 1e-9, 5000.0, 1e6])
def test_speeds_without_a_meaningful_card_are_refused(speed):
    """Before: 1e6 m/s gave a card of factors 1e48, 1e-9 m/s one of untrimmed modes."""
    with pytest.raises(ConfigError, match="--speed: must be a flight speed from 1 to 300 m/s"):
        card.build(speeds=(speed,), conventions=("per_rad_s",), jsbsim=False)


@pytest.mark.parametrize("dt", [0.0, -0.001, math.nan, 1e-12, 1.0, 10.0])
def test_steps_without_a_meaningful_card_are_refused(dt):
    with pytest.raises(ConfigError, match="--dt: must be a plant step from 1e-06 to 0.1 s"):
        card.build(speeds=(20.0,), conventions=("per_rad_s",), dt=dt, jsbsim=False)


def test_a_card_of_untrimmed_speeds_only_draws_no_empty_legend(tmp_path, recwarn):
    """Before: matplotlib's 'No artists with labels' warning on stderr (ptetc aircraft --speed 25)."""
    c = card.build(speeds=(25.0,), conventions=("per_rad_s",), jsbsim=False)
    card.write(c, tmp_path)
    assert (tmp_path / "poles.png").stat().st_size > 0
    assert not [w for w in recwarn if "legend" in str(w.message)]
