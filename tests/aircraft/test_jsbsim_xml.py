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
