"""The committed JSBSim files are exactly what ptetc_fdm.aircraft.jsbsim_xml writes from the table."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from ptetc_fdm.aircraft import jsbsim_xml
from ptetc_fdm.aircraft.params import AIRCRAFT_DIR, coefficient_file, load_params


def test_committed_model_is_regenerated_exactly():
    committed = (AIRCRAFT_DIR / "ptetc_uav" / "ptetc_uav.xml").read_text()
    assert jsbsim_xml.render_aircraft_xml(coefficient_file()) == committed


def test_committed_script_and_init_are_regenerated_exactly():
    assert jsbsim_xml.SCRIPT_PATH.read_text() == jsbsim_xml.render_doublet_script(load_params())
    init = AIRCRAFT_DIR / "ptetc_uav" / f"{jsbsim_xml.INIT_NAME}.xml"
    assert init.read_text() == jsbsim_xml.render_init_xml()


def test_rendering_is_deterministic_and_well_formed():
    a = jsbsim_xml.render_aircraft_xml()
    assert a == jsbsim_xml.render_aircraft_xml()
    root = ET.fromstring(a)
    assert root.tag == "fdm_config" and root.get("name") == "ptetc_uav"
    for text in (jsbsim_xml.render_doublet_script(), jsbsim_xml.render_init_xml(),
                 jsbsim_xml.render_planet_xml("p", 1.0, 1.0, 0.0, 1.0, 0.0)):
        ET.fromstring(text)


def test_header_says_generated():
    head = jsbsim_xml.render_aircraft_xml().split("-->")[0]
    assert "GENERATED FILE" in head and "do not edit by hand" in head
    assert "ptetc_fdm.aircraft.jsbsim_xml" in head and "aircraft/ptetc_uav/coefficients.yaml" in head


def test_model_structure():
    root = ET.fromstring(jsbsim_xml.render_aircraft_xml())
    assert root.find("mass_balance").get("negated_crossproduct_inertia") == "false"
    assert root.find("ground_reactions").findall("contact") == []
    assert root.find("propulsion") is None
    axes = [a.get("name") for a in root.find("aerodynamics").findall("axis")]
    assert axes == ["DRAG", "SIDE", "LIFT", "ROLL", "PITCH", "YAW"]
    for loc in root.iter("location"):   # AERORP, EYEPOINT, VRP, CG and the forces: one point
        assert [loc.find(c).text for c in "xyz"] == ["0", "0", "0"]
    declared = {p.text for p in root.iter("property") if p.get("value") is not None}
    assert declared == set(jsbsim_xml.INPUT_PROPERTIES)


def test_rate_convention_switches_rate_factors():
    per_rad = jsbsim_xml.render_aircraft_xml(load_params())
    nondim = jsbsim_xml.render_aircraft_xml(load_params(rate_convention="nondimensional"))
    assert "aero/bi2vel" not in per_rad and "aero/ci2vel" not in per_rad
    assert nondim.count("aero/bi2vel") == 4 and nondim.count("aero/ci2vel") == 1


def test_write_aircraft_xml(tmp_path):
    out = jsbsim_xml.write_aircraft_xml(coefficient_file(), tmp_path / "m.xml")
    assert out.read_bytes() == (AIRCRAFT_DIR / "ptetc_uav" / "ptetc_uav.xml").read_bytes()


@pytest.mark.parametrize("value", [0.1, -0.001, 1.0 / 3.0, 14.593902937206364])
def test_numbers_round_trip(value):
    assert float(jsbsim_xml.num(value)) == value


def test_every_committed_aircraft_model_is_regenerated_exactly():
    """Each aircraft folder's XML (ptetc_uav_actuated: with its FCS) is what the generator writes."""
    tables = sorted(AIRCRAFT_DIR.glob("*/coefficients.yaml"))
    assert {t.parent.name for t in tables} >= {"ptetc_uav", "ptetc_uav_actuated"}
    for table in tables:
        committed = (table.parent / f"{table.parent.name}.xml").read_text()
        assert jsbsim_xml.render_aircraft_xml(table) == committed


def test_actuated_model_has_one_limited_actuator_per_channel():
    from ptetc_fdm.aircraft.params import load_actuators

    table = AIRCRAFT_DIR / "ptetc_uav_actuated" / "coefficients.yaml"
    act = load_actuators(table)
    root = ET.fromstring(jsbsim_xml.render_aircraft_xml(table))
    assert ET.fromstring(jsbsim_xml.render_aircraft_xml()).find("flight_control") is None
    fcs = root.find("flight_control")
    actuators = fcs.iter("actuator")
    outputs = [a.find("output").text for a in actuators]
    assert outputs == [jsbsim_xml.THRUST, *jsbsim_xml.SURFACES]
    for j, a in enumerate(fcs.iter("actuator")):
        assert float(a.find("clipto/min").text) == act.lo[j] and float(a.find("clipto/max").text) == act.hi[j]
        assert float(a.find("lag").text) == 1.0 / act.tau_s[j]
        assert (a.find("rate_limit") is None) == (act.rate[j] == 0.0)
    # the commands are declared in the FCS, the positions no longer in the aerodynamics
    declared = {p.text for p in fcs.findall("property")}
    assert declared == set(jsbsim_xml.COMMANDS)
    assert not [p for p in root.find("aerodynamics").findall("property")]


def test_aerosonde_model_is_regenerated_exactly():
    committed = (AIRCRAFT_DIR / "aerosonde" / "aerosonde.xml").read_text()
    assert jsbsim_xml.render_aircraft_xml(coefficient_file("aerosonde")) == committed


def test_aerosonde_model_has_tables_engine_and_no_thrust_force():
    root = ET.fromstring(jsbsim_xml.render_aircraft_xml(coefficient_file("aerosonde")))
    engine = root.find("propulsion/engine")
    assert engine.find("brushless_dc_motor/velocityconstant").text == "145.0"
    prop = engine.find("thruster/propeller")
    assert {t.get("name") for t in prop.findall("table")} == {"C_THRUST", "C_POWER"}
    assert [f.get("name") for f in root.iter("force")] == [f"disturbance-force-{a}" for a in "xyz"]
    names = {f.get("name") for f in root.iter("function")}
    assert {"aero/ptetc/lift-blended", "aero/ptetc/drag-polar", "aero/ptetc/lift-CL_de"} <= names
    assert "aero/ptetc/lift-CL0" not in names and "aero/ptetc/side-CY_p" not in names   # zero terms left out
