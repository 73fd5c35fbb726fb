"""Canonical benchmark cases with analytic answers (free wheelset Klingel, restrained wheelset
Hopf point, curve equilibrium shift)."""

from bogie_cli.benchmarks.wheelsets import (
    curve_equilibrium_shift,
    free_wheelset,
    klingel_wavelength,
    restrained_wheelset,
    restrained_wheelset_critical_speed,
    restrained_wheelset_hunting_frequency,
    rigid_bogie,
)

__all__ = [
    "curve_equilibrium_shift",
    "free_wheelset",
    "klingel_wavelength",
    "restrained_wheelset",
    "restrained_wheelset_critical_speed",
    "restrained_wheelset_hunting_frequency",
    "rigid_bogie",
]
