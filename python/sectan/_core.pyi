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
    """
    A resistance whose curvature on an interval cannot be bracketed: mixed curvature without split points, or no tangent point (sectan::curvature_error)
    """

class InvalidArgument(ValueError):
    """
    A parameter has an invalid value; the message names it (sectan::invalid_argument)
    """

class ForcingError(RuntimeError):
    """
    The forcing returned a value that is not finite; the message names t (sectan::forcing_error)
    """

class DomainError(RuntimeError):
    """
    The solution would leave the resistance's domain (sectan::domain_error)
    """

class BlowUpError(RuntimeError):
    """
    The bounds grow without limit: finite-time blow-up (sectan::blow_up_error)
    """

class SolverError(RuntimeError):
    """A solver failed or a safety limit was reached (sectan::solver_error)"""

class InputError(RuntimeError):
    """
    Malformed input data; the message names file, line and column (sectan::input_error)
    """

class BracketOrder(enum.Enum):
    """Options.order: the bounds' shape on a cell"""

    linear = 0
    """secant/tangent lines (strip ~ h^2 in the cell width h)"""

    riccati = 1
    """
    quadratics where tighter (strip ~ h^3) for piecewise-constant forcing and a resistance with an R''' bound; else lines
    """

    automatic = 2
    """riccati where it applies and width_tol <= 1e-4, else linear"""

class Options:
    """
    How to partition y: width_tol (adaptive) or edges (explicit), not both; neither means width_tol = 1e-6. Safety limits turn a blow-up or endless switching into an error.
    """

    def __init__(self, *, width_tol: float | None = None, edges: Sequence[float] = [], anchor: float | None = None, horizon: float | None = None, forcing_tol: float = 0.0, max_intervals: int = 1000000, max_segments: int = 50000000, max_refinements: int = 10, order: BracketOrder = BracketOrder.linear) -> None: ...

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

    @property
    def order(self) -> BracketOrder:
        """bracket order of solve (steppers and fleets use lines)"""

    @order.setter
    def order(self, arg: BracketOrder, /) -> None: ...

    def __getstate__(self) -> tuple[float | None, list[float], float | None, float | None, float, int, int, int, BracketOrder]: ...

    def __setstate__(self, arg: tuple[float | None, Sequence[float], float | None, float | None, float, int, int, int, BracketOrder], /) -> None: ...

    def __reduce__(self) -> object: ...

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

    def value(self, y: float) -> float:
        """R(y)"""

    def derivative(self, y: float) -> float:
        """R'(y)"""

    def __getstate__(self) -> tuple[float, float]: ...

    def __setstate__(self, arg: tuple[float, float], /) -> None: ...

    def __reduce__(self) -> object: ...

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

    def value(self, y: float) -> float:
        """R(y)"""

    def derivative(self, y: float) -> float:
        """R'(y)"""

    def __getstate__(self) -> tuple[float, float]: ...

    def __setstate__(self, arg: tuple[float, float], /) -> None: ...

    def __reduce__(self) -> object: ...

    def __repr__(self) -> str: ...

class PowerSum:
    """
    R(y) = sum c_i * y**p_i from [(c_i, p_i), ...]; inflection points become edges
    """

    def __init__(self, terms: Sequence[tuple[float, float]]) -> None: ...

    @property
    def terms(self) -> list[tuple[float, float]]: ...

    def value(self, y: float) -> float:
        """R(y)"""

    def derivative(self, y: float) -> float:
        """R'(y)"""

    def __getstate__(self) -> tuple[list[tuple[float, float]]]: ...

    def __setstate__(self, arg: tuple[Sequence[tuple[float, float]]], /) -> None: ...

    def __reduce__(self) -> object: ...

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

    def __getstate__(self) -> tuple:
        """
        (forcing name, forcing, t0, t_end, lower, upper, switches, intervals, max_width): the segments as they are, nothing solved again (a callable forcing is kept as its resampled panels)
        """

    def __setstate__(self, state: tuple) -> None: ...

    def __reduce__(self) -> object: ...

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

    def __getstate__(self) -> tuple[NDArray[numpy.float64]]:
        """
        (bands,): a (n, 9) array of lo, hi, a, b, B, above, below, width, curvature
        """

    def __setstate__(self, state: tuple[object]) -> None: ...

    def __reduce__(self) -> object: ...

def solve(resistance: object, forcing: object, t0: float, y0: float, t_end: float, options: Options = ...) -> Solution:
    """
    Solves y' + R(y) = F(t), y(t0) = y0 on [t0, t_end] as a guaranteed bracket. forcing: a sectan.forcing model, a number, or a callable float(float) (resampled into cubic pieces with an error band; called with the GIL).
    """

class StepStatus(enum.Enum):
    """What Stepper.try_step returns instead of raising"""

    ok = 0

    invalid_argument = 1
    """bad dt or force (InvalidArgument)"""

    domain_error = 2
    """the speed would leave the resistance's domain (DomainError)"""

    blow_up = 3
    """finite-time blow-up (BlowUpError)"""

    failed = 4
    """any other failure (e.g. max_segments reached: SolverError)"""

