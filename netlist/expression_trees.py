"""The lark side of `netc.netlist.expressions`: expression text to its tree of tuples.

`netc.netlist.expressions.parse_expression` imports this module, and loads the
parser of ``expressions.lark``, on the first expression it reads: a netlist
without expressions never imports lark, whose import costs a good part of a
small run's start-up.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from lark import Lark, Token, Transformer_NonRecursive, v_args
from lark.exceptions import UnexpectedInput, VisitError

from .diagnostics import NetlistError, Span
from .functions import FUNCTIONS
from .lark_errors import expression_syntax_error, unwrap
from .values import out_of_range, range_warning, read_expression_number

__all__ = ["build_tree"]

#: comparison operator -> its node (ngspice reads "=" and "<>" as "==" and "!=")
_COMPARISONS = {"==": "eq", "=": "eq", "!=": "ne", "<>": "ne", "<": "lt", "<=": "le", ">": "gt", ">=": "ge"}


class _Problem(Exception):
    """A message at an offset of the expression text, raised while building the tree."""

    def __init__(self, offset: int, message: str):
        super().__init__(message)
        self.offset = offset
        self.message = message


@v_args(meta=True)
class _TreeBuilder(Transformer_NonRecursive):
    def __init__(self):
        super().__init__()
        self.notes: list[tuple[int, str, str]] = []

    def number(self, meta, children):
        token: Token = children[0]
        number = read_expression_number(str(token))
        if isinstance(number, str):
            raise _Problem(token.start_pos, number)
        if not math.isfinite(number.value):
            raise _Problem(token.start_pos, out_of_range(str(token)))
        problem = range_warning(number, str(token))
        if problem:
            self.notes.append((token.start_pos, *problem))
        if number.scale == "m" and number.rest.lower().startswith("il"):
            self.notes.append(
                (token.start_pos, f"'{token}' inside an expression is {number.value:g}: ngspice's "
                 "numparam has no MIL, it reads m (milli)", "write 25.4u for one mil"))  # fmt: skip
        return ("num", number.value)

    def name(self, meta, children):
        return ("name", str(children[0]).lower(), children[0].start_pos)

    def call(self, meta, children):
        token, *args = children
        args = tuple(a for a in args if a is not None)
        name = str(token).lower()
        if name not in FUNCTIONS:
            raise _Problem(token.start_pos, f"unknown function {str(token)!r}; netc knows {', '.join(FUNCTIONS)}")
        _, least, most = FUNCTIONS[name]
        if len(args) < least or (most is not None and len(args) > most):
            wanted = f"{least}" if least == most else f"at least {least}"
            raise _Problem(token.start_pos, f"{name}() takes {wanted} argument{'s' * (wanted != '1')}, not {len(args)}")
        return ("call", name, args, token.start_pos)

    def probe(self, meta, children):
        """``v(n)``, ``v(a,b)`` or ``i(X)``: ``("probe", "v" or "i", a, b or None, offset)``."""
        token: Token = children[0]
        text = str(token)
        kind = text[0].lower()
        names = [part.strip() for part in text[text.index("(") + 1 : -1].split(",")]
        if kind == "i" and len(names) > 1:
            raise _Problem(token.start_pos, f"{text} names two nodes; i() reads the current of one element, i(Vx)")
        return ("probe", kind, names[0], names[1] if len(names) > 1 else None, token.start_pos)

    def ternary(self, meta, children):
        condition, then, otherwise = children
        return ("ternary", condition, then, otherwise, meta.start_pos)

    def neg(self, meta, children):
        return ("neg", children[-1])

    def not_(self, meta, children):
        return ("not", children[-1])

    def compare(self, meta, children):
        a, operator, b = children
        return (_COMPARISONS[str(operator)], a, b, operator.start_pos)

    def _binary(op):  # noqa: N805 - builds the methods below
        def method(self, meta, children):
            return (op, children[0], children[-1], meta.start_pos)

        return method

    add = _binary("add")
    sub = _binary("sub")
    mul = _binary("mul")
    div = _binary("div")
    mod = _binary("mod")
    pow = _binary("pow")
    and_ = _binary("and")
    or_ = _binary("or")


def build_tree(
    parser: Lark, text: str, locate: Callable[[int], Span], what: str
) -> tuple[tuple, list[tuple[int, str, str]]]:
    """The tree of ``text`` read by ``parser`` (of ``expressions.lark``) and its notes to warn about,
    (offset, message, hint) triples.

    Raises
    ------
    NetlistError
        At the position of the first syntax error, unknown function or bad number.
    """
    try:
        parsed = parser.parse(text)
    except UnexpectedInput as exc:
        raise expression_syntax_error(exc, text, locate, what) from None
    builder = _TreeBuilder()
    try:
        tree = builder.transform(parsed)
    except VisitError as exc:
        problem = unwrap(exc)
        if not isinstance(problem, _Problem):
            raise problem from None
        raise NetlistError.at(locate(problem.offset), f"{what}{problem.message}") from None
    return tree, builder.notes
