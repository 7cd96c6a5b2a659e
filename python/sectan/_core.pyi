"""
sectan core: guaranteed brackets lower(t) <= y(t) <= upper(t) for y' + R(y) = F(t)
"""

from collections.abc import Sequence
import enum
from typing import Annotated, overload

import numpy
from numpy.typing import NDArray

from sectan._core import forcing as forcing


class CurvatureError(ValueError):
    pass

class InvalidArgument(ValueError):
    pass

class ForcingError(RuntimeError):
    pass

class DomainError(RuntimeError):
    pass

class BlowUpError(RuntimeError):
    pass

class SolverError(RuntimeError):
    pass

class InputError(RuntimeError):
    pass

class Options:
    """
    How to partition y: width_tol (adaptive) or edges (explicit), not both; neither means width_tol = 1e-6. Safety limits turn a blow-up or endless switching into an error.
    """

    def __init__(self, *, width_tol: float | None = None, edges: Sequence[float] = [], anchor: float | None = None, horizon: float | None = None, forcing_tol: float = 0.0, max_intervals: int = 1000000, max_segments: int = 50000000, max_refinements: int = 10) -> None: ...

    @property
    def width_tol(self) -> float | None:
        """adaptive mode: upper - lower <= width_tol on [t0, t_end]"""

    @width_tol.setter
    def width_tol(self, arg: float | None, /) -> None: ...

    @property
    def edges(self) -> list[float]:
        """explicit mode: strictly increasing edges of the sub-intervals"""

    @edges.setter
    def edges(self, arg: Sequence[float], /) -> None: ...

    @property
    def anchor(self) -> float | None:
        """where the adaptive partition starts (default: y0)"""

    @anchor.setter
    def anchor(self, arg: float | None, /) -> None: ...

    @property
    def horizon(self) -> float | None:
        """
        time scale of the strip measure (default: t_end - t0; 3600 s for a stepper)
        """

    @horizon.setter
    def horizon(self, arg: float | None, /) -> None: ...

    @property
    def forcing_tol(self) -> float:
        """band allowed when a callable is resampled (0: from width_tol)"""

    @forcing_tol.setter
    def forcing_tol(self, arg: float, /) -> None: ...

    @property
    def max_intervals(self) -> int: ...

    @max_intervals.setter
    def max_intervals(self, arg: int, /) -> None: ...

    @property
    def max_segments(self) -> int: ...

    @max_segments.setter
    def max_segments(self, arg: int, /) -> None: ...

    @property
    def max_refinements(self) -> int: ...

    @max_refinements.setter
    def max_refinements(self, arg: int, /) -> None: ...

    def __getstate__(self) -> tuple[float | None, list[float], float | None, float | None, float, int, int, int]: ...

    def __setstate__(self, arg: tuple[float | None, Sequence[float], float | None, float | None, float, int, int, int], /) -> None: ...

    def __repr__(self) -> str: ...

class PowerLaw:
    """R(y) = d * y**l (l != 0, 1; for non-integer l defined for y >= 0)"""

    def __init__(self, d: float, l: float) -> None: ...

    @property
    def d(self) -> float: ...

    @d.setter
    def d(self, arg: float, /) -> None: ...

    @property
    def l(self) -> float: ...

    @l.setter
    def l(self, arg: float, /) -> None: ...

    def value(self, y: float) -> float: ...

    def derivative(self, y: float) -> float: ...

    def __getstate__(self) -> tuple[float, float]: ...

    def __setstate__(self, arg: tuple[float, float], /) -> None: ...

    def __repr__(self) -> str: ...

class SignedPowerLaw:
    """R(y) = d * |y|**l * sign(y): opposes motion astern too (l > 0, l != 1)"""

    def __init__(self, d: float, l: float) -> None: ...

    @property
    def d(self) -> float: ...

    @d.setter
    def d(self, arg: float, /) -> None: ...

    @property
    def l(self) -> float: ...

    @l.setter
    def l(self, arg: float, /) -> None: ...

    def value(self, y: float) -> float: ...

    def derivative(self, y: float) -> float: ...

    def __getstate__(self) -> tuple[float, float]: ...

    def __setstate__(self, arg: tuple[float, float], /) -> None: ...

    def __repr__(self) -> str: ...

class PowerSum:
    """
    R(y) = sum c_i * y**p_i from [(c_i, p_i), ...]; inflection points become edges
    """

    def __init__(self, terms: Sequence[tuple[float, float]]) -> None: ...

    @property
    def terms(self) -> list[tuple[float, float]]: ...

    def value(self, y: float) -> float: ...

    def derivative(self, y: float) -> float: ...

    def __getstate__(self) -> tuple[list[tuple[float, float]]]: ...

    def __setstate__(self, arg: tuple[Sequence[tuple[float, float]]], /) -> None: ...

    def __repr__(self) -> str: ...

