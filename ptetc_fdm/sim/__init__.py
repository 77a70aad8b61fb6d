"""The closed loop (loop), a scenario to a run (runner), the logs (record)."""
