"""The error types camber raises for bad input and for solvers that fail.

Every error names the offending field, the value received and what is allowed, so that a user
(or the command line, which prints it as one line) can correct the input without reading code.
"""

from __future__ import annotations

from typing import Any

__all__ = ["CamberError", "InputError", "ConvergenceError", "check_positive"]


class CamberError(Exception):
    """Base class of all errors raised by camber on purpose."""


def _short(value: Any, limit: int = 120) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class InputError(CamberError, ValueError):
    """Bad input: names the field, the value and what is allowed.

    Parameters
    ----------
    field
        The argument, column, key or option at fault (e.g. ``"pressure"``, ``"flow_rate [g/s]"``).
    value
        The offending value (shown with ``repr``, shortened).
    allowed
        What would have been accepted (e.g. ``"finite and >= 0"``).
    where
        Optional location: a row number, a file name, a grid point.

    Examples
    --------
    >>> str(InputError("pressure", -1.0, "p >= 0"))
    'pressure: got -1.0; allowed: p >= 0'
    """

    def __init__(self, field: str, value: Any, allowed: str, where: str | None = None):
        self.field = field
        self.value = value
        self.allowed = allowed
        self.where = where
        location = f" ({where})" if where else ""
        super().__init__(f"{field}{location}: got {_short(value)}; allowed: {allowed}")


def check_positive(field: str, value: Any, unit: str | None = None) -> float:
    """``value`` as a float if it is a finite number > 0, else an :class:`InputError` naming
    ``field`` (and the ``unit`` in what is allowed, when given).

    Examples
    --------
    >>> check_positive("depth", 0.01, "m")
    0.01
    >>> check_positive("depth", -1.0, "m")
    Traceback (most recent call last):
    ...
    camber.errors.InputError: depth: got -1.0; allowed: a finite number > 0 (m)
    """
    import numpy as np

    if not (np.isfinite(value) and value > 0):
        raise InputError(field, value, "a finite number > 0" + (f" ({unit})" if unit else ""))
    return float(value)


class ConvergenceError(CamberError, RuntimeError):
    """A solver did not converge. Carries the iteration count and the last residual.

    Examples
    --------
    >>> str(ConvergenceError("newton", iterations=30, residual=1e-3, tolerance=1e-10))
    'newton did not converge: 30 iterations, residual 0.001 > tolerance 1e-10'

    The residual is shown with as many digits as it takes to tell it from the tolerance:

    >>> str(ConvergenceError("newton", iterations=8, residual=0.1234, tolerance=0.1))
    'newton did not converge: 8 iterations, residual 0.123 > tolerance 0.1'
    >>> str(ConvergenceError("newton", iterations=8, residual=0.1000004, tolerance=0.1))
    'newton did not converge: 8 iterations, residual 0.1000004 > tolerance 0.1'
    """

    def __init__(self, solver: str, iterations: int, residual: float, tolerance: float,
                 detail: str = ""):
        self.solver = solver
        self.iterations = iterations
        self.residual = residual
        self.tolerance = tolerance
        extra = f"; {detail}" if detail else ""
        super().__init__(
            f"{solver} did not converge: {iterations} iterations, residual "
            f"{_distinct(residual, tolerance)} > tolerance {tolerance:g}{extra}"
        )


def _distinct(value: float, other: float) -> str:
    """``value`` with 3 significant digits, or more until it differs from ``other`` as printed
    (a residual just above its tolerance must not read "1e-01 > 1e-01")."""
    for digits in range(3, 18):
        text = f"{value:.{digits}g}"
        if text != f"{other:.{digits}g}":
            return text
    return repr(value)
