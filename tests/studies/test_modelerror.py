"""The Aerosonde model-error study: small doublets near trim agree, large ones and thrust steps do not."""

import json

import pytest

from ptetc_fdm.studies import modelerror as M

CASES = (M.Case("elevator 1 deg", elevator_deg=1.0), M.Case("elevator 25 deg", elevator_deg=25.0),
         M.Case("thrust: full throttle", thrust_factor=100.0),
         M.Case("elevator 1 deg, no aileron trim", elevator_deg=1.0, aileron_trim=False))


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    out = tmp_path_factory.mktemp("modelerror")
    flown = M.fly(speeds=(25.0,), cases=CASES, duration_s=2.5)
    rows = {r["case"]: r for r in M.write(flown, out)}
    return rows, out


def test_small_doublet_at_the_book_trim_agrees(table):
    rows, _ = table
    small = rows["elevator 1 deg"]["delta_pct"]
    assert small["V_mps"] < 0.05 and small["alpha_rad"] < 0.5 and small["z_m"] < 0.05
    assert rows["elevator 1 deg"]["max_abs_thrust_diff_N"] < 0.2          # the mapping: the same thrust


def test_large_inputs_show_the_richer_model(table):
    rows, _ = table
    small, big = rows["elevator 1 deg"]["delta_pct"], rows["elevator 25 deg"]["delta_pct"]
    assert big["V_mps"] > 5 * small["V_mps"] and big["alpha_rad"] > 2 * small["alpha_rad"]   # the drag polar
    assert rows["thrust: full throttle"]["max_abs_thrust_diff_N"] > 5.0   # JSBSim's propeller spins up


def test_propeller_torque_rolls_jsbsim_without_aileron_trim(table):
    rows, _ = table
    assert rows["elevator 1 deg"]["jsbsim_aileron_trim_deg"] > 0.1
    assert (rows["elevator 1 deg, no aileron trim"]["max_abs_roll_diff_deg"]
            > 3 * rows["elevator 1 deg"]["max_abs_roll_diff_deg"])


def test_files_and_region(table):
    rows, out = table
    doc = json.loads((out / "modelerror.json").read_text())
    assert len(doc["rows"]) == len(CASES) and (out / "modelerror.png").stat().st_size > 10_000
    assert (out / "modelerror.csv").read_text().count("\n") == len(CASES) + 1
    md = M.table_markdown(M.collect(out))
    assert md.count("\n| 25 |") == len(CASES) and "delta% V" in md
    assert M.table_markdown(None).startswith("(not flown")
