"""The control law of Han et al. 2025 (Section 3.2) and its event triggers.

- :mod:`.transform`  eq. (11)-(12), the state transition
- :mod:`.triggers`   periodic / fixed / relative rules (eq. 31, 58), zero-order hold
- :mod:`.rbf`        Gaussian RBF bases (Lemma 7)
- :mod:`.filters`    the prescribed-time command filter (66)
- :mod:`.gains`      typed per-UAV gains with time switches, Section 4's values
- :mod:`.law_types` option codes, signal names and the containers the parts share
- :mod:`.graph`      consensus errors (23), (28) over the graph's links
- :mod:`.velocity`   the speed subsystem (9), (33)-(35)
- :mod:`.attitude`   the attitude subsystem (60)-(63), (65)
- :mod:`.neighbours` what UAVs broadcast and sum from neighbours; the neighbour loop gain
- :mod:`.error_bands` consensus-error bands (24), (29) from the state bands
- :mod:`.linalg`, :mod:`.feedback` 3x3 tuple algebra; the prescribed-time feedback
- :mod:`.ptetc`      the per-step kernel chaining them and :class:`PTETCController`

See docs/controller.md for every reading and choice.
"""

from ptetc_fdm.control.error_bands import error_bands
from ptetc_fdm.control.gains import (
                                     Gains,
                                     GainSchedule,
                                     LawConstants,
                                     Switch,
                                     make_gains,
                                     paper_constants,
                                     paper_schedule,
)
from ptetc_fdm.control.law_types import (
                                     BAND_VARIABLES,
                                     SIGNAL_NAMES,
                                     ErrorBands,
                                     Graph,
                                     ReferenceSamples,
                                     StateBands,
                                     Thresholds,
)
from ptetc_fdm.control.neighbours import neighbour_loop_gain
from ptetc_fdm.control.ptetc import PTETCController, build_controller, thresholds_from_triggers
from ptetc_fdm.control.rbf import RBFNet, default_rate_net, default_speed_net, grid_net
from ptetc_fdm.control.triggers import TriggerSpec, fixed, make_trigger, periodic, relative

__all__ = [
    "BAND_VARIABLES", "SIGNAL_NAMES", "ErrorBands", "GainSchedule", "Gains", "Graph",
    "LawConstants", "PTETCController", "RBFNet", "default_rate_net", "default_speed_net", "ReferenceSamples", "StateBands", "Switch",
    "Thresholds", "TriggerSpec", "build_controller", "error_bands", "fixed", "grid_net", "make_gains",
    "make_trigger", "neighbour_loop_gain", "paper_constants", "paper_schedule", "periodic",
    "relative", "thresholds_from_triggers",
]
