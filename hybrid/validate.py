"""Checks of user-given scalars shared by the case, option and material dataclasses (public:
:mod:`verification` and the studies validate their options with them too).

Each returns the value as a plain Python ``float``/``int``/``bool`` or raises ``ValueError``
naming the parameter and the value it got. Numbers may be Python or numpy scalars; strings
and booleans are never numbers (``True`` is not 1 here), so ``E = "30"`` or ``mu = true`` in a
case file is an error instead of a silent conversion.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["real", "integer", "boolean"]


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def real(name: str, value, *, positive: bool = False, nonnegative: bool = False,
         finite: bool = True, lo: float | None = None, hi: float | None = None) -> float:
    """``value`` as a float; ``positive`` (> 0), ``nonnegative`` (>= 0), ``finite`` (no inf;
    NaN is always refused) and the closed bounds ``lo``/``hi`` are checked."""
    if not _is_real(value):
        raise ValueError(f"{name} must be a number, got {value!r} ({type(value).__name__})")
    v = float(value)
    if math.isnan(v) or (finite and math.isinf(v)):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if positive and not v > 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    if nonnegative and not v >= 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    if lo is not None and v < lo or hi is not None and v > hi:
        raise ValueError(f"{name} must lie in [{lo}, {hi}], got {value!r}")
    return v


def integer(name: str, value, lo: int | None = None, hi: int | None = None) -> int:
    """``value`` as an int (Python or numpy integer, not a bool or a float) in ``[lo, hi]``."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool):
        raise ValueError(f"{name} must be an integer, got {value!r} ({type(value).__name__})")
    v = int(value)
    if lo is not None and v < lo or hi is not None and v > hi:
        bounds = f"{lo}..{hi}" if hi is not None else f">= {lo}"
        raise ValueError(f"{name} must be an integer in {bounds}, got {v}")
    return v


def boolean(name: str, value) -> bool:
    """``value`` if it is a bool (Python or numpy), else ``ValueError``."""
    if isinstance(value, (bool, np.bool_)):   # numpy 2 names its type "bool", not "bool_"
        return bool(value)
    raise ValueError(f"{name} must be true or false, got {value!r} ({type(value).__name__})")
