"""The control law of Han et al. 2025 (Section 3.2) and its event triggers.

- :mod:`.transform`  eq. (11)-(12), the state transition
- :mod:`.triggers`   periodic / fixed / relative rules (eq. 31, 58), zero-order hold
- :mod:`.rbf`        Gaussian RBF bases (Lemma 7)
- :mod:`.filters`    the prescribed-time command filter (66)
- :mod:`.gains`      typed per-UAV gains with time switches, Section 4's values
- :mod:`.ptetc`      the law (23)-(35), (58)-(66) and :class:`PTETCController`

See docs/controller.md for every reading and choice.
"""

from ptetc_fdm.control.gains import (GainSchedule, Gains, LawConstants, Switch, make_gains,
                                     paper_constants, paper_schedule)
from ptetc_fdm.control.ptetc import (BAND_VARIABLES, SIGNAL_NAMES, ErrorBands, Graph,
                                     PTETCController, ReferenceSamples, StateBands, Thresholds,
                                     build_controller, error_bands, neighbour_loop_gain, thresholds_from_triggers)
from ptetc_fdm.control.rbf import RBFNet, default_rate_net, default_speed_net, grid_net
from ptetc_fdm.control.triggers import TriggerSpec, fixed, make_trigger, periodic, relative

__all__ = [
    "BAND_VARIABLES", "SIGNAL_NAMES", "ErrorBands", "GainSchedule", "Gains", "Graph",
    "LawConstants", "PTETCController", "RBFNet", "default_rate_net", "default_speed_net", "ReferenceSamples", "StateBands", "Switch",
    "Thresholds", "TriggerSpec", "build_controller", "error_bands", "fixed", "grid_net", "make_gains",
    "make_trigger", "neighbour_loop_gain", "paper_constants", "paper_schedule", "periodic",
    "relative", "thresholds_from_triggers",
]
