"""Summaries and figures computed from a run's logs."""
