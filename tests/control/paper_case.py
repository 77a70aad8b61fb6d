"""The Section 4 scenario built from closed-form arrays (no YAML, no other modules).

Used by the tests and by the experiments behind docs/controller.md:

    PYTHONPATH=. python -m tests.control.paper_case [seconds] [key=value ...] [save=x.npz]

:func:`build` defaults to the recommended configuration (docs/controller.md): certainty
equivalence, model-based neighbour rates, network band mapping, beta2 = beta4 = 0.05,
Tf = 0.3 s, gain cap 0.5, the project's default graph (line 1-2-3, every UAV sees the leader).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from ptetc_fdm.aircraft.params import load_params
from ptetc_fdm.control import gains as G
from ptetc_fdm.control import ptetc as P
from ptetc_fdm.control import rbf, triggers
from ptetc_fdm.plants.analytic import AnalyticPlant
from ptetc_fdm.sim.loop import Disturbances, run_closed_loop, trigger_statistics

DEG = np.pi / 180.0


def lag_reference(t, v0=20.0, segments=((0.0, 40.0, 1.0), (10.0, 55.0, 0.4), (30.0, 60.0, 2.0))):
    """Piecewise first-order lag: from its value at t_s toward target with time constant tau."""
    v = np.empty_like(t)
    vd = np.empty_like(t)
    start = v0
    for s, (ts, target, tau) in enumerate(segments):
        te = segments[s + 1][0] if s + 1 < len(segments) else np.inf
        m = (t >= ts) & (t < te) if s else (t < te)
        ex = np.exp(-(t[m] - ts) / tau)
        v[m] = target + (start - target) * ex
        vd[m] = -(start - target) * ex / tau
        if np.isfinite(te):
            start = target + (start - target) * np.exp(-(te - ts) / tau)
    return v, vd


def paper_references(t):
    v, vd = lag_reference(t)
    z = np.zeros((t.shape[0], 3))
    return P.ReferenceSamples(v, vd, z, z.copy())


def paper_bands(t, n=3):
    """Section 4's state bands (V 0..100, roll, pitch, yaw in rad)."""
    k = t.shape[0]
    hi = np.zeros((k, n, 4))
    hid = np.zeros((k, n, 4))
    hi[:, :, 0] = 100.0
    lo0 = np.zeros((k, n))
    for i in range(n):
        narrow = i == 0
        hi[:, i, 1] = (5.0 if narrow else 12.5) * DEG
        hi[:, i, 2] = ((5.0 if narrow else 10.0) + np.sin(0.1 * t)) * DEG
        hid[:, i, 2] = 0.1 * np.cos(0.1 * t) * DEG
        a = 5.0 if narrow else 15.0
        hi[:, i, 3] = (a * np.exp(-t) + 5.0) * DEG
        hid[:, i, 3] = -a * np.exp(-t) * DEG
    lo = -hi.copy()
    lod = -hid.copy()
    lo[:, :, 0] = lo0
    lod[:, :, 0] = 0.0
    return P.StateBands(lo, hi, lod, hid)


def paper_disturbances(t, n=3, dw_uav1=False):
    k = t.shape[0]
    dv = np.zeros((k, n, 3))
    dv[:, :, 0] = (0.25 * np.sin(t))[:, None]
    dv[:, :, 1] = (0.4 * np.cos(2 * t))[:, None]
    dv[:, :, 2] = (0.3 * np.cos(t))[:, None]
    dw = np.zeros((k, n, 3))
    for i in range(0 if dw_uav1 else 1, n):
        dw[:, i, 0] = 0.3 * np.cos(2 * t)
        dw[:, i, 1] = 0.5 * np.sin(2 * t)
        dw[:, i, 2] = 0.25 * np.sin(t)
    return Disturbances(dv, dw)


def paper_x0(V0=(20.0, 19.5, 20.0), roll=(0.0, -0.5, 0.0), pitch=(1.0, 0.5, 0.0), yaw=(0.0, 0.5, 0.0)):
    """Table 2: positions (NED, z = -100 m), speed along body x, attitudes in deg, rates 0."""
    x0 = np.zeros((3, 12))
    x0[:, 0] = [-20.0, 10.0, 30.0]
    x0[:, 1] = [-10.0, 10.0, -10.0]
    x0[:, 2] = -100.0
    x0[:, 3] = V0
    x0[:, 6] = np.array(roll) * DEG
    x0[:, 7] = np.array(pitch) * DEG
    x0[:, 8] = np.array(yaw) * DEG
    return x0


def far_x0():
    """Far from consensus: V0 spread of 12 m/s around V_d(0) = 20, attitudes up to 5 deg."""
    return paper_x0(V0=(14.0, 20.0, 26.0), roll=(4.0, -5.0, 3.0), pitch=(3.0, -4.0, 5.0),
                    yaw=(5.0, -4.0, 6.0))