class FleetLayout(enum.Enum):
    """
    Where a Fleet keeps its step factors: a copy per ship (per_ship) or one table per cell (per_cell, large fleets); automatic picks
    """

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

    @overload
    def step(self, dt: float, forcing: object) -> None:
        """
        advances by dt under a sectan.forcing model in absolute time (its breaks inside the step respected)
        """

    def run(self, dt: float, forces: Annotated[NDArray[numpy.float64], dict(order='C', device='cpu', writable=False)]) -> NDArray[numpy.float64]:
        """
        steps len(forces) times by dt, forces[i] held over step i: (n, 2) array of lower, upper after each step
        """

    @property
    def time(self) -> float:
        """t"""

    @property
    def lower(self) -> float:
        """the lower bound at time"""

    @property
    def upper(self) -> float:
        """the upper bound at time"""

    @property
    def mid(self) -> float:
        """(lower + upper) / 2"""

    @property
    def width(self) -> float:
        """upper - lower"""

    @property
    def intervals(self) -> int:
        """the number of sub-intervals of y created so far"""

    def prebuild(self, y_lo: float, y_hi: float) -> None:
        """creates the sub-intervals covering [y_lo, y_hi] now"""

    def try_step(self, dt: float, force: float) -> StepStatus:
        """
        as step(dt, force), but bad input or a failure is returned as a StepStatus instead of raised; invalid_argument leaves the state untouched, after another failure it is unspecified: restore a checkpoint
        """

    @property
    def resistance(self) -> object:
        """a copy of the resistance the bounds follow"""

    @property
    def options(self) -> Options:
        """a copy of the options it was built with"""

    def set_resistance(self, resistance: object) -> None:
        """
        changes the resistance (of the same kind; a sea-state change): both bounds keep their values, which still bracket the true state, and go on with lines of the new resistance (a new partition, seated at lower)
        """

    def checkpoint(self) -> StepperCheckpoint:
        """
        the full state, cheaply (it shares the partition): restore(cp) and stepping on gives exactly what stepping on from here gives. In this process only; pickle the Stepper to keep a state elsewhere
        """

    def restore(self, checkpoint: StepperCheckpoint) -> None:
        """
        goes back to a checkpoint (of this Stepper or another with the same kind of resistance), its resistance included
        """

    def another(self, y0: float, t0: float = 0.0) -> Stepper:
        """
        another ship of the same hull at (t0, y0), sharing this one's partition (its cells are built once; the same bits as a Stepper with options.anchor at this one's seat)
        """

    def copy(self) -> Stepper:
        """an independent copy (sharing the append-only partition)"""

    def __copy__(self) -> Stepper: ...

    def __getstate__(self) -> tuple:
        """
        (resistance, options, partition, lower, upper): sectan::stepper_state, exact; the partition is rebuilt from where it was seated and how far it had grown
        """

    def __setstate__(self, state: tuple[object, Options, tuple[float, float, int, int, float, float], tuple[float, float, int, int, int, bool, bool], tuple[float, float, int, int, int, bool, bool]]) -> None: ...

    def __reduce__(self) -> object: ...

class StepperCheckpoint:
    """
    What Stepper.checkpoint() returns, for Stepper.restore() (in this process only)
    """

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
    def time(self) -> float:
        """t (every ship's)"""

    @property
    def lower(self) -> NDArray[numpy.float64]:
        """lower bounds (a copy), one per ship"""

    @property
    def upper(self) -> NDArray[numpy.float64]:
        """upper bounds (a copy), one per ship"""

    @property
    def mid(self) -> NDArray[numpy.float64]:
        """(lower + upper) / 2, one per ship"""

    @property
    def width(self) -> NDArray[numpy.float64]:
        """upper - lower, one per ship"""

    def __len__(self) -> int: ...

    @property
    def intervals(self) -> int:
        """the number of sub-intervals of y created so far"""

    @property
    def layout(self) -> FleetLayout:
        """the layout chosen: FleetLayout.per_ship or per_cell"""

    def prebuild(self, y_lo: float, y_hi: float) -> None:
        """creates the sub-intervals covering [y_lo, y_hi] now"""

    @property
    def slow_last_step(self) -> int:
        """how many ship-bounds took the full crossing logic in the last step"""

    @property
    def scalar_last_step(self) -> int:
        """how many ships the last step redid on the scalar path"""

    @property
    def resistance(self) -> object:
        """a copy of the resistance"""

    @property
    def options(self) -> Options:
        """a copy of the options it was built with"""

    def __getstate__(self) -> tuple:
        """
        (resistance, options, partition, t, per_cell, lower, upper): sectan::fleet_state, exact; lower and upper are (ships, 7) arrays of t, y, cell, hold_lo, hold_hi, holding, domain_hold
        """

    def __setstate__(self, state: tuple) -> None: ...

    def __reduce__(self) -> object: ...
