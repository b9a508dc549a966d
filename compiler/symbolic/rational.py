"""A transfer function's numerator and denominator, from the ring of the elimination to what a student reads.

The elimination gives N/D over ZZ[s, g, l, ...] (g = 1/R, l = sqrt(L)).
Here the common factors are cancelled (polynomial gcd), each conductance
becomes its resistance by reversing degrees (multiplying N and D by
R^deg), the terms are collected by powers of s, and both polynomials are
divided by the denominator's lowest coefficient (its constant term when it
has one, the time-constant form ``1/(C R s + 1)``). A lowest coefficient of
one term divides every coefficient term by term; one of several terms
makes each coefficient a reduced quotient, unless the polynomials are too
large for that to read better (then N/D stays as it is).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from .polynomials import Terms, Variables
from .ring import Ring, cancel, degree, integer_ring
from .symbols import SymbolTable

__all__ = ["Quotient", "Coefficients", "to_coefficients"]

#: N and D with more terms than this are not normalized by a lowest coefficient of several terms
NORMALIZE_LIMIT = 400


@dataclass(frozen=True, eq=False)
class Quotient:
    """A coefficient A / B with A and B coprime sums of terms."""

    top: Terms
    bottom: Terms

    def __bool__(self) -> bool:
        return bool(self.top)

    def __len__(self) -> int:
        return len(self.top) + len(self.bottom)

    def text(self) -> str:
        top, bottom = self.top.text(), self.bottom.text()
        if len(self.top) > 1:
            top = f"({top})"
        return f"{top}/({bottom})"

    def evaluate(self, values):
        return self.top.evaluate(values) / self.bottom.evaluate(values)

    @property
    def expr(self):
        return self.top.expr / self.bottom.expr

    def monomial(self):
        return None


@dataclass(frozen=True, eq=False)
class Coefficients:
    """N and D as coefficients in ascending powers of s (``num[k]`` multiplies s**k), and their variables."""

    num: tuple
    den: tuple
    variables: Variables


def _final_ring(table: SymbolTable) -> tuple[Ring, Variables, list[int]]:
    """The ring of the coefficients (the generators but s, conductances as resistances) and their meanings."""
    count = len(table.meanings) - 1
    meanings = tuple(table.conductances.get(k, table.meanings[k]) for k in range(1, count + 1))
    reversed_ = [k - 1 for k in table.conductances]
    return integer_ring(count), Variables(meanings), reversed_


def _by_power(poly, degrees: dict[int, int]) -> dict[int, dict[tuple[int, ...], int]]:
    """s-power -> its coefficient's terms (exponents -> integer), conductance exponents e turned into degrees[k] - e."""
    grouped: dict[int, dict] = {}
    if poly.is_zero():
        return grouped
    width = poly.context().nvars()
    flat = itertools.chain.from_iterable(poly.monoms())
    monomials = np.fromiter(flat, dtype=np.int64, count=len(poly) * width).reshape(len(poly), width)
    rest = monomials[:, 1:]
    for k, d in degrees.items():
        rest[:, k] = d - rest[:, k]
    for power, exponents, coefficient in zip(monomials[:, 0].tolist(), map(tuple, rest.tolist()), poly.coeffs()):
        grouped.setdefault(power, {})[exponents] = int(coefficient)
    return grouped


def _terms(poly, variables: Variables) -> Terms:
    return Terms(variables, {tuple(int(e) for e in m): int(c) for m, c in poly.terms()})


def to_coefficients(num, den, table: SymbolTable) -> Coefficients:
    """N/D over the elimination's ring (ZZ[s, ...], D nonzero) as normalized coefficients in powers of s."""
    num, den = cancel(num, den)
    ring, variables, reversed_ = _final_ring(table)
    degrees = {k: max(degree(num, k + 1), degree(den, k + 1), 0) for k in reversed_}
    top, bottom = _by_power(num, degrees), _by_power(den, degrees)
    lowest_terms = bottom[min(bottom)]
    size = sum(len(p) for p in top.values()) + sum(len(p) for p in bottom.values())
    single = len(lowest_terms) == 1
    lowest = ring.from_dict(lowest_terms) if not single and size <= NORMALIZE_LIMIT else None

    def normalized(parts: dict[int, dict]) -> tuple:
        degree = max(parts, default=-1)
        out = []
        for k in range(degree + 1):
            p = parts.get(k, {})
            if not p:
                out.append(Terms(variables, {}))
            elif single:
                ((monomial, coefficient),) = lowest_terms.items()
                out.append(Terms(variables, p).divided(monomial, coefficient))
            elif lowest is not None:
                a, b = cancel(ring.from_dict(p), lowest)
                out.append(_terms(a, variables) if b.is_one() else Quotient(_terms(a, variables), _terms(b, variables)))
            else:
                out.append(Terms(variables, p))
        return tuple(out)

    return Coefficients(normalized(top), normalized(bottom), variables)