def funnel_bands(t, refs, n=3, v0=10.0, v_inf=1.0, a0=8.0, a_inf=1.0, tau=1.0):
    """Tight bands around the reference shrinking as (x0 - x_inf) e^(-t/tau) + x_inf:
    speed in m/s, angles in degrees (all UAVs alike)."""
    k = t.shape[0]
    ex = np.exp(-t / tau)
    wv, wvd = (v0 - v_inf) * ex + v_inf, -(v0 - v_inf) * ex / tau
    wa, wad = ((a0 - a_inf) * ex + a_inf) * DEG, (-(a0 - a_inf) * ex / tau) * DEG
    lo, hi, lod, hid = (np.zeros((k, n, 4)) for _ in range(4))
    lo[:, :, 0] = (refs.V_d - wv)[:, None]
    hi[:, :, 0] = (refs.V_d + wv)[:, None]
    lod[:, :, 0] = (refs.V_d_dot - wvd)[:, None]
    hid[:, :, 0] = (refs.V_d_dot + wvd)[:, None]
    for j in range(3):
        lo[:, :, 1 + j] = (refs.att_d[:, j] - wa)[:, None]
        hi[:, :, 1 + j] = (refs.att_d[:, j] + wa)[:, None]
        lod[:, :, 1 + j] = (refs.att_d_dot[:, j] - wad)[:, None]
        hid[:, :, 1 + j] = (refs.att_d_dot[:, j] + wad)[:, None]
    return P.StateBands(lo, hi, lod, hid)


def complete_graph(n=3):
    return P.Graph(np.ones((n, n)) - np.eye(n), np.ones(n))


def line_graph():
    """The project's default (ptetc_fdm.scenario.topology.paper_default): line 1-2-3, all see the leader."""
    from ptetc_fdm.scenario.topology import paper_default
    top = paper_default()
    return P.Graph(np.asarray(top.adjacency, float), np.asarray(top.leader, float))


def default_nets():
    return rbf.default_speed_net(), rbf.default_rate_net()


TRIGGERS = {
    "periodic": (triggers.periodic(), triggers.periodic()),
    "fixed": (triggers.fixed(1.0), triggers.fixed(1.0 * DEG)),
    "relative": (triggers.relative(0.6, 1.0), triggers.relative(0.5, 1.0 * DEG)),
}


class InputDelayPlant:
    """Wraps a plant so that an input first acts `steps` steps later (like JSBSim's frame order)."""

    def __init__(self, plant, steps=1):
        self.plant, self.steps = plant, steps
        self.n_uav, self.dt = plant.n_uav, plant.dt
        self.input_delay_steps = plant.input_delay_steps + steps

    def reset(self, x0, thrust, surfaces):
        self.queue = [(np.array(thrust, float), np.array(surfaces, float))] * self.steps
        return self.plant.reset(x0, thrust, surfaces)

    def step(self, thrust, surfaces, d_v, d_w):
        self.queue.append((thrust.copy(), surfaces.copy()))
        t, s = self.queue.pop(0)
        return self.plant.step(t, s, d_v, d_w)


def build(seconds=40.0, dt=0.001, trigger="relative", surface_law="certainty_equivalence",
          neighbour="model", mapping="network", graph=None, schedule=None, constants=None,
          refs=None, bands=None, x0=None, dist=None, delay=0, filter_init="rate", g_hat0=0.0,
          check_loop_gain=True, aircraft=None, cross_term=True, gain_cap=0.5, far=False,
          funnel=None):
    t = np.arange(int(round(seconds / dt))) * dt
    if far:
        refs = refs or paper_references(t)
        bands = bands or funnel_bands(t, refs, **(funnel or {}))
        x0 = far_x0() if x0 is None else x0
    ac = aircraft or load_params()
    graph = graph or line_graph()
    schedule = schedule or G.paper_schedule()
    constants = constants or G.paper_constants(Tf=G.RECOMMENDED_TF)
    refs = refs or paper_references(t)
    bands = bands or paper_bands(t)
    tt, st = TRIGGERS[trigger] if isinstance(trigger, str) else trigger
    ctrl = P.build_controller(ac, graph, schedule, constants, tt, st, refs, bands, dt,
                              band_mapping=mapping, surface_law=surface_law, neighbour=neighbour,
                              filter_init=filter_init, g_hat0=g_hat0,
                              check_loop_gain=check_loop_gain, cross_term=cross_term,
                              gain_cap=gain_cap)
    eb = ctrl.bands
    plant = AnalyticPlant(ac, 3, dt)
    if delay:
        plant = InputDelayPlant(plant, delay)
    return dict(t=t, plant=plant, controller=ctrl, tt=tt, st=st, x0=paper_x0() if x0 is None else x0,
                dist=dist or paper_disturbances(t), bands=bands, refs=refs, ebands=eb)


def run(case, **kw):
    return run_closed_loop(case["plant"], case["controller"], case["tt"], case["st"], case["t"],
                           case["x0"], case["dist"], case["bands"], **kw)


