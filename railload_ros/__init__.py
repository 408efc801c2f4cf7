"""Wheel-rail loads of a rail-mounted excavator from its stroke and pressure sensors."""
