"""The scenario's sensors and network for a run, and the log columns they add.

:func:`build_effects` checks the ``sensors:`` and ``network:`` sections against the run
(step, graph, law) and returns an :class:`Effects`, whose :meth:`Effects.make` gives fresh
models for each run (they hold the state of a run); the columns exist only when their
effect is on, so a scenario without them logs exactly as before.
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.control.law_types import Graph
from ptetc_fdm.errors import ConfigError, raise_all
from ptetc_fdm.plants import OBS_NAMES
from ptetc_fdm.scenario.sensors import GROUPS as SENSOR_GROUPS, sensor_model
from ptetc_fdm.scenario.topology import Topology, TopologyError
from ptetc_fdm.world.network import STATUS_NAMES, ActuatorNetwork, BroadcastNetwork

#: log.csv columns with sensors on: what the law saw of each observation column.
MEAS_COLUMNS = tuple("meas_" + name for name in OBS_NAMES)
#: log.csv columns with network.actuators on: the controller's last value sent (the held
#: columns are then what the actuators hold: the last value delivered).
SENT_COLUMNS = ("Tx_sent_N", "da_sent_rad", "de_sent_rad", "dr_sent_rad")
#: events.csv columns with network.actuators on.
NETWORK_EVENT_COLUMNS = ("status", "t_delivered_s")

DESCRIPTIONS = {
    **{m: (OBS_NAMES[i].rsplit("_", 1)[1].replace("mps", "m/s").replace("radps", "rad/s"),
           f"{OBS_NAMES[i]} as the sensors measured it (sensors: on)") for i, m in enumerate(MEAS_COLUMNS)},
    "Tx_sent_N": ("N", "thrust the controller last sent (network.actuators: on)"),
    "da_sent_rad": ("rad", "aileron the controller last sent (network.actuators: on)"),
    "de_sent_rad": ("rad", "elevator the controller last sent (network.actuators: on)"),
    "dr_sent_rad": ("rad", "rudder the controller last sent (network.actuators: on)"),
}
EVENT_DESCRIPTIONS = {
    "status": ("", "delivered, dropped, or in_flight (due after the run's end) (network.actuators: on)"),
    "t_delivered_s": ("s", "when the actuator applied it (blank unless delivered) (network.actuators: on)"),
}


class Effects:
    """What a run's sensors and network are; :meth:`make` builds them for one run."""

    def __init__(self, scenario, n_steps: int, directed: bool, graph_switches=()):
        self.scenario, self.n_steps, self.directed = scenario, n_steps, directed
        #: [(t_s, control.law_types.Graph), ...] of network.switches.
        self.graph_switches = list(graph_switches)

    @property
    def sensors_on(self) -> bool:
        return self.scenario.sensors is not None

    @property
    def actuators_on(self) -> bool:
        net = self.scenario.network
        return net is not None and net.actuators is not None

    @property
    def broadcast_on(self) -> bool:
        net = self.scenario.network
        return net is not None and net.broadcast is not None

    def make(self, controller=None):
        """(sensors, actuator links, broadcast network), each None when off; a broadcast
        goes over the links of ``controller`` (a prescribed-time or a user law) and is attached to it."""
        scen = self.scenario
        dt, n, seed = scen.dt_s, scen.n_uav, scen.seed
        sensors = sensor_model(scen.sensors, dt, n, seed) if self.sensors_on else None
        links = (ActuatorNetwork(scen.network.actuators.spec(), dt, n, seed, self.n_steps)
                 if self.actuators_on else None)
        broadcast = None
        if self.broadcast_on:
            bc = scen.network.broadcast
            receivers, senders = controller.link_pairs
            period = 1 if bc.rate_hz is None else round(1.0 / (bc.rate_hz * dt))
            broadcast = BroadcastNetwork(bc.spec(), dt, seed, receivers, senders, period, self.down())
            controller.attach_broadcast(broadcast.max_delay + 1)
        return sensors, links, broadcast

    def down(self) -> dict:
        """{(receiver, sender) 0-based: [(k0, k1), ...]} of the failures."""
        out = {}
        dt = self.scenario.dt_s
        for f in self.scenario.network.failures:
            i, j = f.edge[0] - 1, f.edge[1] - 1
            window = (int(round(f.from_s / dt)), int(round(f.to_s / dt)))
            for pair in ([(j, i)] if self.directed else [(j, i), (i, j)]):
                out.setdefault(pair, []).append(window)
        return out


def log_columns(scenario) -> tuple:
    """The log.csv columns of the sensors and the network that a scenario switches on."""
    net = scenario.network
    return ((MEAS_COLUMNS if scenario.sensors is not None else ())
            + (SENT_COLUMNS if net is not None and net.actuators is not None else ()))


def _longer_than_run(scenario, n_steps: int) -> list:
    """ConfigErrors of the sensor groups whose delay or sample period is not shorter than the
    run's n_steps steps: the law would see nothing measured after t = 0."""
    out = []
    for name, _, _ in SENSOR_GROUPS:
        ch = getattr(scenario.sensors, name)
        if ch is None:
            continue
        if ch.delay_steps >= n_steps:
            out.append(ConfigError(scenario.source, f"sensors.{name}.delay_steps", f"{ch.delay_steps} steps, not "
                                   f"shorter than the run ({n_steps} steps): nothing measured would arrive"))
        if ch.rate_hz is not None and round(1.0 / (ch.rate_hz * scenario.dt_s)) >= n_steps:
            out.append(ConfigError(scenario.source, f"sensors.{name}.rate_hz", f"{ch.rate_hz:g} Hz samples once in "
                                   f"the run (duration_s = {scenario.duration_s:g}): no sample after t = 0"))
    return out


