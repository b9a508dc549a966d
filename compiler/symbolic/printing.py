"""Symbolic results as text SymPy reads back: symbol names that parse as themselves, and LaTeX.

``sympy.parse_expr`` reads a name through SymPy's own namespace first, so
``E1`` (an exponential integral), ``LC`` (a leading coefficient) or ``X1.R1``
(an attribute) would not come back as the element's symbol. Such names are
written ``Symbol('E1')``, which every SymPy parser reads as that symbol;
every other name is written as it is. The check reads the name's form and
SymPy's namespace only: a netlist's names are never evaluated. That
namespace is ``from sympy import *``, SymPy's ``__all__``, read from its
``__init__.py`` without importing SymPy (a few hundred milliseconds), so an
expanded H(s) is written without it.
"""

from __future__ import annotations

import ast
import importlib.util
import keyword
import re
from functools import cache

__all__ = ["symbol_text", "expression_text", "latex", "model_latex", "sympy_literals"]

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def sympy_literals(path: str, names: tuple[str, ...]) -> set | None:
    """The literal values SymPy's source file ``path`` (relative to its package) binds to ``names``, read, not
    imported: the items of each ``name = ...``, ``name += ...`` and ``name.extend(...)`` of a literal list,
    tuple, set (``set([...])`` too) or dict (its keys). None when SymPy or the file cannot be read."""
    spec = importlib.util.find_spec("sympy")
    if spec is None or not spec.submodule_search_locations:
        return None
    found: set = set()
    try:
        with open(f"{spec.submodule_search_locations[0]}/{path}", encoding="utf-8") as file:
            tree = ast.parse(file.read())
        for node in tree.body:
            value = None
            if isinstance(node, ast.Assign) and any(getattr(target, "id", None) in names for target in node.targets):
                value = node.value
            elif isinstance(node, (ast.AugAssign, ast.AnnAssign)) and getattr(node.target, "id", None) in names:
                value = node.value
            elif (
                isinstance(node, ast.Expr)
                and isinstance(node.value, ast.Call)
                and isinstance(node.value.func, ast.Attribute)
                and getattr(node.value.func.value, "id", None) in names
                and node.value.func.attr == "extend"
            ):
                value = node.value.args[0]
            if isinstance(value, ast.Dict):
                found.update(ast.literal_eval(key) for key in value.keys)
            elif isinstance(value, ast.Call) and value.args:  # set([...])
                found.update(ast.literal_eval(value.args[0]))
            elif value is not None:
                found.update(ast.literal_eval(value))
    except (OSError, SyntaxError, ValueError, TypeError):
        return None
    return found


@cache
def _sympy_names() -> frozenset[str]:
    """The names ``from sympy import *`` binds: the literal ``__all__`` of SymPy's ``__init__.py`` and its extensions."""
    names = sympy_literals("__init__.py", ("__all__",))
    return frozenset() if names is None else frozenset(names | {"__builtins__"})  # exec puts it in the namespace too


@cache
def symbol_text(name: str) -> str:
    """``name`` when SymPy parses it as the symbol ``name``, else ``Symbol('name')``."""
    if _IDENTIFIER.match(name) and not keyword.iskeyword(name) and name not in _sympy_names():
        return name
    return f"Symbol({name!r})"


@cache
def _printer_class():
    from sympy.printing.str import StrPrinter

    class Printer(StrPrinter):
        """SymPy's str printer with element names written by `symbol_text`."""

        def _print_Symbol(self, expr) -> str:
            return symbol_text(expr.name)

        _print_Dummy = _print_Symbol

    return Printer


def expression_text(expr) -> str:
    """``expr`` (a SymPy expression) as a string ``sympy.parse_expr`` reads back to an equal expression."""
    return _printer_class()({"order": None}).doprint(expr)


def latex(expr) -> str:
    """LaTeX of ``expr``, powers of s descending."""
    import sympy

    return sympy.latex(expr)


def model_latex(model) -> str:
    r"""A `SymbolicModel`'s matrices as LaTeX display math (``bmatrix``), one per line."""
    import sympy

    lines = []
    for name, rows in model.matrices().items():
        body = r" \\ ".join(" & ".join(sympy.latex(v.expr) for v in row) for row in rows)
        label = name if name != "input_shift" else r"G_{\mathrm{shift}}"
        lines.append(rf"{label} &= \begin{{bmatrix}} {body} \end{{bmatrix}}")
    return "$$\n\\begin{aligned}\n" + " \\\\\n".join(lines) + "\n\\end{aligned}\n$$\n"
