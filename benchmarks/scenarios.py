"""Scenarios for the benchmarks: the paper scenario and its N-UAV generalisation."""

from __future__ import annotations

from pathlib import Path

from ptetc_fdm.scenario import schema as sc
ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper.yaml"


def paper(duration_s: float | None = None, **changes) -> sc.Scenario:
    """scenarios/paper.yaml, optionally shortened or otherwise changed."""
    scen = sc.load(PAPER)
    if duration_s is not None:
        changes["duration_s"] = duration_s
    return scen.with_changes(**changes) if changes else scen


def ring_team(n: int, duration_s: float, **changes) -> sc.Scenario:
    """The paper scenario with n UAVs on a ring (ptetc_fdm.scenario.topology.ring), every UAV
    seeing the reference; UAV i takes the Table 2 start, bands, gains and disturbances of
    paper UAV ((i - 1) mod 3) + 1, shifted 60 m north per group of three."""
    base = sc.load(PAPER)
    data = base.model_dump()
    uavs = []
    for i in range(n):
        u = dict(data["uavs"][i % 3])
        u["x_m"] = u["x_m"] + 60.0 * (i // 3)
        uavs.append(u)
    data["uavs"] = uavs
    edges = [[i, i + 1] for i in range(1, n)] + ([[n, 1]] if n >= 3 else [])
    data["topology"] = {"edges": edges, "leader": list(range(1, n + 1))}
    ctrl = dict(data["controller"])
    gains = dict(ctrl["gains"])
    for name, value in gains.items():
        if isinstance(value, list) and len(value) == 3 and isinstance(value[0], list):
            gains[name] = [value[i % 3] for i in range(n)]
    ctrl["gains"] = gains
    ctrl["switches"] = [dict(s, uav=u) for s in ctrl["switches"] for u in range(1, n + 1)
                        if (u - 1) % 3 == s["uav"] - 1]
    data["controller"] = ctrl
    dist = dict(data["disturbances"])
    dw = dist.get("d_w_radps2") or {}
    if isinstance(dw, dict):
        dist["d_w_radps2"] = {u: dw[(u - 1) % 3 + 1] for u in range(1, n + 1) if ((u - 1) % 3 + 1) in dw}
    data["disturbances"] = dist
    data["duration_s"] = duration_s
    data["name"] = f"ring{n}"
    data.update(changes)
    return sc._validate(data, f"{PAPER} (ring of {n})")
