"""The functions and constants an expression may call or name, as ngspice's numparam has them.

`netc.netlist.expression_trees` checks calls against `FUNCTIONS` when it
builds a tree (a name, its argument count); `netc.netlist.expressions`
evaluates them in parameter expressions. The expressions of behavioural
sources call the same names with ngspice's B-source meanings, and exact
derivatives (``netc.compiler.nonlinear.behaviour``): there ``pow(a, b)`` and
``a ** b`` are ``|a| ** b``, ``pwr(a, b)`` is ``sign(a) |a| ** b``, ``u(0)`` is 1/2.
The step ``u``, the ramp ``uramp``, ``u2``, ``sgn``, ``pwr``, ``nint`` and
``if(c, a, b)`` (netc's spelling of ``c ? a : b``) are ngspice's B-source
functions, read in parameter expressions too.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["FUNCTIONS", "CONSTANTS"]


def _int(x: float) -> float:
    return float(math.trunc(x))


def _step(x: float) -> float:
    return 0.0 if x < 0 else 1.0 if x > 0 else 0.5


def _pwr(a: float, b: float) -> float:
    return math.copysign(math.pow(abs(a), b), a) if a != 0 else math.pow(0.0, b)


#: name -> (function, smallest and largest argument count; None = no limit)
FUNCTIONS: dict[str, tuple[Callable[..., float], int, int | None]] = {
    "sqrt": (math.sqrt, 1, 1),
    "exp": (math.exp, 1, 1),
    "log": (math.log, 1, 1),
    "ln": (math.log, 1, 1),
    "log10": (math.log10, 1, 1),
    "sin": (math.sin, 1, 1),
    "cos": (math.cos, 1, 1),
    "tan": (math.tan, 1, 1),
    "asin": (math.asin, 1, 1),
    "acos": (math.acos, 1, 1),
    "atan": (math.atan, 1, 1),
    "atan2": (math.atan2, 2, 2),
    "asinh": (math.asinh, 1, 1),
    "acosh": (math.acosh, 1, 1),
    "atanh": (math.atanh, 1, 1),
    "sinh": (math.sinh, 1, 1),
    "cosh": (math.cosh, 1, 1),
    "tanh": (math.tanh, 1, 1),
    "abs": (abs, 1, 1),
    "min": (min, 1, None),
    "max": (max, 1, None),
    "pow": (math.pow, 2, 2),
    "floor": (lambda x: float(math.floor(x)), 1, 1),
    "ceil": (lambda x: float(math.ceil(x)), 1, 1),
    "int": (_int, 1, 1),
    "nint": (lambda x: float(round(x)), 1, 1),
    "sgn": (lambda x: float((x > 0) - (x < 0)), 1, 1),
    "u": (_step, 1, 1),
    "uramp": (lambda x: max(x, 0.0), 1, 1),
    "u2": (lambda x: min(max(x, 0.0), 1.0), 1, 1),
    "pwr": (_pwr, 2, 2),
    "if": (lambda condition, then, otherwise: then if condition else otherwise, 3, 3),
}
CONSTANTS = {"pi": math.pi, "e": math.e}
