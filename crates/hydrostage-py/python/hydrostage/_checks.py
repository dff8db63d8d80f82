"""Argument checks shared by every public function.

Each check turns a Python argument into the plain value the native half takes, or raises
:class:`RocketError` (a value of the right kind out of range) or ``TypeError`` (a value of the
wrong kind) naming the argument and what it accepts. Bools are refused wherever a number is
expected: ``dt=True`` is a mistake, not one second.
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Optional

from ._core import RocketError

#: The largest integer the native half takes for counts and seeds (Rust's ``u64``).
U64_MAX = 2**64 - 1


def error(name: str, message: str, value: Optional[float] = None) -> RocketError:
    """A :class:`RocketError` with ``message`` and the attributes every one carries, ``key``
    being ``name``."""
    e = RocketError(message)
    e.key, e.file, e.line, e.column, e.value, e.allowed = name, None, None, None, value, None
    return e


def _kind(value: Any) -> str:
    return type(value).__name__


def number(name: str, value: Any) -> float:
    """``value`` as a finite float: an int, a float or a NumPy number, not a bool."""
    if isinstance(value, bool) or hasattr(value, "dtype") and value.dtype == bool:
        raise TypeError(f"{name} must be a number, not a bool")
    if not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number (int or float), not {_kind(value)}")
    try:
        x = float(value)
    except OverflowError:
        # An int beyond float's range; its digits would swamp the message.
        raise error(
            name,
            f"{name} = an integer of {len(str(abs(int(value))))} digits is not allowed: "
            "expected a finite number",
        ) from None
    if not math.isfinite(x):
        raise error(name, f"{name} = {x} is not allowed: expected a finite number", x)
    return x


def optional_number(name: str, value: Any) -> Optional[float]:
    """``None`` or :func:`number`."""
    return None if value is None else number(name, value)


def integer(name: str, value: Any, low: int, high: int = U64_MAX) -> int:
    """``value`` as an int from ``low`` to ``high``: an int or a NumPy integer, or a float
    with an integral value; not a bool."""
    if isinstance(value, bool) or hasattr(value, "dtype") and value.dtype == bool:
        raise TypeError(f"{name} must be an integer, not a bool")
    if isinstance(value, numbers.Integral):
        n = int(value)
    elif isinstance(value, numbers.Real):
        x = float(value)
        if not (math.isfinite(x) and x.is_integer()):
            raise error(
                name, f"{name} = {value} is not allowed: expected an integer from {low} to {high}"
            )
        n = int(x)
    else:
        raise TypeError(f"{name} must be an integer, not {_kind(value)}")
    if not low <= n <= high:
        shown = n if abs(n) < 10**30 else f"an integer of {len(str(abs(n)))} digits"
        raise error(
            name, f"{name} = {shown} is not allowed: expected an integer from {low} to {high}"
        )
    return n


def optional_integer(name: str, value: Any, low: int, high: int = U64_MAX) -> Optional[int]:
    """``None`` or :func:`integer`."""
    return None if value is None else integer(name, value, low, high)


def string(name: str, value: Any) -> Optional[str]:
    """``None`` or a ``str``."""
    if value is not None and not isinstance(value, str):
        raise TypeError(f"{name} must be a str, not {_kind(value)}")
    return value