def report(case, res, settle=3.0):
    rec = res.recorder
    n = rec.n
    t = rec.t[:n]
    refs = case["refs"]
    ev = rec.signal("e_v_mps")
    ea = rec.signals[:n, :, 7:10] / DEG
    verr = rec.obs[:n, :, 12] - refs.V_d[:n, None]
    aerr = rec.obs[:n, :, 6:9] / DEG - refs.att_d[:n, None, :] / DEG
    after = t >= settle
    out = {"steps": n, "stopped": res.stopped}
    if after.any():
        out["max|e_v| after Tc (m/s)"] = np.nanmax(np.abs(ev[after]), axis=0).round(4).tolist()
        out["max|V-Vd| after Tc (m/s)"] = np.abs(verr[after]).max(axis=0).round(4).tolist()
        out["max|e_att| after Tc (deg)"] = np.nanmax(np.abs(ea[after]), axis=0).round(4).tolist()
        out["max|att-att_d| after Tc (deg)"] = np.abs(aerr[after]).max(axis=0).round(4).tolist()
    for name, err, tol in (("V", ev, 0.5), ("att", np.abs(ea).max(axis=2), 0.5)):
        err = np.abs(err)
        settle_t = []
        for i in range(err.shape[1]):
            bad = np.nonzero(~(err[:, i] <= tol))[0]
            settle_t.append(0.0 if bad.size == 0 else round(float(t[min(bad[-1] + 1, n - 1)]), 3))
        out[f"settling time |e_{name}|<={tol} (s)"] = settle_t
    out["violations"] = res.monitor.violations.tolist()
    out["worst state margin (m/s, deg)"] = np.round(res.monitor.worst * np.array([1, 1 / DEG, 1 / DEG, 1 / DEG]), 3).tolist()
    for ch, fired in (("thrust", rec.fired_thrust[:n]), ("surfaces", rec.fired_surf[:n])):
        s = trigger_statistics(fired, t)
        out[f"{ch} events"] = s["events"].tolist()
        out[f"{ch} min gap (ms)"] = (s["min_gap"] * 1e3).round(3).tolist()
        out[f"{ch} median gap (ms)"] = (s["median_gap"] * 1e3).round(3).tolist()
        out[f"{ch} one-step gaps (%)"] = (s["one_step_share"] * 100).round(1).tolist()
    out["thrust cmd range (N)"] = [float(np.nanmin(rec.thrust_cmd[:n])), float(np.nanmax(rec.thrust_cmd[:n]))]
    out["thrust held range (N)"] = [float(np.nanmin(rec.thrust_held[:n])), float(np.nanmax(rec.thrust_held[:n]))]
    out["surf held max (deg)"] = (np.nanmax(np.abs(rec.surf_held[:n]), axis=(0, 1)) / DEG).round(3).tolist()
    early = t < 1.0
    if early.any():
        out["surf held max before 1 s (deg)"] = (np.nanmax(np.abs(rec.surf_held[:n][early]), axis=(0, 2)) / DEG).round(1).tolist()
        out["thrust held range before 1 s (N)"] = [round(float(np.nanmin(rec.thrust_held[:n][early])), 1), round(float(np.nanmax(rec.thrust_held[:n][early])), 1)]
    late = t >= 1.0
    if late.any():
        out["surf held max after 1 s (deg)"] = (np.nanmax(np.abs(rec.surf_held[:n][late]), axis=(0, 1)) / DEG).round(2).tolist()
        out["thrust held range after 1 s (N)"] = [round(float(np.nanmin(rec.thrust_held[:n][late])), 1), round(float(np.nanmax(rec.thrust_held[:n][late])), 1)]
    return out


if __name__ == "__main__":
    secs = float(sys.argv[1]) if len(sys.argv) > 1 else 3.0
    kw = dict(a.split("=") for a in sys.argv[2:])
    if "delay" in kw:
        kw["delay"] = int(kw["delay"])
    if "g_hat0" in kw:
        kw["g_hat0"] = float(kw["g_hat0"])
    save = kw.pop("save", None)
    case = build(secs, **kw)
    t0 = time.perf_counter()
    try:
        res = run(case)
    except Exception as exc:  # noqa: BLE001
        print("STOPPED:", exc)
        res = exc.result
    print(f"wall {time.perf_counter() - t0:.1f} s")
    for k, v in report(case, res).items():
        print(f"{k}: {v}")
    if save:
        r = res.recorder
        np.savez_compressed(save, t=r.t[:r.n], obs=r.obs[:r.n], thrust_cmd=r.thrust_cmd[:r.n],
                            surf_cmd=r.surf_cmd[:r.n], thrust_held=r.thrust_held[:r.n],
                            surf_held=r.surf_held[:r.n], fired_thrust=r.fired_thrust[:r.n],
                            fired_surf=r.fired_surf[:r.n], signals=r.signals[:r.n],
                            V_d=case["refs"].V_d[:r.n])

