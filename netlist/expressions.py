"""A small, safe interpreter for the expressions in ``{...}`` and ``'...'`` values.

Expressions are parsed with their own grammar (``expressions.lark``, read by
`netc.netlist.expression_trees`) into a tree of tuples and evaluated by walking it with an explicit stack (deep
nesting costs no Python recursion): there is no Python ``eval``, no
attribute access, and no names but parameters, the constants ``pi`` and
``e`` and the functions of `FUNCTIONS`. Numbers follow ngspice's numparam
reading (see `netc.netlist.values`). Every failure is a `NetlistError` at the
position of the offending part: syntax, unknown names and functions, wrong
argument counts, division by zero, overflow, domain errors, and results that
are not finite; underflow is kept, as ngspice keeps it, with a warning.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from typing import TYPE_CHECKING

from .diagnostics import Diagnostic, LimitError, NetlistError, Span, warning
from .functions import CONSTANTS, FUNCTIONS
from .limits import Limits

if TYPE_CHECKING:
    from lark import Lark

__all__ = ["Expression", "parse_expression", "evaluate", "FUNCTIONS", "CONSTANTS"]

Locate = Callable[[int], Span]


_BINARY = {
    "eq": lambda a, b: float(a == b),
    "ne": lambda a, b: float(a != b),
    "lt": lambda a, b: float(a < b),
    "le": lambda a, b: float(a <= b),
    "gt": lambda a, b: float(a > b),
    "ge": lambda a, b: float(a >= b),
    "and": lambda a, b: float(bool(a) and bool(b)),
    "or": lambda a, b: float(bool(a) or bool(b)),
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
    "mod": math.fmod,
    "pow": math.pow,
}
_NOT_FINITE = frozenset({"nan", "inf", "infinity"})
#: operations that can shrink non-zero numbers to zero by underflow
_SHRINKING = frozenset({"mul", "div", "pow", "exp"})
_SYMBOL = {"add": "+", "sub": "-", "mul": "*", "div": "/", "mod": "%", "pow": "^", "eq": "==", "ne": "!=",
           "lt": "<", "le": "<=", "gt": ">", "ge": ">=", "and": "&&", "or": "||"}  # fmt: skip


@dataclass(frozen=True)
class Expression:
    """A parsed expression.

    ``tree`` is made of tuples: ``("num", value)``, ``("name", lower_name,
    offset)``, ``("neg", x)``, ``("not", x)``, ``(op, a, b, offset)`` for the binary
    operators, ``("ternary", condition, then, otherwise, offset)``, ``("call",
    name, args, offset)`` and, for behavioural sources, ``("probe", "v", node,
    node or None, offset)`` and ``("probe", "i", element, None, offset)``;
    offsets count characters from the start of ``text``, which ``locate``
    turns into source positions.
    """

    text: str
    tree: tuple
    locate: Locate = field(compare=False, repr=False)
    warnings: tuple[Diagnostic, ...] = field(default=(), compare=False, repr=False)

    @property
    def span(self) -> Span:
        return self.locate(0)

    def names(self) -> set[str]:
        """The parameter names (lower case) the expression reads."""
        found, stack = set(), [self.tree]
        while stack:
            node = stack.pop()
            if node[0] == "name":
                found.add(node[1])
            elif node[0] == "call":
                stack.extend(node[2])
            elif node[0] not in ("num", "probe"):
                stack.extend(part for part in node[1:] if isinstance(part, tuple))
        return found

    def probes(self) -> list[tuple]:
        """The ``("probe", ...)`` nodes of the tree (``v(n)``, ``v(a,b)``, ``i(X)``), in no particular order."""
        found, stack = [], [self.tree]
        while stack:
            node = stack.pop()
            if node[0] == "probe":
                found.append(node)
            elif node[0] == "call":
                stack.extend(node[2])
            elif node[0] not in ("num", "name"):
                stack.extend(part for part in node[1:] if isinstance(part, tuple))
        return found


@cache
def _parser() -> Lark:
    """The parser of ``expressions.lark``, loaded on the first expression: a netlist without any never imports lark."""
    from .grammars import load_grammar

    return load_grammar("expressions.lark")


def _depth(tree: tuple) -> int:
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        children = node[2] if node[0] == "call" else () if node[0] == "probe" else node[1:]
        stack.extend((c, level + 1) for c in children if isinstance(c, tuple))
    return deepest


def _nesting(text: str) -> int:
    depth = deepest = 0
    for char in text:
        if char == "(":
            depth += 1
            deepest = max(deepest, depth)
        elif char == ")":
            depth -= 1
    return deepest


def _too_deep(locate: Locate, what: str, limits: Limits) -> LimitError:
    return LimitError.at(locate(0), f"{what}the expression nests deeper than {limits.max_expression_depth} levels "
                         "(parentheses, function calls, chained operators)",
                         "split it into .param definitions, or raise Limits.max_expression_depth")  # fmt: skip


def parse_expression(text: str, locate: Locate, *, limits: Limits = Limits(), what: str = "") -> Expression:
    """Parse ``text`` (without its braces or quotes) into an `Expression`.

    Parameters
    ----------
    text : the expression
    locate : maps an offset in ``text`` to its source position
    limits : ``max_expression_length`` and ``max_expression_depth`` apply
    what : names the card in messages (``"R1: "``)

    Raises
    ------
    NetlistError
        At the position of the first syntax error, unknown function or bad number.
    LimitError
        When the expression is too long or too deeply nested.
    """
    if len(text) > limits.max_expression_length:
        raise LimitError.at(locate(0), f"{what}the expression is longer than {limits.max_expression_length} characters",
                            "split it into .param definitions, or raise Limits.max_expression_length")  # fmt: skip
    if not text.strip():
        raise NetlistError.at(locate(0), f"{what}empty expression", "write a value between the braces")
    if _nesting(text) > limits.max_expression_depth:
        raise _too_deep(locate, what, limits)
    from .expression_trees import build_tree  # lark, loaded by the first expression (see that module)

    tree, found = build_tree(_parser(), text, locate, what)
    if _depth(tree) > limits.max_expression_depth:
        raise _too_deep(locate, what, limits)
    notes = tuple(warning(locate(offset), f"{what}{message}", hint) for offset, message, hint in found)
    return Expression(text, tree, locate, notes)


def evaluate(expression: Expression, lookup: Callable[[str], float | None], *, what: str = "",
             notes: dict[Span, Diagnostic] | None = None, functions: Mapping | None = None) -> float:  # fmt: skip
    """The value of ``expression``; ``lookup(name)`` gives a parameter's value or None.

    ``functions`` replaces `FUNCTIONS` (a Monte Carlo run's, whose statistical
    functions draw: `netc.netlist.functions.monte_carlo_functions`).

    The tree is walked with an explicit stack, so nesting costs no Python
    recursion. A product, quotient, power or ``exp`` of non-zero numbers that
    underflows to zero, and any result below the smallest normal double
    (2.2e-308), is kept, as ngspice keeps it, with a warning in ``notes``
    (one per source position).

    Raises
    ------
    NetlistError
        At the offending part: an undefined name, division by zero, overflow,
        a domain error, or a result that is not a finite number.
    """
    locate = expression.locate

    def fail(offset: int, message: str, hint: str | None = None):
        raise NetlistError.at(locate(offset), f"{what}{message} in {{{expression.text}}}", hint)

    def note(offset: int, shown: str, result: float) -> None:
        if notes is not None:
            span = locate(offset)
            notes.setdefault(span, warning(span, f"{what}{shown} underflows to {result:g} in {{{expression.text}}}",
                                           "double precision ends near 1e-308; check the exponent"))  # fmt: skip

    values: list[float] = []
    stack: list[tuple[tuple, bool]] = [(expression.tree, False)]
    while stack:
        node, ready = stack.pop()
        kind = node[0]
        if kind == "num":
            values.append(node[1])
        elif kind == "name":
            value = lookup(node[1])
            if value is None:
                value = CONSTANTS.get(node[1])
            if value is None and node[1] in _NOT_FINITE:
                fail(node[2], f"{node[1]!r} is not a value netc accepts", "element values must be finite numbers")
            if value is None:
                fail(node[2], f"undefined parameter {node[1]!r}", "define it with .param or as a subcircuit parameter")
            values.append(value)
        elif kind == "probe":
            quantity = "a node voltage" if node[1] == "v" else "a branch current"
            probe = f"{node[1]}({node[2]}{',' + node[3] if node[3] else ''})"
            fail(node[4], f"{probe} reads {quantity}, which only behavioural sources may use",
                 "B sources, E and G VALUE= and POLY sources read v() and i(); parameters are numbers")  # fmt: skip
        elif kind == "ternary":
            if ready:  # the condition's value is on top: evaluate only the branch it takes
                stack.append((node[2] if values.pop() else node[3], False))
            else:
                stack.extend(((node, True), (node[1], False)))
        elif not ready:
            stack.append((node, True))
            children = node[2] if kind == "call" else node[1:2] if kind in ("neg", "not") else node[1:3]
            stack.extend((child, False) for child in reversed(children))
        elif kind == "neg":
            values.append(-values.pop())
        elif kind == "not":
            values.append(float(not values.pop()))
        elif kind == "call":
            count = len(node[2])
            args = values[len(values) - count :]
            del values[len(values) - count :]
            shown = f"{node[1]}({', '.join(f'{a:g}' for a in args)})"
            try:
                result = float((functions or FUNCTIONS)[node[1]][0](*args))
            except (ValueError, OverflowError, ZeroDivisionError) as exc:
                fail(node[3], f"{shown} is undefined ({_reason(exc)})")
            if not math.isfinite(result):
                fail(node[3], f"{shown} overflows")
            if _underflows(node[1], args, result):
                note(node[3], shown, result)
            values.append(result)
        else:
            b, a = values.pop(), values.pop()
            shown = f"{a:g} {_SYMBOL[kind]} {b:g}"
            try:
                result = _BINARY[kind](a, b)
            except ZeroDivisionError:
                fail(node[3], "division by zero")
            except (ValueError, OverflowError) as exc:
                fail(node[3], f"{shown} is undefined ({_reason(exc)})")
            if not math.isfinite(result):
                fail(node[3], f"{shown} overflows")
            if _underflows(kind, (a, b), result):
                note(node[3], shown, result)
            values.append(result)
    (value,) = values
    if not math.isfinite(value):
        fail(0, "the result is not a finite number")
    return value


def _underflows(operation: str, args, result: float) -> bool:
    """Whether ``result`` lost its magnitude to underflow here: below the normal doubles, or 0 from
    non-zero numbers, when no argument was already below them (that one was warned about)."""
    smallest = sys.float_info.min
    if any(0.0 < abs(a) < smallest for a in args):
        return False
    if result != 0.0:
        return abs(result) < smallest
    return operation in _SHRINKING and all(a != 0.0 for a in args)


def _reason(exc: Exception) -> str:
    if isinstance(exc, OverflowError):
        return "overflow"
    if isinstance(exc, ZeroDivisionError):
        return "division by zero"
    return "domain error"
