"""sectan: guaranteed brackets lower(t) <= y(t) <= upper(t) for y' + R(y) = F(t).

Ship surge: speed y, resistance R, thrust per mass F. The C++ library solves it by secant/tangent
linearisation on a partition of y; this package is its Python face (numpy in and out).

    import sectan
    sol = sectan.solve(sectan.PowerLaw(1.0, 2.0), lambda t: t*t + 1, 0.0, 4.0, 4.0,
                       options=sectan.Options(width_tol=1e-3))
    sol.lower(ts), sol.upper(ts)          # numpy arrays

Submodules: sectan.forcing (closed-form forcing models), sectan.diagnosis (sim-to-real
diagnosis, when the package was built with Ceres), sectan.fleet (diagnosis of many voyages on
Dask). See docs/python.md.
"""
from . import forcing
from ._core import (
    BlowUpError,
    CurvatureError,
    DomainError,
    Fleet,
    FleetLayout,
    ForcingError,
    InputError,
    InvalidArgument,
    Options,
    PowerLaw,
    PowerSum,
    SignedPowerLaw,
    Solution,
    SolverError,
    Stepper,
    TakagiSugeno,
    solve,
)

__version__ = "0.1.0"

#: every exception sectan raises (each is also a ValueError or a RuntimeError)
Error = (InvalidArgument, CurvatureError, ForcingError, DomainError, BlowUpError, SolverError, InputError)


def has_diagnosis() -> bool:
    """True when the package was built with sectan.diagnosis (Ceres, nlohmann-json, SUNDIALS found)."""
    try:
        from . import _diagnosis  # noqa: F401
    except ImportError:
        return False
    return True


__all__ = [
    "BlowUpError", "CurvatureError", "DomainError", "Error", "Fleet", "FleetLayout", "ForcingError",
    "InputError", "InvalidArgument", "Options", "PowerLaw", "PowerSum", "SignedPowerLaw", "Solution",
    "SolverError", "Stepper", "TakagiSugeno", "forcing", "has_diagnosis", "solve",
]
