"""Plants: the paper's analytic model and JSBSim, behind one interface."""

from __future__ import annotations

from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.plants.base import OBS_NAMES, Plant, observe

__all__ = ["OBS_NAMES", "Plant", "make_plant", "observe"]


def make_plant(kind: str, params: AircraftParams, n_uav: int, dt: float,
               environment: str = "matched", aircraft: str = "ptetc_uav", actuators=None, wind=None,
               n_steps: int = 0) -> Plant:
    """Build the named plant ('analytic' or 'jsbsim'), with the aircraft's actuators
    (:class:`ptetc_fdm.aircraft.actuators.Actuators`; None: ideal); with ``wind`` (a
    :class:`ptetc_fdm.world.wind.WindSpec`) it flies that wind over n_steps steps. The
    aircraft's stall and propulsion sections (:func:`ptetc_fdm.aircraft.params.load_extras`)
    come from its coefficient file: JSBSim flies both, the analytic plant the propulsion's
    throttle mapping."""
    from ptetc_fdm.aircraft.params import coefficient_file, load_extras
    extras = load_extras(coefficient_file(aircraft))
    if kind == "analytic":
        from ptetc_fdm.plants.analytic import AnalyticPlant
        plant = AnalyticPlant(params, n_uav, dt, actuators=actuators, propulsion=extras.propulsion)
    elif kind == "jsbsim":
        from ptetc_fdm.plants.jsbsim import JSBSimPlant
        plant = JSBSimPlant(params, n_uav, dt, environment=environment, aircraft=aircraft,
                            actuators=actuators, extras=extras)
    else:
        raise ValueError(f"unknown plant {kind!r}")
    if wind is not None:
        plant.set_wind(wind, n_steps)
    return plant
