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

ngspice's statistical functions, with its meaning::

    agauss(nom, abs_var, sigma)  nom + abs_var/sigma * N(0, 1)
    gauss(nom, rel_var, sigma)   nom + nom * rel_var/sigma * N(0, 1)
    aunif(nom, abs_var)          nom + U(-abs_var, abs_var)
    unif(nom, rel_var)           nom + nom * U(-rel_var, rel_var)

In `FUNCTIONS` they give the nominal value: a netlist reads the same every
time (ngspice draws anew on every run, seeded by the clock). A Monte Carlo
run evaluates with `monte_carlo_functions` of its own random generator, which
draws once per evaluation (each element value and each ``.param`` of each
instance), in netlist order, so one seed gives the same runs.
"""

from __future__ import annotations

import math
from collections.abc import Callable

__all__ = ["FUNCTIONS", "CONSTANTS", "STATISTICAL", "monte_carlo_functions"]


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
    "agauss": (lambda nom, var, sigma: nom, 3, 3),
    "gauss": (lambda nom, var, sigma: nom, 3, 3),
    "aunif": (lambda nom, var: nom, 2, 2),
    "unif": (lambda nom, var: nom, 2, 2),
}
#: the statistical functions, which a Monte Carlo run draws from
STATISTICAL = ("agauss", "gauss", "aunif", "unif")


def monte_carlo_functions(rng) -> dict[str, tuple[Callable[..., float], int, int | None]]:
    """`FUNCTIONS` with the statistical ones drawing from ``rng`` (a ``numpy.random.Generator``)."""

    def deviation(spread: float, sigma: float) -> float:
        if sigma == 0:
            raise ValueError("sigma is zero")
        return spread / sigma * float(rng.standard_normal())

    return {
        **FUNCTIONS,
        "agauss": (lambda nom, var, sigma: nom + deviation(var, sigma), 3, 3),
        "gauss": (lambda nom, var, sigma: nom + deviation(nom * var, sigma), 3, 3),
        "aunif": (lambda nom, var: nom + var * float(rng.uniform(-1.0, 1.0)), 2, 2),
        "unif": (lambda nom, var: nom + nom * var * float(rng.uniform(-1.0, 1.0)), 2, 2),
    }


CONSTANTS = {"pi": math.pi, "e": math.e}
