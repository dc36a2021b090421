"""Type stubs of moving_mass (the Rust extension moving_mass._native)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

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

_Value = Union[float, int, str]
_Array = npt.NDArray[np.float64]

class InputError(ValueError):
    """Bad input. The message is the command line tool's one line."""

    field: str
    """The key path (``profile.decel_time``) or the argument's name (``positions``)."""

class NumericalError(RuntimeError):
    """A numerical failure of the analysis (a singular or non-finite system)."""

def examples() -> List[str]:
    """The names of the built-in example scenarios (``example1``, ``midspan-stop``, ...)."""

@final
class Scenario:
    """A scenario: the inputs of a scenario file, in SI units.

    Values are read and set with the key paths of ``sweep --vary``:
    ``s["profile.decel_time"] = 0.5``, ``s["beam.length"]``.
    """

    @staticmethod
    def example(name: str) -> Scenario:
        """A built-in example by name (see :func:`examples`)."""
    @staticmethod
    def from_toml(text: str) -> Scenario:
        """A scenario from TOML text (the scenario file format)."""
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scenario:
        """A scenario file; ``profile.file`` is resolved against its directory."""
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Scenario:
        """A scenario from a dict shaped like the TOML file."""
    def __getitem__(self, key: str, /) -> _Value:
        """The value at a key path, e.g. ``"beam.length"`` (m)."""
    def __setitem__(self, key: str, value: _Value, /) -> None:
        """Sets the value at a key path; raises :class:`InputError` for an unknown key."""
    def to_toml(self) -> str:
        """The scenario as TOML text."""
    def to_dict(self) -> Dict[str, Any]:
        """The scenario as a dict shaped like the TOML file."""
    def copy(self) -> Scenario:
        """An independent copy."""
    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, _memo: Any) -> Scenario: ...
    def __eq__(self, other: object, /) -> bool: ...

@final
class Simulation:
    """The result of :func:`simulate`."""

    @property
    def summary(self) -> Dict[str, Any]:
        """The summary: a dict with the keys of ``summary.json``."""
    @property
    def timeseries(self) -> Dict[str, _Array]:
        """The columns of ``timeseries.csv`` (``time_s``, ``dynamic_deflection_m``, ...)."""

def simulate(scenario: Scenario) -> Simulation:
    """Runs one simulation (the GIL is released while it runs)."""

def modal(
    scenario: Scenario,
    positions: Union[int, Sequence[float], None] = None,
    modes: int = 3,
    axial: bool = False,
) -> Dict[str, Any]:
    """Natural frequencies with the mass at rest: a dict with the structure of ``modal --json``.

    ``positions`` is a count evenly spread from the start to the stop (default 21) or a sequence
    of positions in m from A; ``modes`` the number of modes of each family, lowest first;
    ``axial`` adds the axial modes (``axial_hz``) to the bending ones (``bending_hz``).
    """

def sweep(
    scenario: Scenario,
    vary: Mapping[str, Union[Sequence[_Value], npt.ArrayLike]],
    tie: Optional[Mapping[str, str]] = None,
    threads: Optional[int] = None,
) -> Dict[str, Union[_Array, List[Any]]]:
    """Runs the scenario over a grid (the first key of ``vary`` varies fastest).

    ``tie`` sets keys from expressions of others (``{"profile.accel_time": "profile.decel_time"}``).
    Returns the columns of ``results.csv``: numpy float64 arrays for numeric columns (NaN where a
    point failed), lists for text columns (``error``). ``threads`` limits the cores used.
    Ctrl-C stops it (``KeyboardInterrupt``).
    """

def tune(
    scenario: Scenario,
    threads: Optional[int] = None,
    *,
    kinds: Sequence[str] = ...,
    move_time: Optional[float] = ...,
    payload_range: Tuple[float, float] = ...,
    max_residual: Optional[float] = ...,
    objective: Optional[str] = ...,
    rope_range: Tuple[float, float] = ...,
    max_sway: Optional[float] = ...,
    **options: Any,
) -> Dict[str, Any]:
    """Designs a profile: a dict with the structure of ``tune.json`` plus ``recommended_toml``.

    The keyword options are the fields of ``tune.json``'s ``options`` (unset ones keep their
    defaults): ``kinds`` from ``trapezoidal``, ``s-curve``, ``shaped``, ``limits`` (under drive
    limits only), ``cycloidal`` (default:
    all); ``move_time`` in s (default: the scenario's); ``payload_range`` (LO, HI) factors of
    the robustness band; ``max_residual`` a bound on the Region-2 deflection rms, m (the
    objective becomes the shortest move). With a ``[payload]``: ``objective`` ``"girder"``,
    ``"sway"`` or ``"both"`` (default ``"both"``; ``"girder"`` without a payload);
    ``rope_range`` (LO, HI) rope-length factors of the robustness band (default (0.9, 1.1),
    0 < LO ≤ HI ≤ 10); ``max_sway`` with ``max_residual`` a bound on the Region-2 sway-angle
    rms, rad in (0, π/2]. ``threads`` limits the cores; Ctrl-C stops it
    (``KeyboardInterrupt``).
    """
