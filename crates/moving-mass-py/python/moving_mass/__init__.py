"""moving_mass: simulate a beam carrying a moving mass and design motion profiles that stop it
without residual vibration.

The Python face of the Rust library `moving-mass`: every call runs the library, so the numbers
equal the command line tool's to the last bit. SI units throughout; dict keys and array names
carry their units (``dynamic_deflection_m``, ``f1_stop_hz``).

>>> import moving_mass as mm
>>> s = mm.Scenario.example("midspan-stop")
>>> s["profile.decel_time"] = 0.5
>>> r = mm.simulate(s)
>>> r.summary["rms"]["residual"]["dynamic_deflection_m"]  # doctest: +SKIP
"""

from ._native import (
    InputError,
    NumericalError,
    Scenario,
    Simulation,
    examples,
    modal,
    simulate,
    sweep,
    tune,
)

__all__ = [
    "InputError",
    "NumericalError",
    "Scenario",
    "Simulation",
    "examples",
    "modal",
    "simulate",
    "sweep",
    "tune",
]
