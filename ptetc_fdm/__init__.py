"""ptetc-fdm: a JSBSim-backed testbench for the event-triggered prescribed-time
tracking control law of Han et al., Machines 2025, 13(3), 192."""

__version__ = "0.1.0"
