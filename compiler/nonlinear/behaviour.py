"""Behavioural expressions evaluated with their exact derivatives, as ngspice 39's B source evaluates them.

An expression's tree (`netc.netlist.behavioural.Behaviour`) is walked once
with an explicit stack (deep nesting costs no Python recursion), carrying
for every node its value and its gradient with respect to the expression's
controls: forward-mode automatic differentiation, never finite differences.
A node whose gradient is identically zero carries ``None``.

The functions mean what they mean in ngspice's B source (``ptfuncs.c``), and
their derivatives are ngspice's (``inpptree.c``), kinks included:

* ``a ** b``, ``a ^ b`` and ``pow(a, b)`` are ``|a| ** b``; with a constant
  exponent c their derivative is ``c * pwr(a, c - 1)`` (so ``x ** 0.5`` has an
  infinite slope at 0, where ngspice reports an error); ``pwr(a, b)`` is
  ``sign(a) |a| ** b``.
* ``a / b`` divides by ``b`` moved away from zero by ngspice's fudge factor
  ``gmin * 1e-20`` (so ``1/0`` is 1e32, not an error), and so does every
  division inside a derivative (the slope of ``sqrt(x)`` at 0 is 1/(2e-32)).
* ``sqrt``, ``log``/``ln`` and ``log10`` of a negative number are errors
  (`OutOfRange`), as in ngspice; ``log(0)`` is -inf.
* ``abs(x)`` has the slope ``sgn(x)``: 0 at 0; ``u(x)`` (the step, 1/2 at 0),
  ``sgn``, ``floor``, ``ceil``, ``int``, ``nint`` and the comparisons have slope
  0; ``uramp(x)`` has the slope ``u(x)``: 1/2 at 0; ``min(a, b)`` takes the
  slope of ``a`` where ``a < b`` and of ``b`` elsewhere (ties included), ``max(a, b)``
  that of ``a`` where ``a > b``; the ternary ``c ? a : b`` and ``if(c, a, b)``
  take the slope of the branch taken.
* ``sin``, ``cos`` and ``tan`` reduce their argument by 2 pi (pi for tan) first, as ngspice does.

``min`` and ``max`` of more than two arguments are folded left to right, and
``atan2`` is netc's (ngspice's B source has none), with its exact slope.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["OutOfRange", "evaluate"]

_LOG10E = 1.0 / math.log(10.0)
_TWO_PI = 2 * math.pi


class OutOfRange(ValueError):
    """A function called outside its domain (ngspice's "out of range" error): the iterate is not usable."""


def _modulus(x: float, limit: float) -> float:
    """ngspice's ``MODULUS``: ``x - (int)(x / limit) * limit``."""
    quotient = x / limit
    return x - math.trunc(quotient) * limit if math.isfinite(quotient) else x


def _fudged(b: float, fudge: float) -> float:
    """ngspice's ``PTdivide`` denominator: moved away from zero by ``fudge``."""
    return b + fudge if b >= 0 else b - fudge


def _power(a: float, b: float) -> float:
    with np.errstate(all="ignore"):
        return float(np.power(abs(a), b))


def _pwr(a: float, b: float) -> float:
    return math.copysign(_power(a, b), a) if a != 0 else _power(0.0, b)


def _step(x: float) -> float:
    return 0.0 if x < 0 else 1.0 if x > 0 else 0.5


def _scaled(gradient, factor: float):
    return None if gradient is None else gradient * factor


def _combine(ga, fa: float, gb, fb: float):
    """``fa * ga + fb * gb`` where a None gradient is zero."""
    if ga is None:
        return None if gb is None else gb * fb
    if gb is None:
        return ga * fa
    return ga * fa + gb * fb


def _unary(name: str, x: float) -> tuple[float, float]:
    """(value, slope) of a one-argument function at ``x``."""
    if name == "sqrt":
        if x < 0:
            raise OutOfRange(f"sqrt({x:g}) is out of range")
        root = math.sqrt(x)
        return root, None  # the slope needs the fudge factor (see `evaluate`)
    if name in ("log", "ln", "log10"):
        if x < 0:
            raise OutOfRange(f"{name}({x:g}) is out of range")
        value = -math.inf if x == 0 else math.log(x) * (_LOG10E if name == "log10" else 1.0)
        return value, None
    if name == "exp":
        value = math.exp(x) if x < 709.78 else math.inf
        return value, value
    if name == "sin":
        r = _modulus(x, _TWO_PI)
        return math.sin(r), math.cos(r)
    if name == "cos":
        r = _modulus(x, _TWO_PI)
        return math.cos(r), -math.sin(r)
    if name == "tan":
        t = math.tan(_modulus(x, math.pi))
        return t, 1.0 + t * t
    if name == "tanh":
        t = math.tanh(x)
        return t, 1.0 - t * t
    if name == "sinh":
        return math.sinh(x), math.cosh(x)
    if name == "cosh":
        return math.cosh(x), math.sinh(x)
    if name == "atan":
        return math.atan(x), 1.0 / (1.0 + x * x)
    if name in ("asin", "acos", "atanh", "asinh", "acosh"):
        return _inverse(name, x)
    if name == "abs":
        return abs(x), float((x > 0) - (x < 0))
    if name == "sgn":
        return float((x > 0) - (x < 0)), 0.0
    if name == "u":
        return _step(x), 0.0
    if name == "uramp":
        return max(x, 0.0), _step(x)
    if name == "u2":
        return min(max(x, 0.0), 1.0), _step(x) - _step(x - 1.0)
    if name == "floor":
        return float(math.floor(x)), 0.0
    if name == "ceil":
        return float(math.ceil(x)), 0.0
    if name == "int":
        return float(math.trunc(x)), 0.0
    if name == "nint":
        return float(round(x)), 0.0
    raise OutOfRange(f"unknown function {name}")  # pragma: no cover - the front end checks the names


def _inverse(name: str, x: float) -> tuple[float, float]:
    try:
        if name == "asin":
            return math.asin(x), 1.0 / math.sqrt(1.0 - x * x)
        if name == "acos":
            return math.acos(x), -1.0 / math.sqrt(1.0 - x * x)
        if name == "asinh":
            return math.asinh(x), 1.0 / math.sqrt(x * x + 1.0)
        if name == "acosh":
            return math.acosh(x), 1.0 / math.sqrt(x * x - 1.0)
        return math.atanh(x), 1.0 / (1.0 - x * x)
    except (ValueError, ZeroDivisionError):
        raise OutOfRange(f"{name}({x:g}) is out of range") from None


def evaluate(tree: tuple, controls: Sequence[float], *, time: float = 0.0, temper: float = 27.0,
             gmin: float = 1e-12) -> tuple[float, np.ndarray]:  # fmt: skip
    """The value of a behavioural expression and its gradient with respect to its controls.

    Parameters
    ----------
    tree : tuple
        `netc.netlist.behavioural.Behaviour.tree`.
    controls : sequence of float
        The value of each control, in `Behaviour.controls` order [V or A].
    time : float
        The simulation time [s] (0 at the operating point).
    temper : float
        The circuit temperature [degrees C].
    gmin : float
        ngspice's GMIN, which sets the division fudge factor ``gmin * 1e-20``.

    Returns
    -------
    value : float
    gradient : ndarray, shape (len(controls),)

    Raises
    ------
    OutOfRange
        For ``sqrt``, ``log``, ``log10`` of a negative number and the inverse
        functions outside their domains, as ngspice reports them.

    Examples
    --------
    >>> tree = ("mul", ("control", 0), ("control", 1), 0)  # v(a) * v(b)
    >>> value, gradient = evaluate(tree, [3.0, 4.0])
    >>> value, gradient.tolist()
    (12.0, [4.0, 3.0])
    """
    size = len(controls)
    fudge = gmin * 1e-20
    identity = np.eye(size)
    values: list[tuple[float, object]] = []  # (value, gradient or None)
    stack: list[tuple[tuple, bool]] = [(tree, False)]
    while stack:
        node, ready = stack.pop()
        kind = node[0]
        if kind == "num":
            values.append((node[1], None))
        elif kind == "control":
            values.append((float(controls[node[1]]), identity[node[1]]))
        elif kind == "time":
            values.append((time, None))
        elif kind == "temper":
            values.append((temper, None))
        elif kind == "ternary":
            if ready:  # the condition is on top: evaluate only the branch it takes
                condition, _ = values.pop()
                stack.append((node[2] if condition else node[3], False))
            else:
                stack.extend(((node, True), (node[1], False)))
        elif kind == "call" and node[1] == "if":
            if ready:
                condition, _ = values.pop()
                stack.append((node[2][1] if condition else node[2][2], False))
            else:
                stack.extend(((node, True), (node[2][0], False)))
        elif not ready:
            stack.append((node, True))
            children = node[2] if kind == "call" else node[1:2] if kind in ("neg", "not") else node[1:3]
            stack.extend((child, False) for child in reversed(children))
        elif kind == "neg":
            value, gradient = values.pop()
            values.append((-value, _scaled(gradient, -1.0)))
        elif kind == "not":
            value, _ = values.pop()
            values.append((float(not value), None))
        elif kind == "call":
            count = len(node[2])
            args = values[len(values) - count :]
            del values[len(values) - count :]
            values.append(_call(node[1], args, fudge))
        else:
            b, a = values.pop(), values.pop()
            values.append(_binary(kind, a, b, fudge, node))
    (value, gradient) = values.pop()
    return float(value), (np.zeros(size) if gradient is None else np.asarray(gradient, dtype=float))


def _binary(kind: str, a, b, fudge: float, node: tuple):
    (x, gx), (y, gy) = a, b
    if kind == "add":
        return x + y, _combine(gx, 1.0, gy, 1.0)
    if kind == "sub":
        return x - y, _combine(gx, 1.0, gy, -1.0)
    if kind == "mul":
        return x * y, _combine(gx, y, gy, x)
    if kind == "div":
        value = x / _fudged(y, fudge)
        if gx is None and gy is None:
            return value, None
        square = _fudged(y * y, fudge)  # ngspice: (da b - a db) / b^2, divided with the fudge again
        return value, _combine(gx, y / square, gy, -x / square)
    if kind == "pow":
        return _power_rule(x, gx, y, gy, fudge, signed=False)
    if kind == "mod":
        return math.fmod(x, y) if y != 0 else math.nan, gx
    comparisons = {"eq": x == y, "ne": x != y, "lt": x < y, "le": x <= y, "gt": x > y, "ge": x >= y,
                   "and": bool(x) and bool(y), "or": bool(x) or bool(y)}  # fmt: skip
    return float(comparisons[kind]), None


def _power_rule(x: float, gx, y: float, gy, fudge: float, *, signed: bool):
    """``|x| ** y`` (or ``pwr(x, y)`` when ``signed``) and ngspice's derivative of it."""
    value = _pwr(x, y) if signed else _power(x, y)
    if gx is None and gy is None:
        return value, None
    if gy is None:  # a constant exponent: y * pwr(x, y - 1) dx (signed: y |x|^(y-1) dx)
        slope = y * (_power(x, y - 1.0) if signed else _pwr(x, y - 1.0))
        if not math.isfinite(slope):
            raise OutOfRange(f"the slope of |{x:g}| ** {y:g} is infinite")
        return value, gx * slope
    log_base = math.log(abs(x)) if x != 0 else -math.inf
    if gx is None:
        return value, gy * (value * log_base)
    return value, _combine(gx, value * y / _fudged(x, fudge), gy, value * log_base)


def _call(name: str, args: list, fudge: float):
    if name in ("pow", "pwr"):
        (x, gx), (y, gy) = args
        return _power_rule(x, gx, y, gy, fudge, signed=name == "pwr")
    if name in ("min", "max"):
        value, gradient = args[0]
        for other, other_gradient in args[1:]:
            takes_first = value - other < 0 if name == "min" else value - other > 0
            value = min(value, other) if name == "min" else max(value, other)
            gradient = gradient if takes_first else other_gradient
        return value, gradient
    if name == "atan2":
        (y, gy), (x, gx) = args
        square = x * x + y * y
        if gx is None and gy is None:
            return math.atan2(y, x), None
        return math.atan2(y, x), _combine(gy, x / square, gx, -y / square)
    ((x, gx),) = args
    value, slope = _unary(name, x)
    if gx is None:
        return value, None
    if slope is None:  # sqrt, log, log10: the slope is a division, fudged as ngspice divides
        numerator, denominator = (1.0, 2.0 * value) if name == "sqrt" else (_LOG10E if name == "log10" else 1.0, x)
        slope = numerator / _fudged(denominator, fudge)
    return value, gx * slope
