"""What the generators of the symbolic rings stand for, written and evaluated without SymPy where it can be.

A generator is an element's or a parameter's symbol to a rational power
(`Power`: ``C1``, ``1/R1`` for a conductance, ``sqrt(L1)`` for a coupled
inductor), or, for what only SymPy can write (a value through ``sqrt()`` of
parameters, the root of a numeric inductance), a SymPy expression
(`Written`). Both write their positive powers as SymPy's printer does
(``L1**(3/2)``, ``sqrt(L1)``), evaluate at numbers, and give their SymPy
expression on request, so an expanded H(s) in letters never needs SymPy
loaded, and ``.expr`` is the same object as before.
"""

from __future__ import annotations

import cmath
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from .printing import expression_text, symbol_text

__all__ = ["Name", "Power", "Written", "exact", "named_values"]


def exact(value: float) -> Fraction:
    """The rational a float reads as in its shortest decimal form (``0.001`` is 1/1000)."""
    return Fraction(repr(float(value)))


@dataclass(frozen=True)
class Name:
    """An element's or a parameter's symbol: positive for a positive R, L, C or parameter, else real."""

    name: str
    positive: bool

    def sympy(self):
        """The SymPy symbol (the same object SymPy caches for this name and assumption)."""
        import sympy

        return sympy.Symbol(self.name, positive=True) if self.positive else sympy.Symbol(self.name, real=True)


def named_values(values: Mapping) -> dict[str, object]:
    """Symbol -> number with the symbols as their names (`Name`, SymPy symbol or name alike)."""
    return {getattr(key, "name", key): value for key, value in values.items()}


@dataclass(frozen=True)
class Power:
    """``symbol ** exponent``, the exponent a rational (1, -1 or 1/2)."""

    symbol: Name
    exponent: Fraction = Fraction(1)

    @property
    def names(self) -> frozenset[str]:
        return frozenset((self.symbol.name,))

    def text(self, power: int) -> str:
        """This meaning to a positive integer ``power``, as ``str`` of the SymPy expression writes it."""
        q = self.exponent * power
        name = symbol_text(self.symbol.name)
        if q < 0:
            return expression_text(self.expr() ** power)
        if q == 1:
            return name
        if q.denominator == 1:
            return f"{name}**{q.numerator}"
        if q == Fraction(1, 2):
            return f"sqrt({name})"
        return f"{name}**({q.numerator}/{q.denominator})"

    def value(self, values: Mapping[str, object]) -> complex:
        x = complex(values[self.symbol.name])
        q = self.exponent
        if q.denominator == 1:
            return x ** int(q)
        if q.denominator == 2:
            return cmath.sqrt(x) ** int(2 * q)
        return x ** float(q)

    def expr(self):
        import sympy

        return self.symbol.sympy() ** sympy.Rational(self.exponent.numerator, self.exponent.denominator)


@dataclass(frozen=True)
class Written:
    """A meaning only SymPy writes: ``expression`` (a SymPy expression in the element and parameter symbols)."""

    expression: object

    @property
    def names(self) -> frozenset[str]:
        return frozenset(x.name for x in self.expression.free_symbols)

    def text(self, power: int) -> str:
        return expression_text(self.expression**power)

    def value(self, values: Mapping[str, object]) -> complex:
        import sympy

        at = {x: sympy.sympify(values[x.name]) for x in self.expression.free_symbols}
        return complex(sympy.N(self.expression.xreplace(at), 30))

    def expr(self):
        return self.expression
