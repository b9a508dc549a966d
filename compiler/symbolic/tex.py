"""LaTeX of an expanded H(s), written as ``sympy.latex`` writes ``SymbolicValue.expr``, without SymPy.

``expr`` is N(s)/D(s), each ``sum c_k s**k``; SymPy flattens the constant
coefficient's terms into the sum, merges a one-term coefficient with its
power of s and keeps a coefficient of several terms as a factor in
brackets. Its LaTeX printer orders a sum's terms lexicographically by their
exponents over the generators sorted by name (the symbols, then the bracketed
sums), writes a product's factors number first, then by name, a negative
leading coefficient as a minus sign, and the quotient as ``\\frac{N}{D}``.
``rational_latex`` does the same from the coefficients (`polynomials.Terms`)
for the shapes it knows: integer coefficients, each symbol to an integer
power (a negative one written as a fraction, ``\\frac{L_{1} s}{R_{1}}``),
names SymPy's LaTeX printer writes with subscripts but no Greek letters or
accents, a denominator that is 1 or a sum. For any other
shape it answers None, and SymPy writes it (``transfer_latex``).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cache

from .meanings import Power
from .printing import latex, sympy_literals

__all__ = ["transfer_latex", "rational_latex", "symbol_latex"]

_NAME_WITH_DIGITS = re.compile(r"^([^\W\d_]+)(\d+)$", re.UNICODE)


@cache
def _special_words() -> frozenset[str] | None:
    """What SymPy's LaTeX printer writes as a Greek letter, a symbol or an accent: the literal tables of its
    ``printing/latex.py`` and ``core/alphabets.py``; None when they cannot be read."""
    printer = sympy_literals("printing/latex.py", ("tex_greek_dictionary", "other_symbols", "modifier_dict"))
    greek = sympy_literals("core/alphabets.py", ("greeks",))
    if printer is None or greek is None or not printer | greek:
        return None
    return frozenset(word.lower() for word in printer | greek)


@cache
def symbol_latex(name: str) -> str | None:
    """``R_{1}`` for ``R1``: the symbol ``name`` as SymPy's LaTeX printer writes it, or None for a name it
    writes with a Greek letter, an accent, a superscript or a subscript of its own (``tau``, ``Rhat``, ``R_in``)."""
    special = _special_words()
    if special is None or not name or any(ch in name for ch in "_^{"):
        return None
    match = _NAME_WITH_DIGITS.match(name)
    base, sub = match.groups() if match else (name, None)
    lowered = base.lower()
    if lowered in special or any(lowered.endswith(word) and len(lowered) > len(word) for word in special):
        return None  # (an ending that is a Greek name or an accent is rewritten too: conservative)
    return base if sub is None else f"{base}_{{{sub}}}"


@dataclass
class _Term:
    """coefficient * prod(name ** exponent) [* (bracket)]: one term of N or D as SymPy holds it."""

    coefficient: int
    factors: dict[str, int]
    bracket: list[_Term] | None = field(default=None)

    def key(self, names: Sequence[str]) -> tuple:
        return tuple(self.factors.get(n, 0) for n in names) + (self.bracket is not None,)

    def names(self) -> set[str]:
        return set(self.factors)


def _terms(coefficient, symbols: list) -> list[_Term] | None:
    """The terms of one coefficient (`Terms`) as (integer, {name: exponent}), or None for another shape."""
    if not hasattr(coefficient, "terms"):
        return None  # a quotient of sums
    out = []
    for monomial, c in coefficient.terms.items():
        if isinstance(c, Fraction) and c.denominator != 1:
            return None
        factors = {}
        for k, e in enumerate(monomial):
            if e:
                if symbols[k] is None:
                    return None
                factors[symbols[k]] = e
        out.append(_Term(int(c), factors))
    return out


def _polynomial(coefficients, symbols: list) -> list[_Term] | None:
    """``sum c_k s**k`` as SymPy's flattened sum: the constant's terms, one-term coefficients merged with s**k,
    longer ones kept as a bracket times s**k."""
    out = []
    for k, c in enumerate(coefficients):
        if not c:
            continue
        terms = _terms(c, symbols)
        if terms is None:
            return None
        if k == 0:
            out += terms
        elif len(terms) == 1:
            out.append(_Term(terms[0].coefficient, {**terms[0].factors, "s": k}))
        else:
            out.append(_Term(1, {"s": k}, terms))
    return out


def _factor(name: str, exponent: int) -> str:
    tex = symbol_latex(name)
    return tex if exponent == 1 else f"{tex}^{{{exponent}}}"


def _product(term: _Term, under: str = "") -> str:
    """A term with a positive coefficient: the number (unless 1), then the factors by name, then the bracket;
    over the factors with negative exponents (and ``under``, a sum in brackets) when there are any."""
    upper = {n: e for n, e in term.factors.items() if e > 0}
    parts = [str(term.coefficient)] if term.coefficient != 1 or not (upper or term.bracket) else []
    parts += [_factor(n, e) for n, e in sorted(upper.items())]
    if term.bracket is not None:
        parts.append(rf"\left({_sum(term.bracket)}\right)")
    lower = [_factor(n, -e) for n, e in sorted(term.factors.items()) if e < 0]
    if under:  # a sum alone is the denominator; after other factors, a factor in brackets
        lower.append(rf"\left({under}\right)" if lower else under)
    return " ".join(parts) if not lower else rf"\frac{{{' '.join(parts)}}}{{{' '.join(lower)}}}"


def _signed(term: _Term, *, first: bool) -> str:
    if term.coefficient < 0:
        positive = _Term(-term.coefficient, term.factors, term.bracket)
        if first and not (term.factors or term.bracket):
            return str(term.coefficient)  # a lone negative number prints as itself
        return ("- " if first else " - ") + _product(positive)
    return ("" if first else " + ") + _product(term)


def _ordered(terms: list[_Term]) -> list[_Term]:
    """SymPy's order of a sum's terms (``Expr.as_ordered_terms``): descending exponents over the names sorted,
    a bracket after every name; a positive number before a negative multiple of one factor (``1 - 2 s``)."""
    if len(terms) == 2:
        number = [t for t in terms if not t.factors and t.bracket is None]
        other = [t for t in terms if t not in number]
        if (
            len(number) == 1
            and number[0].coefficient > 0
            and other[0].coefficient < 0
            and other[0].bracket is None
            and len(other[0].factors) == 1
        ):
            return [number[0], other[0]]
    names = sorted(set().union(*(t.names() for t in terms)))
    return sorted(terms, key=lambda t: t.key(names), reverse=True)


def _sum(terms: list[_Term]) -> str:
    ordered = _ordered(terms)
    return "".join(_signed(t, first=k == 0) for k, t in enumerate(ordered))


def _symbols(variables) -> list | None:
    """Each variable's symbol name when it stands for a symbol to the power 1 that LaTeX writes plainly, else None."""
    out = []
    for meaning in variables.meanings:
        plain = isinstance(meaning, Power) and meaning.exponent == 1 and symbol_latex(meaning.symbol.name)
        out.append(meaning.symbol.name if plain and meaning.symbol.name != "s" else None)
    return out