class Solution:
    """
    A solved bracket: lower(t) <= y(t) <= upper(t) on [t0, t_end]. lower/upper/mid/width take a float (returning a float) or an array of any shape (returning a numpy array of that shape).
    """

    @overload
    def lower(self, t: float) -> float: ...

    @overload
    def lower(self, t: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]: ...

    @overload
    def lower(self, t: Sequence[float]) -> NDArray[numpy.float64]: ...

    @overload
    def upper(self, t: float) -> float: ...

    @overload
    def upper(self, t: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]: ...

    @overload
    def upper(self, t: Sequence[float]) -> NDArray[numpy.float64]: ...

    @overload
    def mid(self, t: float) -> float: ...

    @overload
    def mid(self, t: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]: ...

    @overload
    def mid(self, t: Sequence[float]) -> NDArray[numpy.float64]: ...

    @overload
    def width(self, t: float) -> float: ...

    @overload
    def width(self, t: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]: ...

    @overload
    def width(self, t: Sequence[float]) -> NDArray[numpy.float64]: ...

    def bounds(self, t: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]:
        """(n, 2) array of lower, upper at the times of a 1-D array"""

    @property
    def t0(self) -> float: ...

    @property
    def t_end(self) -> float: ...

    @property
    def max_width(self) -> float:
        """a certified bound on max over [t0, t_end] of upper(t) - lower(t)"""

    @property
    def segments(self) -> tuple[int, int]:
        """number of closed-form segments of (lower, upper)"""

    @property
    def switches(self) -> int:
        """number of switching events of both bounds"""

    def local_models(self) -> list:
        """
        the partition's bands in increasing y: lo, hi, a, b (secant), B (tangent), above, below, width, curvature
        """

    def takagi_sugeno(self) -> TakagiSugeno:
        """the bands as a Takagi-Sugeno fuzzy model (sectan.TakagiSugeno)"""

class TakagiSugeno:
    """
    The bands' local models blended by triangular memberships (peaks at the band centres, feet at the neighbouring centres, shoulders at the ends): G(y) = sum_k mu_k(y) (a_k y + (above_k + below_k)/2). While G stays between each band's lines on the speeds visited, the speed of z' = F - G(z) stays in the bracket (containment() checks that condition).
    """

    @property
    def bands(self) -> list: ...

    @property
    def centres(self) -> list[float]: ...

    def membership(self, k: int, y: float) -> float:
        """mu_k(y)"""

    @overload
    def resistance(self, y: float) -> float:
        """the blend G(y)"""

    @overload
    def resistance(self, y: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]: ...

    def excess(self, y: float) -> float:
        """how far G leaves band_of(y)'s strip at y (<= 0 inside)"""

    def containment(self, y_lo: float, y_hi: float, samples: int = 64) -> float:
        """
        the largest excess on samples points per band of [y_lo, y_hi] (<= 0: the condition holds)
        """

    def to_json(self) -> str:
        """the model as JSON, schema sectan.takagi_sugeno/1"""

def solve(resistance: object, forcing: object, t0: float, y0: float, t_end: float, options: Options = ...) -> Solution:
    """
    Solves y' + R(y) = F(t), y(t0) = y0 on [t0, t_end] as a guaranteed bracket. forcing: a sectan.forcing model, a number, or a callable float(float) (resampled into cubic pieces with an error band; called with the GIL).
    """

class FleetLayout(enum.Enum):
    automatic = 0

    per_ship = 1

    per_cell = 2

class Stepper:
    """
    The bracket as a state a fixed-step simulator advances: step(dt, F) holds F over the step (three multiply-adds while no edge is crossed).
    """

    def __init__(self, resistance: object, y0: float, options: Options = ..., t0: float = 0.0) -> None: ...

    @overload
    def step(self, dt: float, force: float) -> None:
        """advances by dt with the forcing held constant"""

    @overload
    def step(self, dt: float, f_start: float, f_end: float) -> None:
        """advances by dt with the forcing linear from f_start to f_end"""

    def run(self, dt: float, forces: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]:
        """
        steps len(forces) times by dt, forces[i] held over step i: (n, 2) array of lower, upper after each step
        """

    @property
    def time(self) -> float: ...

    @property
    def lower(self) -> float: ...

    @property
    def upper(self) -> float: ...

    @property
    def mid(self) -> float: ...

    @property
    def width(self) -> float: ...

    @property
    def intervals(self) -> int: ...

    def prebuild(self, y_lo: float, y_hi: float) -> None:
        """creates the sub-intervals covering [y_lo, y_hi] now"""

    def copy(self) -> Stepper:
        """an independent copy (sharing the append-only partition)"""

    def __copy__(self) -> Stepper: ...

class Fleet:
    """
    N ships of one hull stepped at once (numpy arrays); ship i's bounds equal a Stepper's bit for bit
    """

    def __init__(self, resistance: object, y0: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)], options: Options = ..., t0: float = 0.0, layout: FleetLayout = FleetLayout.automatic) -> None: ...

    def step(self, dt: float, force: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> None:
        """advances every ship by dt, force[i] held over the step for ship i"""

    def run(self, dt: float, forces: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]:
        """
        steps once per row of a (steps, ships) array: (steps, 2, ships) array of lower, upper
        """

    @property
    def time(self) -> float: ...

    @property
    def lower(self) -> NDArray[numpy.float64]: ...

    @property
    def upper(self) -> NDArray[numpy.float64]: ...

    @property
    def mid(self) -> NDArray[numpy.float64]: ...

    @property
    def width(self) -> NDArray[numpy.float64]: ...

    def __len__(self) -> int: ...

    @property
    def intervals(self) -> int: ...

    @property
    def layout(self) -> FleetLayout: ...

    def prebuild(self, y_lo: float, y_hi: float) -> None: ...
