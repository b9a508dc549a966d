"""The polynomial rings of the symbolic path, ZZ[s, x1, ...] and QQ[s, x1, ...], on python-flint.

The symbolic MNA entries, the fraction-free elimination, the gcd
cancellation and the parameter substitution all run on FLINT's sparse
multivariate polynomials (``fmpz_mpoly`` and ``fmpq_mpoly``, in C), which
keeps an all-symbolic ladder's determinant, thousands of terms, a matter
of milliseconds. A `Ring` names one context and builds its elements; the
functions below are the few operations the path needs beyond the
polynomials' own arithmetic (``+``, ``-``, ``*``, ``**``, exact ``/``,
``gcd``, ``len``). Monomials are exponent tuples in the ring's generator
order, s first; the order of terms is lexicographic in that order.
"""

from __future__ import annotations

from fractions import Fraction
from math import lcm as integer_lcm

import flint

__all__ = ["Ring", "integer_ring", "rational_ring", "number", "degree", "cancel", "lcm", "terms", "cleared"]


class Ring:
    """ZZ[generators] or QQ[generators]: the context of a family of polynomials and their constructors.

    Attributes
    ----------
    context : the FLINT context (``fmpz_mpoly_ctx`` or ``fmpq_mpoly_ctx``)
    rational : whether the coefficients are rationals (QQ) rather than integers (ZZ)
    """

    def __init__(self, context, *, rational: bool):
        self.context, self.rational = context, rational
        self.gens = tuple(context.gens())
        self.zero = context.constant(0)
        self.one = context.constant(1)

    @property
    def ngens(self) -> int:
        return self.context.nvars()

    def __call__(self, value):
        """``value`` (an int, a `Fraction`, or a polynomial of this ring or of its ZZ twin) in this ring."""
        if isinstance(value, (flint.fmpz_mpoly, flint.fmpq_mpoly)):
            if value.context() is self.context:
                return value
            return self.from_dict(value.to_dict())
        if isinstance(value, Fraction):
            value = flint.fmpq(value.numerator, value.denominator)
        return self.context.constant(value)

    def from_dict(self, coefficients: dict[tuple[int, ...], object]):
        """The polynomial with these (exponents -> coefficient) terms; over ZZ the coefficients must be integers."""
        if self.rational:
            return self.context.from_dict({m: _rational(c) for m, c in coefficients.items()})
        return self.context.from_dict({m: _integer(c) for m, c in coefficients.items()})


def _rational(c):
    if isinstance(c, Fraction):
        return flint.fmpq(c.numerator, c.denominator)
    return c


def _integer(c) -> int:
    value = number(c)
    if isinstance(value, Fraction):
        if value.denominator != 1:
            raise ValueError(f"{value} is no integer coefficient")
        return value.numerator
    return value


def number(c) -> int | Fraction:
    """A coefficient (FLINT's ``fmpz`` or ``fmpq``, or a Python number) as an int, or a `Fraction` when it is none."""
    if isinstance(c, flint.fmpq):
        p, q = int(c.p), int(c.q)
        return p if q == 1 else Fraction(p, q)
    if isinstance(c, Fraction):
        return c.numerator if c.denominator == 1 else c
    return int(c)


def _names(count: int) -> tuple[str, ...]:
    return tuple("s" if k == 0 else f"x{k}" for k in range(count))


def integer_ring(count: int) -> Ring:
    """ZZ[s, x1, ..., x(count-1)]."""
    return Ring(flint.fmpz_mpoly_ctx.get(_names(count), "lex"), rational=False)


def rational_ring(count: int) -> Ring:
    """QQ[s, x1, ..., x(count-1)]."""
    return Ring(flint.fmpq_mpoly_ctx.get(_names(count), "lex"), rational=True)


def degree(poly, k: int) -> int:
    """The degree of ``poly`` in generator ``k``, -1 for the zero polynomial."""
    return -1 if poly.is_zero() else int(poly.degrees()[k])


def terms(poly) -> list[tuple[tuple[int, ...], object]]:
    """(exponents, coefficient) of every term, leading term first."""
    return list(poly.terms())


def cancel(num, den) -> tuple:
    """num/den with their gcd divided out and den's leading coefficient positive (over ZZ)."""
    if num.is_zero():
        return num, den.context().constant(1)
    g = num.gcd(den)
    if not g.is_one():
        num, den = num / g, den / g
    if den.leading_coefficient() < 0:
        num, den = -num, -den
    return num, den


def lcm(a, b):
    """The least common multiple of two ZZ polynomials (positive leading coefficient)."""
    product = a * b / a.gcd(b)
    return -product if product.leading_coefficient() < 0 else product


def cleared(value, ring: Ring) -> tuple:
    """A QQ polynomial as (numerator over ZZ ``ring``, integer denominator): value = numerator / denominator."""
    coefficients = value.to_dict()
    denominator = integer_lcm(1, *(int(c.q) for c in coefficients.values()))
    return ring.from_dict({m: int(c.p) * (denominator // int(c.q)) for m, c in coefficients.items()}), denominator