def build_effects(scenario, n_steps: int, topology, law: str) -> Effects:
    """The run's Effects; raises ConfigError(s) for what the run cannot do."""
    problems = []
    src = scenario.source
    if scenario.sensors is not None:
        try:
            sensor_model(scenario.sensors, scenario.dt_s, scenario.n_uav, scenario.seed)
        except ValueError as err:
            field, reason = str(err).split(": ", 1)
            problems.append(ConfigError(src, "sensors." + field, reason))
        problems += _longer_than_run(scenario, n_steps)
    net = scenario.network
    switches = []
    if net is not None:
        for m, sw in enumerate(net.switches):
            field = f"network.switches[{m}]"
            if sw.t_s >= scenario.duration_s:
                problems.append(ConfigError(src, field + ".t_s", f"{sw.t_s:g} s is not inside the run "
                                            f"(duration_s = {scenario.duration_s:g})"))
            try:
                top = Topology.from_data(sw.topology, scenario.n_uav)
                switches.append((sw.t_s, Graph(top.adjacency, top.leader)))
            except TopologyError as err:
                problems.append(ConfigError(src, field + ".topology" + (f".{err.field}" if err.field else ""),
                                            err.reason))
        if net.switches and law == "baseline":
            problems.append(ConfigError(src, "network.switches", "the baseline does not switch its graph "
                                        "(law: ptetc or your own law does)"))
        bc = net.broadcast
        if bc is not None and bc.rate_hz is not None and round(1.0 / (bc.rate_hz * scenario.dt_s)) < 1:
            problems.append(ConfigError(src, "network.broadcast.rate_hz",
                                        f"{bc.rate_hz:g} Hz is faster than one packet per step "
                                        f"(dt_s = {scenario.dt_s:g}: at most {1.0 / scenario.dt_s:g} Hz)"))
        if bc is not None and law == "baseline":
            problems.append(ConfigError(src, "network.broadcast", "the baseline does not receive its "
                                        "neighbours through the network (law: ptetc or your own law does)"))
        for name, link in (("actuators", net.actuators), ("broadcast", bc)):
            if link is not None and link.latency_s >= scenario.duration_s:
                problems.append(ConfigError(src, f"network.{name}.latency_s", f"{link.latency_s:g} s is not "
                                            f"shorter than the run (duration_s = {scenario.duration_s:g}): no "
                                            "packet would arrive"))
        if bc is not None and bc.rate_hz is not None and round(1.0 / (bc.rate_hz * scenario.dt_s)) >= n_steps:
            problems.append(ConfigError(src, "network.broadcast.rate_hz", f"{bc.rate_hz:g} Hz sends once in the "
                                        f"run (duration_s = {scenario.duration_s:g}): no packet after t = 0"))
        for m, f in enumerate(net.failures):
            if f.from_s >= scenario.duration_s:
                problems.append(ConfigError(src, f"network.failures[{m}].from_s", f"{f.from_s:g} s is not inside "
                                            f"the run (duration_s = {scenario.duration_s:g})"))
        if net.failures and bc is None:
            problems.append(ConfigError(src, "network.failures", "an edge failure loses broadcast packets: "
                                        "give network.broadcast too"))
        for m, f in enumerate(net.failures):
            i, j = f.edge
            field = f"network.failures[{m}].edge"
            if not (1 <= i <= scenario.n_uav and 1 <= j <= scenario.n_uav):
                problems.append(ConfigError(src, field, f"UAV numbers are 1..{scenario.n_uav}, got {[i, j]}"))
            elif topology is not None and not any(a[j - 1, i - 1] for a in
                                                  [topology.adjacency] + [g.adjacency for _, g in switches]):
                problems.append(ConfigError(src, field, f"UAVs {i} and {j} are not linked in the topology "
                                            "(nothing to fail)"))
    raise_all(problems)
    return Effects(scenario, n_steps, bool(getattr(topology, "directed", False)), switches)


def network_events_bytes(rec) -> bytes:
    """events.csv lines (no header) with network.actuators on: the value sent (not the one
    held), its status and delivery time; the order of the plain events.csv."""
    n = rec.rows
    sent, status, deliver = rec.extra["sent"][:n], rec.extra["net_status"][:n], rec.extra["net_deliver"][:n]
    lines = []
    for ch, fired in enumerate((rec.fired_thrust[:n], rec.fired_surf[:n])):
        for k, i in zip(*np.nonzero(fired)):
            vals = (f"{sent[k, i, 0]:.10g},,," if ch == 0
                    else "," + ",".join(f"{x:.10g}" for x in sent[k, i, 1:]))
            st = int(status[k, i, ch])
            when = f"{deliver[k, i, ch]:.10g}" if st == 1 else ""
            lines.append((rec.t[k], i, ch, f"{rec.t[k]:.10g},{i + 1},{('thrust', 'surfaces')[ch]},{vals},"
                          f"{STATUS_NAMES[st]},{when}\n"))
    lines.sort(key=lambda r: (r[0], r[1], r[2]))
    return "".join(line for *_, line in lines).encode("latin1")
