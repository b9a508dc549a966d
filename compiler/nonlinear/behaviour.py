"""Behavioural expressions evaluated with their exact derivatives, as ngspice 39's B source evaluates them.

An expression's tree (`netc.netlist.behavioural.Behaviour`) is compiled
once per circuit (`compile_expression`) into a `Program`: a flat list of
instructions in postfix order, the ternary's branches behind conditional
jumps, each instruction a function chosen at compile time. Evaluating it
runs the list over a stack (deep nesting costs no Python recursion, and no
node kind is looked up again), carrying for every node its value and its
gradient with respect to the expression's controls: forward-mode automatic
differentiation, never finite differences. A gradient is a list of floats,
one per control, and a node whose gradient is identically zero carries
``None``.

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
  (`OutOfRange`), as in ngspice; ``log(0)`` is -inf. So are ``sinh`` and
  ``cosh`` beyond the largest float, atan2's slope at the origin, and a
  division by zero when GMIN is 0 (no fudge factor). Elsewhere the
  arithmetic is C's: ``exp`` and powers overflow to inf, ``floor(inf)`` is
  inf, ``sin(inf)`` and ``fmod(inf, y)`` are nan; no other exception escapes.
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
import operator
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["OutOfRange", "Program", "compile_expression", "evaluate"]

_LOG10E = 1.0 / math.log(10.0)
_TWO_PI = 2 * math.pi


class OutOfRange(ValueError):
    """A function called outside its domain (ngspice's "out of range" error): the iterate is not usable."""


def _modulus(x: float, limit: float) -> float:
    """ngspice's ``MODULUS``: ``x - (int)(x / limit) * limit``; nan for an infinite x (C's ``sin(inf)`` is nan)."""
    quotient = x / limit
    if math.isfinite(quotient):
        return x - math.trunc(quotient) * limit
    return x if math.isnan(x) else math.nan


def _fudged(b: float, fudge: float) -> float:
    """ngspice's ``PTdivide`` denominator: moved away from zero by ``fudge``; still zero (GMIN 0), an error."""
    fudged = b + fudge if b >= 0 else b - fudge
    if fudged == 0:
        raise OutOfRange("a division by zero (with GMIN = 0 no fudge factor moves it away)")
    return fudged


def _power(a: float, b: float) -> float:
    """``|a| ** b`` in IEEE arithmetic: inf where it overflows and for 0 to a negative power, as C's ``pow``."""
    try:
        return math.pow(abs(a), b)
    except (OverflowError, ValueError):  # |a| >= 0, so these are the two cases math.pow refuses
        return math.inf


def _pwr(a: float, b: float) -> float:
    return math.copysign(_power(a, b), a) if a != 0 else _power(0.0, b)


def _step(x: float) -> float:
    return 0.0 if x < 0 else 1.0 if x > 0 else 0.5


def _scaled(gradient, factor: float):
    return None if gradient is None else [g * factor for g in gradient]


def _combine(ga, fa: float, gb, fb: float):
    """``fa * ga + fb * gb`` where a None gradient is zero."""
    if ga is None:
        return None if gb is None else [g * fb for g in gb]
    if gb is None:
        return [g * fa for g in ga]
    return [a * fa + b * fb for a, b in zip(ga, gb)]


# ---- the functions of one argument: name -> x -> (value, slope); a None slope is a fudged division (`_slope`)


def _out_of_range(name: str, x: float) -> OutOfRange:
    return OutOfRange(f"{name}({x:g}) is out of range")


def _sqrt(x: float):
    if x < 0:
        raise _out_of_range("sqrt", x)
    return math.sqrt(x), None


def _logarithm(name: str):
    scale = _LOG10E if name == "log10" else 1.0

    def logarithm(x: float):
        if x < 0:
            raise _out_of_range(name, x)
        return (-math.inf if x == 0 else math.log(x) * scale), None

    return logarithm


def _exp(x: float):
    value = math.exp(x) if x < 709.78 else math.inf
    return value, value


def _sin(x: float):
    r = _modulus(x, _TWO_PI)
    return math.sin(r), math.cos(r)


def _cos(x: float):
    r = _modulus(x, _TWO_PI)
    return math.cos(r), -math.sin(r)


def _tan(x: float):
    t = math.tan(_modulus(x, math.pi))
    return t, 1.0 + t * t


def _tanh(x: float):
    t = math.tanh(x)
    return t, 1.0 - t * t


def _guarded(name: str, value, slope):
    """``name`` and its slope, where Python refuses the argument (domain, overflow) an `OutOfRange`."""

    def function(x: float):
        try:
            return value(x), slope(x)
        except (ValueError, ZeroDivisionError, OverflowError):
            raise _out_of_range(name, x) from None

    return function


def _integral(rounding):
    """floor, ceil, int or nint, slope 0; inf and nan are their own value (C's, where Python's refuse)."""
    return lambda x: (float(rounding(x)) if math.isfinite(x) else x, 0.0)


def _sign(x: float) -> float:
    return float((x > 0) - (x < 0))


_UNARY: dict[str, Callable[[float], tuple]] = {
    "sqrt": _sqrt,
    **{name: _logarithm(name) for name in ("log", "ln", "log10")},
    "exp": _exp,
    "sin": _sin,
    "cos": _cos,
    "tan": _tan,
    "tanh": _tanh,
    "sinh": _guarded("sinh", math.sinh, math.cosh),  # beyond the largest float, as ngspice reports it
    "cosh": _guarded("cosh", math.cosh, math.sinh),
    "atan": lambda x: (math.atan(x), 1.0 / (1.0 + x * x)),
    "asin": _guarded("asin", math.asin, lambda x: 1.0 / math.sqrt(1.0 - x * x)),
    "acos": _guarded("acos", math.acos, lambda x: -1.0 / math.sqrt(1.0 - x * x)),
    "asinh": _guarded("asinh", math.asinh, lambda x: 1.0 / math.sqrt(x * x + 1.0)),
    "acosh": _guarded("acosh", math.acosh, lambda x: 1.0 / math.sqrt(x * x - 1.0)),
    "atanh": _guarded("atanh", math.atanh, lambda x: 1.0 / (1.0 - x * x)),
    "abs": lambda x: (abs(x), _sign(x)),
    "sgn": lambda x: (_sign(x), 0.0),
    "u": lambda x: (_step(x), 0.0),
    "uramp": lambda x: (max(x, 0.0), _step(x)),
    "u2": lambda x: (min(max(x, 0.0), 1.0), _step(x) - _step(x - 1.0)),
    "floor": _integral(math.floor),
    "ceil": _integral(math.ceil),
    "int": _integral(math.trunc),
    "nint": _integral(round),  # half to even, as ngspice's nearbyint
}


def _slope(name: str, x: float, value: float, fudge: float) -> float:
    """The slope of sqrt, log or log10: a division, fudged as ngspice divides."""
    numerator, denominator = (1.0, 2.0 * value) if name == "sqrt" else (_LOG10E if name == "log10" else 1.0, x)
    return numerator / _fudged(denominator, fudge)


def _power_rule(x: float, gx, y: float, gy, fudge: float, *, signed: bool):
    """``|x| ** y`` (or ``pwr(x, y)`` when ``signed``) and ngspice's derivative of it."""
    value = _pwr(x, y) if signed else _power(x, y)
    if gx is None and gy is None:
        return value, None
    if gy is None:  # a constant exponent: y * pwr(x, y - 1) dx (signed: y |x|^(y-1) dx)
        slope = y * (_power(x, y - 1.0) if signed else _pwr(x, y - 1.0))
        if not math.isfinite(slope):
            raise OutOfRange(f"the slope of |{x:g}| ** {y:g} is infinite")
        return value, _scaled(gx, slope)
    log_base = math.log(abs(x)) if x != 0 else -math.inf
    if gx is None:
        return value, _scaled(gy, value * log_base)
    return value, _combine(gx, value * y / _fudged(x, fudge), gy, value * log_base)


# ---- the instructions: each takes the stack of (value, gradient) pairs, its operand and the environment
# (control values, their unit gradients, time, temper, division fudge)


def _push(stack: list, pair: tuple, env: tuple) -> None:
    stack.append(pair)


def _control(stack: list, k: int, env: tuple) -> None:
    stack.append((env[0][k], env[1][k]))


def _read(stack: list, index: int, env: tuple) -> None:
    """``time`` (``index`` 2) or ``temper`` (3)."""
    stack.append((env[index], None))


def _negate(stack: list, _, env: tuple) -> None:
    value, gradient = stack.pop()
    stack.append((-value, _scaled(gradient, -1.0)))


def _not(stack: list, _, env: tuple) -> None:
    stack.append((float(not stack.pop()[0]), None))


def _add(stack: list, _, env: tuple) -> None:
    (y, gy), (x, gx) = stack.pop(), stack.pop()
    stack.append((x + y, _combine(gx, 1.0, gy, 1.0)))


def _subtract(stack: list, _, env: tuple) -> None:
    (y, gy), (x, gx) = stack.pop(), stack.pop()
    stack.append((x - y, _combine(gx, 1.0, gy, -1.0)))


def _multiply(stack: list, _, env: tuple) -> None:
    (y, gy), (x, gx) = stack.pop(), stack.pop()
    stack.append((x * y, _combine(gx, y, gy, x)))


def _divide(stack: list, _, env: tuple) -> None:
    (y, gy), (x, gx) = stack.pop(), stack.pop()
    fudge = env[4]
    value = x / _fudged(y, fudge)
    if gx is None and gy is None:
        stack.append((value, None))
        return
    square = _fudged(y * y, fudge)  # ngspice: (da b - a db) / b^2, divided with the fudge again
    stack.append((value, _combine(gx, y / square, gy, -x / square)))


def _raise(stack: list, signed: bool, env: tuple) -> None:
    """``a ** b``, ``pow(a, b)`` (``signed`` False) and ``pwr(a, b)`` (True)."""
    (y, gy), (x, gx) = stack.pop(), stack.pop()
    stack.append(_power_rule(x, gx, y, gy, env[4], signed=signed))


def _modulo(stack: list, _, env: tuple) -> None:
    (y, _), (x, gx) = stack.pop(), stack.pop()
    stack.append((math.fmod(x, y) if y != 0 and not math.isinf(x) else math.nan, gx))  # C's fmod(inf, y): nan


def _compare(stack: list, test, env: tuple) -> None:
    y, x = stack.pop()[0], stack.pop()[0]
    stack.append((float(test(x, y)), None))


def _extremum(stack: list, operand: tuple[str, int], env: tuple) -> None:
    """``min`` or ``max`` of ``count`` arguments, folded left to right with the slope of the one taken."""
    name, count = operand
    args = stack[len(stack) - count :]
    del stack[len(stack) - count :]
    value, gradient = args[0]
    for other, other_gradient in args[1:]:
        takes_first = value - other < 0 if name == "min" else value - other > 0
        value = min(value, other) if name == "min" else max(value, other)
        gradient = gradient if takes_first else other_gradient
    stack.append((value, gradient))


def _atan2(stack: list, _, env: tuple) -> None:
    (x, gx), (y, gy) = stack.pop(), stack.pop()
    if gx is None and gy is None:
        stack.append((math.atan2(y, x), None))
        return
    square = x * x + y * y
    if square == 0:  # the origin (or underflow to it): no direction to take a slope in
        raise OutOfRange(f"the slope of atan2({y:g}, {x:g}) is undefined")
    stack.append((math.atan2(y, x), _combine(gy, x / square, gx, -y / square)))


def _apply(stack: list, name: str, env: tuple) -> None:
    """A function of one argument (`_UNARY`)."""
    x, gx = stack.pop()
    value, slope = _UNARY[name](x)
    if gx is None:
        stack.append((value, None))
        return
    if slope is None:
        slope = _slope(name, x, value, env[4])
    stack.append((value, _scaled(gx, slope)))


def _unknown(stack: list, name: str, env: tuple) -> None:  # pragma: no cover - the front end checks the names
    raise OutOfRange(f"unknown function {name}")


def _branch(stack: list, target: int, env: tuple) -> None:  # pragma: no cover - `Program.evaluate` jumps itself
    """Jump to ``target`` unless the value on top (popped) is true: the ternary's condition."""


def _jump(stack: list, target: int, env: tuple) -> None:  # pragma: no cover - `Program.evaluate` jumps itself
    """Jump to ``target``: the end of the ternary's first branch."""


_LEAVES = {"control": _control, "time": _read, "temper": _read}
_BINARY = {"add": _add, "sub": _subtract, "mul": _multiply, "div": _divide, "mod": _modulo}
_COMPARISONS = {"eq": operator.eq, "ne": operator.ne, "lt": operator.lt, "le": operator.le, "gt": operator.gt,
                "ge": operator.ge, "and": lambda x, y: bool(x) and bool(y), "or": lambda x, y: bool(x) or bool(y)}  # fmt: skip


@dataclass(frozen=True, eq=False)
class Program:
    """A behavioural expression compiled once (`compile_expression`), evaluated at every Newton iteration.

    Attributes
    ----------
    code : tuple of (function, operand)
        The instructions in postfix order; `_branch` and `_jump` carry the
        index they jump to.
    units : tuple of tuple of float
        The gradient of each control with respect to the controls (the rows of the identity).
    """

    code: tuple
    units: tuple

    @property
    def size(self) -> int:
        """The number of controls."""
        return len(self.units)

    def evaluate(self, controls: Sequence[float], *, time: float = 0.0, temper: float = 27.0,
                 gmin: float = 1e-12) -> tuple[float, np.ndarray]:  # fmt: skip
        """The value and gradient at ``controls``: parameters, result and errors as :func:`evaluate`'s."""
        env = (np.asarray(controls, dtype=float).tolist(), self.units, time, temper, gmin * 1e-20)
        code, stack, pc, end = self.code, [], 0, len(self.code)
        while pc < end:
            function, operand = code[pc]
            pc += 1
            if function is _branch:
                if not stack.pop()[0]:
                    pc = operand
            elif function is _jump:
                pc = operand
            else:
                function(stack, operand, env)
        value, gradient = stack.pop()
        return float(value), (np.zeros(self.size) if gradient is None else np.array(gradient, dtype=float))


def compile_expression(tree: tuple, size: int) -> Program:
    """The `Program` of an expression tree (`netc.netlist.behavioural.Behaviour.tree`) of ``size`` controls.

    The tree is walked once with an explicit stack of steps: a node to
    expand, an instruction to emit, or a jump whose target is the next
    instruction. A ternary (or ``if``) becomes its condition, a `_branch` past
    its first branch, the first branch, a `_jump` past the second, and the
    second; a function's name is resolved here, once.
    """
    code: list[list] = []
    work: list[tuple[str, object]] = [("node", tree)]
    while work:
        step, item = work.pop()
        if step == "emit":
            code.append(item)
        elif step == "target":
            item[1] = len(code)
        else:
            work.extend(reversed(_expand(item)))
    units = tuple(tuple(1.0 if j == k else 0.0 for j in range(size)) for k in range(size))
    return Program(tuple((function, operand) for function, operand in code), units)


def _expand(node: tuple) -> list[tuple[str, object]]:
    """The steps of one node, in the order they run."""
    kind = node[0]
    if kind == "num":
        return [("emit", [_push, (node[1], None)])]
    if kind in _LEAVES:
        return [("emit", [_LEAVES[kind], node[1] if kind == "control" else 2 if kind == "time" else 3])]
    if kind == "ternary" or (kind == "call" and node[1] == "if"):
        condition, first, second = node[1:4] if kind == "ternary" else node[2]
        branch, jump = [_branch, None], [_jump, None]
        return [("node", condition), ("emit", branch), ("node", first), ("emit", jump), ("target", branch),
                ("node", second), ("target", jump)]  # fmt: skip
    if kind in ("neg", "not"):
        return [("node", node[1]), ("emit", [_negate if kind == "neg" else _not, None])]
    if kind == "call":
        return [*(("node", arg) for arg in node[2]), ("emit", _function(node[1], len(node[2])))]
    if kind in _BINARY:
        instruction = [_BINARY[kind], None]
    elif kind == "pow":
        instruction = [_raise, False]
    else:
        instruction = [_compare, _COMPARISONS[kind]]
    return [("node", node[1]), ("node", node[2]), ("emit", instruction)]


def _function(name: str, count: int) -> list:
    """The instruction of a call of ``name`` with ``count`` arguments."""
    if name in ("pow", "pwr"):
        return [_raise, name == "pwr"]
    if name in ("min", "max"):
        return [_extremum, (name, count)]
    if name == "atan2":
        return [_atan2, None]
    return [_apply, name] if name in _UNARY else [_unknown, name]


def evaluate(tree: tuple, controls: Sequence[float], *, time: float = 0.0, temper: float = 27.0,
             gmin: float = 1e-12) -> tuple[float, np.ndarray]:  # fmt: skip
    """The value of a behavioural expression and its gradient with respect to its controls.

    Compiles the tree for this one evaluation; a simulation compiles each
    expression once (`compile_expression`) and evaluates its `Program`.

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
    return compile_expression(tree, len(controls)).evaluate(controls, time=time, temper=temper, gmin=gmin)
