"""Closed-form forcing models F(t): the bracket's convolutions are exact, so the bracket is
certified (a plain Python callable is resampled into cubic pieces with an error band instead)."""
from ._core import forcing as _forcing

Constant = _forcing.Constant
Polynomial = _forcing.Polynomial
PiecewiseConstant = _forcing.PiecewiseConstant
PiecewiseLinear = _forcing.PiecewiseLinear
Sinusoid = _forcing.Sinusoid

__all__ = ["Constant", "PiecewiseConstant", "PiecewiseLinear", "Polynomial", "Sinusoid"]