def rational_latex(coefficients) -> str | None:
    """``sympy.latex`` of N(s)/D(s) (`rational.Coefficients`, ascending powers of s), or None for a shape this
    module does not write (see the module's docstring)."""
    symbols = _symbols(coefficients.variables)
    if symbols is None or symbol_latex("s") != "s":
        return None
    num, den = _polynomial(coefficients.num, symbols), _polynomial(coefficients.den, symbols)
    if num is None or den is None:
        return None
    if not num:
        return "0"
    if len(den) == 1 and den[0].factors == {} and den[0].bracket is None and den[0].coefficient == 1:
        return _sum(num)  # H is N itself
    if len(den) < 2:
        return None  # a monomial denominator: SymPy merges it into N's factors
    if len(num) > 1:
        return rf"\frac{{{_sum(num)}}}{{{_sum(den)}}}"
    (top,) = num  # one term over D: SymPy's numerator is its positive factors, its denominator the rest and D
    sign = "- " if top.coefficient < 0 else ""
    return sign + _product(_Term(abs(top.coefficient), top.factors, top.bracket), _sum(den))


def transfer_latex(value) -> str:
    """LaTeX of a `SymbolicValue`, as ``sympy.latex(value.expr)`` gives it: written from the expanded
    coefficients for the shapes this module knows, by SymPy for the others (and for the nested form)."""
    if value.coefficients is not None:
        written = rational_latex(value.coefficients)
        if written is not None:
            return written
    return latex(value.expr)
