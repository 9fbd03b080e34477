"""Periodic-trajectory (PT) model: exact flight, analytical family, linear stability."""
