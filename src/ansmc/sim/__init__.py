"""Simulation: integrators, plant, scenario and closed loop."""
