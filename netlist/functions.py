"""The functions and constants an expression may call or name, as ngspice's numparam has them.

`netc.netlist.expression_trees` checks calls against `FUNCTIONS` when it
builds a tree (a name, its argument count); `netc.netlist.expressions`
evaluates them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["FUNCTIONS", "CONSTANTS"]


def _int(x: float) -> float:
    return float(math.trunc(x))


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
}
CONSTANTS = {"pi": math.pi, "e": math.e}
