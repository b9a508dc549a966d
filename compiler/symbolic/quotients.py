"""Rational functions of the ``.param`` symbols over QQ, on python-flint: most element values need no SymPy.

``R1 1 2 {R}`` or ``C1 2 0 {tau/R}`` is a quotient of polynomials in the
parameters; `Quotient` does the four operations and integer powers on such
values exactly, so ``netc.compiler.symbolic.parameters`` reads them without
SymPy, and the substitution puts them into N and D as polynomials. What is
no rational function (``sqrt(R)``, ``pi``, ``R**0.5``) raises `NotRational`;
the caller then reads the values with SymPy instead. A `Quotient` is also a
generator meaning (``names``, ``text``, ``value``, ``expr``, as in
``netc.compiler.symbolic.meanings``) for the nested form, which needs the
value as a SymPy expression.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction

from .meanings import Name
from .printing import expression_text
from .ring import Ring, number, rational_ring

__all__ = ["NotRational", "Quotient"]


class NotRational(ArithmeticError):
    """A value that is no rational function of the parameters (a function, a constant, a fractional power)."""


class Quotient:
    """num / den, polynomials over QQ in the parameter ``symbols`` (den nonzero; not reduced to lowest terms)."""

    def __init__(self, num, den, symbols: Sequence[Name]):
        self.num, self.den, self.symbols = num, den, tuple(symbols)

    @staticmethod
    def ring(symbols: Sequence[Name]) -> Ring:
        return rational_ring(len(symbols))

    @classmethod
    def generator(cls, k: int, symbols: Sequence[Name]) -> Quotient:
        """The k-th parameter symbol."""
        ring = cls.ring(symbols)
        return cls(ring.gens[k], ring.one, symbols)

    @classmethod
    def constant(cls, value: Fraction, symbols: Sequence[Name]) -> Quotient:
        ring = cls.ring(symbols)
        return cls(ring(value), ring.one, symbols)

    def _lift(self, other) -> Quotient:
        if isinstance(other, Quotient):
            return other
        if isinstance(other, (int, Fraction)):
            return Quotient.constant(Fraction(other), self.symbols)
        raise NotRational(f"{other!r} is no rational function of the parameters")

    def __add__(self, other) -> Quotient:
        other = self._lift(other)
        return Quotient(self.num * other.den + other.num * self.den, self.den * other.den, self.symbols)

    __radd__ = __add__

    def __neg__(self) -> Quotient:
        return Quotient(-self.num, self.den, self.symbols)

    def __sub__(self, other) -> Quotient:
        return self + (-self._lift(other))

    def __rsub__(self, other) -> Quotient:
        return self._lift(other) + (-self)

    def __mul__(self, other) -> Quotient:
        other = self._lift(other)
        return Quotient(self.num * other.num, self.den * other.den, self.symbols)

    __rmul__ = __mul__

    def __truediv__(self, other) -> Quotient:
        other = self._lift(other)
        if other.num.is_zero():
            raise NotRational("a division by zero")
        return Quotient(self.num * other.den, self.den * other.num, self.symbols)

    def __rtruediv__(self, other) -> Quotient:
        return self._lift(other) / self

    def __pow__(self, exponent) -> Quotient:
        exponent = self._lift(exponent)
        if not (exponent.num.is_constant() and exponent.den.is_constant()):
            raise NotRational("a power with a symbolic exponent")
        value = Fraction(number(exponent.num.leading_coefficient() if not exponent.num.is_zero() else 0)) / Fraction(
            number(exponent.den.leading_coefficient())
        )
        if value.denominator != 1:
            raise NotRational("a fractional power")
        k = value.numerator
        if k < 0:
            if self.num.is_zero():
                raise NotRational("a division by zero")
            return Quotient(self.den ** (-k), self.num ** (-k), self.symbols)
        return Quotient(self.num**k, self.den**k, self.symbols)

    @property
    def names(self) -> frozenset[str]:
        """The names of the parameters the value reads."""
        used = [max(a, b) for a, b in zip(_degrees(self.num), _degrees(self.den))]
        return frozenset(symbol.name for symbol, d in zip(self.symbols, used) if d > 0)

    def at(self, values: Sequence) -> Fraction | complex:
        """The value with parameter k set to ``values[k]`` (exact for rationals)."""
        return _evaluate(self.num, values) / _evaluate(self.den, values)

    def value(self, values: Mapping[str, object]) -> complex:
        return complex(self.at([complex(values[s.name]) for s in self.symbols]))

    def text(self, power: int) -> str:
        return expression_text(self.expr() ** power)

    def expr(self):
        """The value as a SymPy expression in the parameters' symbols."""
        symbols = [s.sympy() for s in self.symbols]
        return _expression(self.num, symbols) / _expression(self.den, symbols)


def _degrees(poly) -> tuple[int, ...]:
    return tuple(int(d) for d in poly.degrees()) if not poly.is_zero() else (0,) * poly.context().nvars()


def _evaluate(poly, values: Sequence):
    total = 0
    for monomial, coefficient in poly.terms():
        term = Fraction(number(coefficient))
        for v, e in zip(values, monomial):
            if e:
                term = term * v ** int(e)
        total += term
    return total


def _expression(poly, symbols):
    import sympy

    return sympy.Add(
        *(
            sympy.Rational(number(c)) * sympy.Mul(*(x ** int(e) for x, e in zip(symbols, m) if e))
            for m, c in poly.terms()
        )
    )
