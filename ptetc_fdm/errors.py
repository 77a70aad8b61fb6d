"""The project's error types: each renders as one line for the command line."""

from __future__ import annotations

from pathlib import Path


class ConfigError(Exception):
    """Bad input: names the file, the field and what is wrong (exit status 2).

    Parameters
    ----------
    path : str or Path
        The file (or the option, '--set').
    field : str
        The field at fault, dotted ('uavs[1].V_mps'); '' for the file as a whole.
    reason : str
        What is wrong.
    """

    def __init__(self, path: Path | str, field: str, reason: str):
        self.path = str(path)
        self.field = field
        self.reason = reason
        where = f"{self.path}: {field}" if field else self.path
        super().__init__(f"{where}: {reason}")


class SimulationStopped(Exception):
    """A run stopped part-way (band exit, non-finite value); its logs are kept (exit status 1)."""


class RunInterrupted(SimulationStopped):
    """A run ended by SIGINT or SIGTERM after writing its directory (exit status 128 + signum)."""

    def __init__(self, signum: int, message: str):
        super().__init__(message)
        self.signum = signum
