"""Symbolic results as text SymPy reads back: symbol names that parse as themselves, and LaTeX.

``sympy.parse_expr`` reads a name through SymPy's own namespace first, so
``E1`` (an exponential integral), ``LC`` (a leading coefficient) or ``X1.R1``
(an attribute) would not come back as the element's symbol. Such names are
written ``Symbol('E1')``, which every SymPy parser reads as that symbol;
every other name is written as it is. The check reads the name's form and
SymPy's namespace only: a netlist's names are never evaluated.
"""

from __future__ import annotations

import keyword
import re
from functools import cache

import sympy
from sympy.printing.str import StrPrinter

__all__ = ["symbol_text", "expression_text", "latex", "model_latex"]

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


@cache
def _sympy_names() -> frozenset[str]:
    namespace: dict = {}
    exec("from sympy import *", namespace)  # noqa: S102 - a fixed import, what parse_expr's namespace holds
    return frozenset(namespace)


@cache
def symbol_text(name: str) -> str:
    """``name`` when SymPy parses it as the symbol ``name``, else ``Symbol('name')``."""
    if _IDENTIFIER.match(name) and not keyword.iskeyword(name) and name not in _sympy_names():
        return name
    return f"Symbol({name!r})"


class _Printer(StrPrinter):
    """SymPy's str printer with element names written by `symbol_text`."""

    def _print_Symbol(self, expr) -> str:
        return symbol_text(expr.name)

    _print_Dummy = _print_Symbol


def expression_text(expr) -> str:
    """``expr`` as a string ``sympy.parse_expr`` reads back to an equal expression (symbols by name)."""
    return _Printer({"order": None}).doprint(expr)


def latex(expr) -> str:
    """LaTeX of ``expr``, powers of s descending."""
    return sympy.latex(expr)


def model_latex(model) -> str:
    r"""A `SymbolicModel`'s matrices as LaTeX display math (``bmatrix``), one per line."""
    lines = []
    for name, rows in model.matrices().items():
        body = r" \\ ".join(" & ".join(sympy.latex(v.expr) for v in row) for row in rows)
        label = name if name != "input_shift" else r"G_{\mathrm{shift}}"
        lines.append(rf"{label} &= \begin{{bmatrix}} {body} \end{{bmatrix}}")
    return "$$\n\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}\n$$\n"
