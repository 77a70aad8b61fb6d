"""Open-loop input profiles: constants plus steps and doublets, sampled on the time grid."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.scenario.schema import DEG, InputChannel, OpenLoop


def edge(t: np.ndarray, t0: float, ramp: float) -> np.ndarray:
    """Unit step at t0 with a raised-cosine rise of duration ramp (ideal step if ramp = 0)."""
    if ramp <= 0.0:
        return (t >= t0).astype(float)
    s = np.clip((t - t0) / ramp, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * s))


def channel_profile(ch: InputChannel, t: np.ndarray, ramp: float) -> np.ndarray:
    """trim + sum of steps + sum of doublets (+A for width, -A for width, then 0)."""
    u = np.full_like(t, ch.trim, dtype=float)
    for s in ch.steps:
        u += s.amplitude * edge(t, s.t_s, ramp)
    for d in ch.doublets:
        u += d.amplitude * (edge(t, d.t_s, ramp) - 2.0 * edge(t, d.t_s + d.width_s, ramp)
                            + edge(t, d.t_s + 2.0 * d.width_s, ramp))
    return u


def sample_open_loop(profile: OpenLoop, t: np.ndarray):
    """Thrust (K,) in N and surfaces (K, 3) in rad (aileron, elevator, rudder)."""
    thrust = channel_profile(profile.thrust_N, t, profile.ramp_s)
    surfaces = np.column_stack([
        channel_profile(profile.aileron_deg, t, profile.ramp_s),
        channel_profile(profile.elevator_deg, t, profile.ramp_s),
        channel_profile(profile.rudder_deg, t, profile.ramp_s),
    ]) * DEG
    return thrust, surfaces
