"""Parameter checks shared by the core, the nodes and the `rmfc` command.

Every check raises ConfigError with a message naming the parameter, so that a user
mistake is reported in one line instead of a traceback or a NaN command.
"""
from __future__ import annotations

import math


class ConfigError(ValueError):
    """A parameter, gains file or scenario file that the stack refuses."""


def require_finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    return v


def require_positive(name: str, value) -> float:
    v = require_finite(name, value)
    if v <= 0.0:
        raise ConfigError(f"{name} must be > 0, got {value!r}")
    return v


def require_nonnegative(name: str, value) -> float:
    v = require_finite(name, value)
    if v < 0.0:
        raise ConfigError(f"{name} must be >= 0, got {value!r}")
    return v


def require_vector(name: str, values, n: int, check=require_finite) -> list[float]:
    """A list of n numbers, each passing `check`; a scalar is broadcast to n entries."""
    if isinstance(values, (int, float)):
        values = [values] * n
    try:
        values = list(values)
    except TypeError:
        raise ConfigError(f"{name} must be a list of {n} numbers, got {values!r}") from None
    if len(values) != n:
        raise ConfigError(f"{name} must have {n} entries, got {len(values)}")
    return [check(f"{name}[{i}]", v) for i, v in enumerate(values)]
