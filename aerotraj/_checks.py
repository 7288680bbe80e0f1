"""One check of a user's number, shared by the layers that take numbers from users.

:func:`finite_number` is the guard of ``simulate`` (spans, initial values), the OCP
guesses and the dispersion distributions: each passes its own error class, so the
caller's users see the error type of the layer they called. :func:`positive_number` adds
"greater than zero" (tolerances, sizes) and :func:`count` checks a whole number of things
against the documented cap (steps, samples, grid points).
"""

from __future__ import annotations

import math
import numbers

__all__ = ["finite_number", "positive_number", "count"]


def finite_number(value, what: str, error: type[Exception] = ValueError) -> float:
    """``float(value)``, or ``error`` naming ``what`` if it is no number or not finite.

    Parameters
    ----------
    value : object
        The value to convert.
    what : str
        What it is, for the message (``"span: the start"``).
    error : type of Exception
        The exception raised (a ``ValueError`` subclass of the calling layer).

    Returns
    -------
    float
        The value.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise error(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise error(f"{what} must be finite, got {number}")
    return number


def positive_number(value, what: str, error: type[Exception] = ValueError) -> float:
    """``float(value)``, or ``error`` naming ``what`` unless it is a finite number greater than zero.

    Parameters
    ----------
    value : object
        The value to convert.
    what : str
        What it is, for the message (``"tolerance['h']"``).
    error : type of Exception
        The exception raised.

    Returns
    -------
    float
        The value.
    """
    if isinstance(value, bool):
        raise error(f"{what} must be a number, got {value!r}")
    number = finite_number(value, what, error)
    if not number > 0:
        raise error(f"{what} must be greater than zero, got {number:g}")
    return number


def count(value, what: str, error: type[Exception] = ValueError, *, low: int = 1, cap: int | None = None,
          why: str = "") -> int:
    """``int(value)``, or ``error`` naming ``what`` unless it is a whole number in ``[low, cap]``.

    Parameters
    ----------
    value : object
        The value (an ``int`` or a numpy integer; not a bool, not a float).
    what : str
        What it is, for the message (``"steps"``).
    error : type of Exception
        The exception raised.
    low : int
        The least value allowed.
    cap : int, optional
        The greatest value allowed.
    why : str
        Why the cap is what it is, appended to the message (``"a C int counts them"``).

    Returns
    -------
    int
        The value.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise error(f"{what} must be a whole number, got {value!r}")
    number = int(value)
    if number < low:
        raise error(f"{what} must be at least {low}, got {number}")
    if cap is not None and number > cap:
        raise error(f"{what} must be at most {cap:,}{f' ({why})' if why else ''}, got {number:,}")
    return number
