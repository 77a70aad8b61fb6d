"""Write the JSBSim aircraft model from the coefficient table.

``aircraft/<name>/coefficients.yaml`` is the single source of the aircraft; this
module renders ``aircraft/<name>/<name>.xml`` from it, so that JSBSim flies
exactly the build-up of :mod:`ptetc_fdm.aircraft.model` (eq. 1, 5, 6, 8 of the paper):

- metrics and mass in JSBSim's own units (ft, ft^2, slug ft^2, lbs) with every
  digit written out, because JSBSim's unit table converts SI with 5-6 digits
  only (its KG*M2 factor is off by 1e-4);
- AERORP, CG, EYEPOINT and VRP at the structural origin, so aerodynamic forces
  and the external forces make no moment about the CG;
- ``negated_crossproduct_inertia="false"``: J13 = J31 = -Jxz as in the paper;
- an empty ``ground_reactions`` (no contact points: the ground never pushes);
- no propulsion and no FCS: thrust, surfaces and the disturbances of eq. (1)
  are properties under ``ptetc/`` (SI units, see :data:`INPUT_PROPERTIES`),
  converted to lbf and lbf ft in the XML functions;
- aerodynamics: wind axes DRAG/SIDE/LIFT (JSBSim rotates (-D, Y, -L) to body
  axes with the same R3^T as the paper) and body axes ROLL/PITCH/YAW, one
  function per term of the table.

The output is deterministic: the same table gives the same bytes.
``python -m ptetc_fdm.aircraft.jsbsim_xml`` regenerates the committed file.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Iterable, Sequence

import math

from ptetc_fdm.aircraft.actuators import CHANNELS, Actuators, actuators_from_table
from ptetc_fdm.aircraft.params import (
    AIRCRAFT_DIR,
    DEFAULT_AIRCRAFT,
    PROJECT_ROOT,
    AircraftExtras,
    AircraftParams,
    coefficient_file,
    load_extras,
    load_params,
    load_table,
)
from ptetc_fdm.aircraft.propulsion import Propulsion, thrust_coefficient, torque_coefficient
from ptetc_fdm.aircraft.stall import blended_lift, polar_drag

# Exact unit definitions (international foot and pound).
M_PER_FT = 0.3048
N_PER_LBF = 0.45359237 * 9.80665          # 4.4482216152605 N
KG_PER_SLUG = N_PER_LBF / M_PER_FT        # 14.593902937206364 kg
KGM2_PER_SLUGFT2 = KG_PER_SLUG * M_PER_FT**2
NM_PER_LBFFT = N_PER_LBF * M_PER_FT
KGM3_PER_SLUGFT3 = KG_PER_SLUG / M_PER_FT**3
LBF_PER_N = 1.0 / N_PER_LBF
LBFFT_PER_NM = 1.0 / NM_PER_LBFFT
#: JSBSim's own lbs -> slug constant (FGJSBBase::slugtolb): mass = emptywt / this.
JSBSIM_SLUGTOLB = 32.174049

#: Input properties the model declares (all SI, held at 0 until written).
THRUST = "ptetc/thrust-N"
SURFACES = ("ptetc/aileron-rad", "ptetc/elevator-rad", "ptetc/rudder-rad")
DV = ("ptetc/dv-x-mps2", "ptetc/dv-y-mps2", "ptetc/dv-z-mps2")
DW = ("ptetc/dw-x-radps2", "ptetc/dw-y-radps2", "ptetc/dw-z-radps2")
INPUT_PROPERTIES = (THRUST,) + SURFACES + DV + DW
#: With actuators: the commands the plant writes (thrust, aileron, elevator, rudder); the
#: FCS writes the actuator positions to THRUST and SURFACES.
COMMANDS = ("ptetc/thrust-cmd-N", "ptetc/aileron-cmd-rad", "ptetc/elevator-cmd-rad",
            "ptetc/rudder-cmd-rad")

#: With a propulsion section: the throttle (0..1) the plant writes, and the engine's thrust.
THROTTLE = "fcs/throttle-cmd-norm"
ENGINE_THRUST_LBS = "propulsion/engine/thrust-lbs"
ENGINE_RPM = "propulsion/engine/propeller-rpm"

_QS = ("aero/qbar-psf", "metrics/Sw-sqft")
_ALPHA, _BETA = "aero/alpha-rad", "aero/beta-rad"
_P, _Q, _R = ("velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec",
              "velocities/r-aero-rad_sec")


def num(x: float) -> str:
    """Shortest text that reads back as the same double (deterministic)."""
    return repr(float(x))


def _source_label(path: Path | None) -> str:
    if path is None:
        return "(AircraftParams given directly)"
    path = Path(path).resolve()
    try:
        return path.relative_to(PROJECT_ROOT).as_posix()
    except ValueError:
        return path.name


def _term(name: str, description: str, coefficient: float, factors: Sequence[str],
          extra: Sequence[str] = ()) -> list[str]:
    """One aerodynamic function: qbar S [b|cbar] coefficient x factors."""
    lines = [f'      <function name="aero/ptetc/{name}">',
             f"        <description>{description}</description>",
             "        <product>"]
    for prop in list(_QS) + list(extra) + list(factors):
        lines.append(f"          <property>{prop}</property>")
    lines.append(f"          <value>{num(coefficient)}</value>")
    lines += ["        </product>", "      </function>"]
    return lines


def _table_term(name: str, description: str, alpha: Sequence[float], values: Sequence[float]) -> list[str]:
    """One aerodynamic function: qbar S table(alpha) (JSBSim interpolates linearly, holds the ends)."""
    lines = [f'      <function name="aero/ptetc/{name}">',
             f"        <description>{description}</description>",
             "        <product>"]
    lines += [f"          <property>{prop}</property>" for prop in _QS]
    lines += ["          <table>",
              f'            <independentVar lookup="row">{_ALPHA}</independentVar>',
              "            <tableData>"]
    lines += [f"              {num(a)} {num(v)}" for a, v in zip(alpha, values)]
    lines += ["            </tableData>", "          </table>", "        </product>", "      </function>"]
    return lines


def _optional(terms: list) -> list:
    """The terms whose coefficient is not 0 (Table 1's model has none of the optional ones)."""
    return [_term(*t) for t in terms if t[2] != 0.0]


def _axis(name: str, terms: Iterable[list[str]]) -> list[str]:
    lines = [f'    <axis name="{name}">']
    for t in terms:
        lines += t
    lines.append("    </axis>")
    return lines


def _aerodynamics(p: AircraftParams, actuated: bool = False, extras: AircraftExtras | None = None) -> list[str]:
    nondim = p.nondim_rates > 0.5
    if nondim:
        rate_p, rate_q, rate_r = ("aero/bi2vel", _P), ("aero/ci2vel", _Q), ("aero/bi2vel", _R)
        unit_note = "nondimensional rates: p b/2V, q cbar/2V, r b/2V"
    else:
        rate_p, rate_q, rate_r = (_P,), (_Q,), (_R,)
        unit_note = "rates in rad/s (Table 1 units, rate_convention per_rad_s)"
    b, c = ("metrics/bw-ft",), ("metrics/cbarw-ft",)
    da, de, dr = SURFACES
    if actuated:
        out = ["  <aerodynamics>",
               "    <!-- Surfaces (rad): the actuator positions, written by the flight_control. -->"]
    else:
        out = ["  <aerodynamics>",
               "    <!-- Surfaces (rad), written by the plant; no FCS. -->"]
        out += [f'    <property value="0">{s}</property>' for s in SURFACES]
    out.append(f"    <!-- Rate derivatives multiply {unit_note}. -->")
    st = extras.stall if extras is not None else None
    if st is None:
        drag = [_term("drag-CD0", "CD0 qbar S", p.CD0, ())] + _optional([
            ("drag-CD_alpha", "CD_alpha alpha qbar S", p.CD_alpha, (_ALPHA,))])
        lift = [_term("lift-CL0", "CL0 qbar S", p.CL0, ()),
                _term("lift-CLalpha", "CLalpha alpha qbar S", p.CLalpha, (_ALPHA,))]
    else:
        alpha = extras.breakpoints.alpha_rad
        drag = [_table_term("drag-polar", f"CD(alpha) qbar S: CD_p + (CL0 + CLalpha alpha)^2 / (pi e AR), "
                                          f"e = {num(st.e)} (Beard and McLain eq. 4.11)",
                            alpha, polar_drag(alpha, p.CL0, p.CLalpha, p.S, p.b, st).tolist())]
        lift = [_table_term("lift-blended", f"CL(alpha) qbar S: linear lift blended into a flat plate's, "
                                            f"M = {num(st.M)}, alpha0 = {num(st.alpha0)} rad "
                                            f"(Beard and McLain eq. 4.9, 4.10)",
                            alpha, blended_lift(alpha, p.CL0, p.CLalpha, st).tolist())]
    drag += _optional([("drag-CD_q", "CD_q q' qbar S", p.CD_q, rate_q),
                       ("drag-CD_de", "CD_de elevator qbar S", p.CD_de, (de,))])
    lift += _optional([("lift-CL_q", "CL_q q' qbar S", p.CL_q, rate_q),
                       ("lift-CL_de", "CL_de elevator qbar S", p.CL_de, (de,))])
    side = (_optional([("side-CY0", "CY0 qbar S", p.CY0, ())])
            + [_term("side-CYbeta", "CYbeta beta qbar S (SIDE positive right)", p.CYbeta, (_BETA,))]
            + _optional([("side-CY_p", "CY_p p' qbar S", p.CY_p, rate_p),
                         ("side-CY_r", "CY_r r' qbar S", p.CY_r, rate_r),
                         ("side-CY_da", "CY_da aileron qbar S", p.CY_da, (da,)),
                         ("side-CY_dr", "CY_dr rudder qbar S", p.CY_dr, (dr,))]))
    out += _axis("DRAG", drag)
    out += _axis("SIDE", side)
    out += _axis("LIFT", lift)
    out += _axis("ROLL", [
        _term("roll-Cl0", "Cl0 qbar S b", p.Cl0, (), b),
        _term("roll-Clbeta", "Clbeta beta qbar S b", p.Clbeta, (_BETA,), b),
        _term("roll-Clp", "Clp p' qbar S b", p.Clp, rate_p, b),
        _term("roll-Clr", "Clr r' qbar S b", p.Clr, rate_r, b),
        _term("roll-Cl_da", "Cl_da aileron qbar S b", p.Cl_da, (da,), b),
        _term("roll-Cl_dr", "Cl_dr rudder qbar S b", p.Cl_dr, (dr,), b),
    ])
    out += _axis("PITCH", [
        _term("pitch-Cm0", "Cm0 qbar S cbar", p.Cm0, (), c),
        _term("pitch-Cmalpha", "Cmalpha alpha qbar S cbar", p.Cmalpha, (_ALPHA,), c),
        _term("pitch-Cmq", "Cmq q' qbar S cbar", p.Cmq, rate_q, c),
        _term("pitch-Cm_de", "Cm_de elevator qbar S cbar", p.Cm_de, (de,), c),
    ])
    out += _axis("YAW", [
        _term("yaw-Cn0", "Cn0 qbar S b", p.Cn0, (), b),
        _term("yaw-Cnbeta", "Cnbeta beta qbar S b", p.Cnbeta, (_BETA,), b),
        _term("yaw-Cnp", "Cnp p' qbar S b", p.Cnp, rate_p, b),
        _term("yaw-Cnr", "Cnr r' qbar S b", p.Cnr, rate_r, b),
        _term("yaw-Cn_da", "Cn_da aileron qbar S b", p.Cn_da, (da,), b),
        _term("yaw-Cn_dr", "Cn_dr rudder qbar S b", p.Cn_dr, (dr,), b),
    ])
    out.append("  </aerodynamics>")
    return out


_ORIGIN = ["        <x>0</x>", "        <y>0</y>", "        <z>0</z>"]


def _direction(axis: int) -> list[str]:
    xyz = ["0", "0", "0"]
    xyz[axis] = "1"
    return ["      <direction>",
            f"        <x>{xyz[0]}</x>",
            f"        <y>{xyz[1]}</y>",
            f"        <z>{xyz[2]}</z>",
            "      </direction>"]


def _force(name: str, description: str, prop: str, factor: float, axis: int) -> list[str]:
    return ([f'    <force name="{name}" frame="BODY">',
             "      <function>",
             f"        <description>{description}</description>",
             "        <product>",
             f"          <property>{prop}</property>",
             f"          <value>{num(factor)}</value>",
             "        </product>",
             "      </function>",
             '      <location unit="IN">'] + _ORIGIN + ["      </location>"]
            + _direction(axis) + ["    </force>"])


def _moment(name: str, description: str, row: Sequence[float], axis: int) -> list[str]:
    terms = [(DW[k], jk * LBFFT_PER_NM) for k, jk in enumerate(row) if jk != 0.0]
    pad = "  " if len(terms) > 1 else ""
    body = []
    for prop, factor in terms:
        body += [pad + "        <product>",
                 pad + f"          <property>{prop}</property>",
                 pad + f"          <value>{num(factor)}</value>",
                 pad + "        </product>"]
    if len(terms) > 1:  # JSBSim warns about a one-argument <sum>
        body = ["        <sum>"] + body + ["        </sum>"]
    return ([f'    <moment name="{name}" frame="BODY">',
             "      <function>",
             f"        <description>{description}</description>"]
            + body + ["      </function>"] + _direction(axis) + ["    </moment>"])


def _external_reactions(p: AircraftParams, thrust: bool = True) -> list[str]:
    jmat = ((p.Jx, 0.0, -p.Jxz), (0.0, p.Jy, 0.0), (-p.Jxz, 0.0, p.Jz))
    out = ["  <external_reactions>",
           "    <!-- Inputs (SI), written by the plant. -->"]
    out += [f'    <property value="0">{s}</property>' for s in ((THRUST,) if thrust else ()) + DV + DW]
    if thrust:
        out += _force("thrust", "commanded body-x thrust: N to lbf", THRUST, LBF_PER_N, 0)
    for k, ax in enumerate("xyz"):
        out += _force(f"disturbance-force-{ax}", f"m d_v{ax} of eq. (1): m/s^2 to lbf (m = {num(p.m)} kg)",
                      DV[k], p.m * LBF_PER_N, k)
    for k, ax in enumerate("xyz"):
        out += _moment(f"disturbance-moment-{'lmn'[k]}",
                       f"(J d_w)_{ax} of eq. (1): N m to lbf ft", jmat[k], k)
    out.append("  </external_reactions>")
    return out


def _propeller_table(name: str, J: Sequence[float], values: Sequence[float]) -> list[str]:
    return ([f'      <table name="{name}" type="internal">', "        <tableData>"]
            + [f"          {num(j)} {num(v)}" for j, v in zip(J, values)]
            + ["        </tableData>", "      </table>"])


def _propulsion(pr: Propulsion, J: Sequence[float], name: str) -> list[str]:
    """JSBSim's brushless DC motor and a fixed-pitch propeller, inline, at the CG along body x:
    C_THRUST = C_T(J) and C_POWER = 2 pi C_Q(J) (the supplement's fits at the breakpoints)."""
    ct = [thrust_coefficient(pr, j) for j in J]
    cp = [2.0 * math.pi * torque_coefficient(pr, j) for j in J]
    return (["  <propulsion>",
             f"    <!-- The throttle {THROTTLE} (0..1), written by the plant; the motor voltage is",
             "         maxvolts x throttle. Motor and propeller of the coefficient file's propulsion section. -->",
             f'    <engine name="{name} motor">',
             f'      <brushless_dc_motor name="{name} motor">',
             f'        <velocityconstant>{num(pr.KV)}</velocityconstant>',
             f'        <coilresistance unit="OHMS">{num(pr.R_motor)}</coilresistance>',
             f'        <noloadcurrent unit="AMPERES">{num(pr.i0)}</noloadcurrent>',
             f'        <maxvolts unit="VOLTS">{num(pr.V_max)}</maxvolts>',
             "      </brushless_dc_motor>",
             f'      <thruster name="{name} propeller">',
             f'        <propeller name="{name} propeller" version="1.1">',
             f'          <ixx unit="KG*M2">{num(pr.Ixx)}</ixx>',
             f'          <diameter unit="M">{num(pr.D_prop)}</diameter>',
             f"          <numblades>{int(pr.blades)}</numblades>",
             "          <constspeed>0</constspeed>"]
            + ["    " + ln for ln in _propeller_table("C_THRUST", J, ct) + _propeller_table("C_POWER", J, cp)]
            + ["        </propeller>",
               '        <location unit="IN">'] + ["    " + o for o in _ORIGIN] + ["        </location>",
               '        <orient unit="DEG">', "          <roll>0</roll>", "          <pitch>0</pitch>",
               "          <yaw>0</yaw>", "        </orient>",
               "        <sense>1</sense>",
               "        <p_factor>0</p_factor>",
               "      </thruster>",
               "    </engine>",
               "  </propulsion>"])


def _flight_control(act: Actuators, propulsion: bool = False) -> list[str]:
    """The actuators as FCS components, one channel each: a unit ``<pure_gain>`` clipping the
    command to the travel, then an ``<actuator>`` (lag, rate limit, delay, clip) writing the
    position (the order and the discrete behaviour: :mod:`ptetc_fdm.plants.actuators`). With
    ``propulsion`` the surfaces only (the plant bounds the thrust command and writes the throttle)."""
    first = 1 if propulsion else 0
    out = ['  <flight_control name="ptetc actuators">',
           "    <!-- Commands (SI), written by the plant; positions read back from"
           + (" ptetc/thrust-N and ptetc/*-rad. -->" if not propulsion else
              " ptetc/*-rad; the throttle goes to the engine unchanged. -->")]
    out += [f'    <property value="0">{c}</property>' for c in COMMANDS[first:]]
    out.append('    <channel name="actuators">')
    for j, (ch, cmd, pos) in list(enumerate(zip(CHANNELS, COMMANDS, (THRUST,) + SURFACES)))[first:]:
        lo, hi = num(act.lo[j]), num(act.hi[j])
        clip = ["        <clipto>", f"          <min>{lo}</min>", f"          <max>{hi}</max>",
                "        </clipto>"]
        out += [f'      <pure_gain name="{ch}-command-limited">',
                f"        <input>{cmd}</input>",
                "        <gain>1</gain>"] + clip + ["      </pure_gain>",
                f'      <actuator name="{ch}-actuator">',
                f"        <input>fcs/{ch}-command-limited</input>"]
        if act.tau_s[j] > 0.0:
            out.append(f"        <lag>{num(1.0 / act.tau_s[j])}</lag>")
        if act.rate[j] > 0.0:
            out.append(f"        <rate_limit>{num(act.rate[j])}</rate_limit>")
        if act.delay_s[j] > 0.0:
            out.append(f'        <delay type="time">{num(act.delay_s[j])}</delay>')
        out += clip + [f"        <output>{pos}</output>", "      </actuator>"]
    out += ["    </channel>", "  </flight_control>"]
    return out


def render_aircraft_xml(params_or_table_path: AircraftParams | str | Path | None = None,
                        name: str | None = None, actuators: Actuators | None = None,
                        extras: AircraftExtras | None = None) -> str:
    """The JSBSim aircraft XML for an AircraftParams (with ``actuators`` and ``extras``, None:
    none) or a coefficient file (its own sections; default file: ptetc_uav's)."""
    if isinstance(params_or_table_path, AircraftParams):
        p, src = params_or_table_path, None
        name = name or DEFAULT_AIRCRAFT
    else:
        src = coefficient_file() if params_or_table_path is None else Path(params_or_table_path)
        table = load_table(src)
        p = load_params(src)
        actuators = actuators_from_table(src, table)
        extras = load_extras(src)
        name = name or str(table.get("name", DEFAULT_AIRCRAFT))
    propulsion = extras.propulsion if extras is not None else None
    stall = extras.stall if extras is not None else None
    conv = "nondimensional" if p.nondim_rates > 0.5 else "per_rad_s"
    ft, ft2 = 1.0 / M_PER_FT, 1.0 / M_PER_FT**2
    inertia = 1.0 / KGM2_PER_SLUGFT2
    emptywt = p.m / KG_PER_SLUG * JSBSIM_SLUGTOLB
    def loc(nm: str) -> list[str]:
        return ([f'    <location name="{nm}" unit="IN">'] + [s[2:] for s in _ORIGIN]
                + ["    </location>"])
    lines = [
        '<?xml version="1.0"?>',
        "<!--",
        "  GENERATED FILE: do not edit by hand. Written by ptetc_fdm.aircraft.jsbsim_xml from",
        f"  {_source_label(src)} (rate_convention {conv}).",
        "  Regenerate with: python -m ptetc_fdm.aircraft.jsbsim_xml",
        "  Units: JSBSim native (ft, ft^2, slug ft^2, lbs), converted from the SI table",
        "  with the exact foot (0.3048 m) and pound-force (4.4482216152605 N).",
        "-->",
        f'<fdm_config name="{name}" version="2.0" release="ALPHA">',
        "  <fileheader>",
        "    <author>ptetc_fdm.aircraft.jsbsim_xml</author>",
        ("    <description>Table 1 UAV of Han et al., Machines 2025, 13(3), 192: eq. (1)"
         + (" with a commanded body-x thrust, no engine, no FCS, no ground contacts.</description>"
            if actuators is None else
            " with a commanded body-x thrust through actuators (flight_control), no engine,"
            " no ground contacts.</description>")) if propulsion is None and stall is None else
        (f"    <description>{name}: the linear derivatives of eq. (1)"
         + (", lift and drag tables through stall" if stall is not None else "")
         + (", an electric motor and propeller driven by a throttle" if propulsion is not None else "")
         + "; no ground contacts.</description>"),
        "  </fileheader>",
        "  <metrics>",
        f'    <wingarea unit="FT2">{num(p.S * ft2)}</wingarea>',
        f'    <wingspan unit="FT">{num(p.b * ft)}</wingspan>',
        f'    <chord unit="FT">{num(p.cbar * ft)}</chord>',
    ]
    for nm in ("AERORP", "EYEPOINT", "VRP"):
        lines += loc(nm)
    lines += [
        "  </metrics>",
        '  <mass_balance negated_crossproduct_inertia="false">',
        f"    <!-- J of eq. (4) in slug ft^2: J13 = J31 = -ixz; emptywt = m ({num(p.m)} kg) in",
        "         JSBSim's lbs, so that its mass (emptywt / 32.174049) is m exactly. -->",
        f'    <ixx unit="SLUG*FT2">{num(p.Jx * inertia)}</ixx>',
        f'    <iyy unit="SLUG*FT2">{num(p.Jy * inertia)}</iyy>',
        f'    <izz unit="SLUG*FT2">{num(p.Jz * inertia)}</izz>',
        '    <ixy unit="SLUG*FT2">0</ixy>',
        f'    <ixz unit="SLUG*FT2">{num(p.Jxz * inertia)}</ixz>',
        '    <iyz unit="SLUG*FT2">0</iyz>',
        f'    <emptywt unit="LBS">{num(emptywt)}</emptywt>',
    ]
    lines += loc("CG")
    lines += [
        "  </mass_balance>",
        "  <!-- No contact points: the ground never exerts a force. -->",
        "  <ground_reactions/>",
    ]
    if propulsion is not None:
        lines += _propulsion(propulsion, extras.breakpoints.J, name)
    lines += _external_reactions(p, thrust=propulsion is None)
    if actuators is not None:
        lines += _flight_control(actuators, propulsion=propulsion is not None)
    lines += _aerodynamics(p, actuated=actuators is not None, extras=extras)
    lines.append("</fdm_config>")
    return "\n".join(lines) + "\n"


# JSBSim's default planet (FGInertial), in its units: ft, ft^3/s^2.
WGS84_A_FT = 20925646.32546
WGS84_B_FT = 20855486.5951
WGS84_GM_FT3PS2 = 14.0764417572e15
WGS84_J2 = 1.08262982e-03


def render_planet_xml(name: str, equatorial_radius_m: float | None, polar_radius_m: float | None,
                      rotation_radps: float, gm_m3ps2: float | None, j2: float | None) -> str:
    """A JSBSim <planet> file (for FGFDMExec.load_planet); None keeps the WGS84 value."""
    ft3 = 1.0 / M_PER_FT**3
    a = WGS84_A_FT if equatorial_radius_m is None else equatorial_radius_m / M_PER_FT
    b = WGS84_B_FT if polar_radius_m is None else polar_radius_m / M_PER_FT
    gm = WGS84_GM_FT3PS2 if gm_m3ps2 is None else gm_m3ps2 * ft3
    j2 = WGS84_J2 if j2 is None else j2
    return "\n".join([
        '<?xml version="1.0"?>',
        "<!-- Written by ptetc_fdm.aircraft.jsbsim_xml.render_planet_xml. GM in ft^3/s^2 (no unit",
        "     attribute: JSBSim then reads the value as given). -->",
        f'<planet name="{name}">',
        f'  <equatorial_radius unit="FT">{num(a)}</equatorial_radius>',
        f'  <polar_radius unit="FT">{num(b)}</polar_radius>',
        f'  <rotation_rate unit="RAD/SEC">{num(rotation_radps)}</rotation_rate>',
        f"  <GM>{num(gm)}</GM>",
        f"  <J2>{num(j2)}</J2>",
        "</planet>",
    ]) + "\n"


def aircraft_xml_path(name: str = DEFAULT_AIRCRAFT, aircraft_dir: Path = AIRCRAFT_DIR) -> Path:
    """Where JSBSim looks for the model: ``<root>/aircraft/<name>/<name>.xml``."""
    return Path(aircraft_dir) / name / f"{name}.xml"


def write_aircraft_xml(params_or_table_path: AircraftParams | str | Path | None = None,
                       out_path: str | Path | None = None, name: str | None = None) -> Path:
    """Render and write the model (default: the committed aircraft/ptetc_uav/ptetc_uav.xml)."""
    if name is None and not isinstance(params_or_table_path, AircraftParams):
        src = coefficient_file() if params_or_table_path is None else Path(params_or_table_path)
        name = str(load_table(src).get("name", DEFAULT_AIRCRAFT))
    text = render_aircraft_xml(params_or_table_path, name=name)
    out = aircraft_xml_path(name or DEFAULT_AIRCRAFT) if out_path is None else Path(out_path)
    _write(out, text)
    return out


# -- the stand-alone doublet script ---------------------------------------------------
#: Where the doublet script and its initialisation file live (JSBSim's layout:
#: scripts in <root>/scripts, initialisation files in the aircraft folder).
SCRIPT_PATH = PROJECT_ROOT / "scripts" / "ptetc_uav_doublet.xml"
INIT_NAME = "doublet_init"
DOUBLET_CSV = "ptetc_uav_doublet.csv"
#: Initial state and inputs of the doublet script (SI).
DOUBLET = {"altitude_m": 100.0, "u_mps": 39.95, "w_mps": 2.0, "theta_deg": 2.0,
           "thrust_N": 700.0, "elevator_rad": -0.05, "doublet_rad": 0.05, "ramp_s": 0.1}


def render_init_xml(name: str = INIT_NAME) -> str:
    """The script's initialisation file (aircraft/<aircraft>/<name>.xml)."""
    d = DOUBLET
    return "\n".join([
        '<?xml version="1.0"?>',
        "<!-- GENERATED FILE: do not edit by hand (ptetc_fdm.aircraft.jsbsim_xml.render_init_xml).",
        "     Initial state of scripts/ptetc_uav_doublet.xml. -->",
        f'<initialize name="{name}">',
        '  <latitude unit="DEG">0</latitude>',
        '  <longitude unit="DEG">0</longitude>',
        f'  <altitudeMSL unit="FT">{num(d["altitude_m"] / M_PER_FT)}</altitudeMSL>',
        f'  <ubody unit="FT/SEC">{num(d["u_mps"] / M_PER_FT)}</ubody>',
        '  <vbody unit="FT/SEC">0</vbody>',
        f'  <wbody unit="FT/SEC">{num(d["w_mps"] / M_PER_FT)}</wbody>',
        '  <phi unit="DEG">0</phi>',
        f'  <theta unit="DEG">{num(d["theta_deg"])}</theta>',
        '  <psi unit="DEG">0</psi>',
        "</initialize>",
    ]) + "\n"


def render_doublet_script(params: AircraftParams | None = None, aircraft: str = DEFAULT_AIRCRAFT,
                          init_name: str = INIT_NAME) -> str:
    """A 10 s JSBSim script at dt = 1 ms: thrust held, an elevator doublet with ramps.

    The stand-alone ``jsbsim`` program overrides the script's dt unless it is run
    with ``--simulation-rate 1000``. Density is pinned to the table's rho; gravity
    and the rotating Earth are JSBSim's defaults (the front end's --planet option
    does not work in jsbsim 1.3.3).
    """
    p = load_params() if params is None else params
    d = DOUBLET
    e0, de, tc = d["elevator_rad"], d["doublet_rad"], d["ramp_s"]
    events = [("elevator doublet: nose up", 2.0, e0 - de),
              ("elevator doublet: nose down", 3.0, e0 + de),
              ("elevator back to trim", 4.0, e0)]
    lines = [
        '<?xml version="1.0"?>',
        "<!-- GENERATED FILE: do not edit by hand (ptetc_fdm.aircraft.jsbsim_xml.render_doublet_script).",
        "     Run it with the jsbsim front end from the project root at 1000 Hz, see the",
        "     command in <description> and docs/jsbsim.md: without the simulation-rate",
        "     option the front end flies at 120 Hz, where the Table 1 aircraft is",
        "     numerically unstable. Writes ptetc_uav_doublet.csv to the output path. -->",
        f'<runscript name="{aircraft} elevator doublet">',
        f"  <description>{aircraft}: {num(d['thrust_N'])} N thrust, elevator doublet of"
        f" +-{num(de)} rad about {num(e0)} rad with {num(tc)} s ramps, 10 s at 1 ms."
        " Run: jsbsim --root . --simulation-rate 1000 --outputpath /tmp"
        " scripts/ptetc_uav_doublet.xml</description>",
        f'  <use aircraft="{aircraft}" initialize="{init_name}"/>',
        f'  <output name="{DOUBLET_CSV}" type="CSV" rate="100">',
        "    <property>simulation/sim-time-sec</property>",
    ]
    lines += [f"    <property>{prop}</property>" for prop in (
        "velocities/vt-fps", "velocities/u-fps", "velocities/v-fps", "velocities/w-fps",
        "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad",
        "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
        "position/h-sl-ft", "aero/alpha-rad", "aero/beta-rad", THRUST, SURFACES[1])]
    lines += [
        "  </output>",
        '  <run start="0" end="10" dt="0.001">',
        f'    <property value="{num(d["thrust_N"])}">{THRUST}</property>',
        f'    <property value="{num(e0)}">{SURFACES[1]}</property>',
        f"    <!-- the table's rho = {num(p.rho)} kg/m^3 in slug/ft^3 -->",
        f'    <property value="{num(p.rho / KGM3_PER_SLUGFT3)}">atmosphere/override/density</property>',
    ]
    for label, t, value in events:
        lines += [
            f'    <event name="{label}">',
            f"      <condition>simulation/sim-time-sec ge {num(t)}</condition>",
            f'      <set name="{SURFACES[1]}" value="{num(value)}" action="FG_RAMP" tc="{num(tc)}"/>',
            "    </event>",
        ]
    lines += [
        '    <event name="final state">',
        "      <condition>simulation/sim-time-sec ge 9.9995</condition>",
        "      <notify>",
    ]
    lines += [f"        <property>{prop}</property>" for prop in (
        "velocities/vt-fps", "attitude/theta-rad", "velocities/q-rad_sec", "position/h-sl-ft")]
    lines += ["      </notify>", "    </event>", "  </run>", "</runscript>"]
    return "\n".join(lines) + "\n"


def _write(path: Path, text: str) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)


def write_all(table_path: str | Path | None = None) -> list[Path]:
    """Regenerate every committed JSBSim file from the coefficient table; without a table,
    also the model of every other aircraft folder in the source tree (e.g. ptetc_uav_actuated)."""
    src = coefficient_file() if table_path is None else Path(table_path)
    name = str(load_table(src).get("name", DEFAULT_AIRCRAFT))
    model = write_aircraft_xml(src, name=name)
    init = aircraft_xml_path(name).parent / f"{INIT_NAME}.xml"
    _write(init, render_init_xml())
    _write(SCRIPT_PATH, render_doublet_script(load_params(src), aircraft=name))
    others = [] if table_path is not None else [
        write_aircraft_xml(t, aircraft_xml_path(t.parent.name), name=t.parent.name)
        for t in sorted(AIRCRAFT_DIR.glob("*/coefficients.yaml")) if t.parent.name != name]
    return [model, init, SCRIPT_PATH] + others


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    for path in write_all(Path(argv[0]) if argv else None):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
