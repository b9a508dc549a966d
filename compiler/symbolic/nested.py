"""The nested form: O S^-1 R by Gaussian elimination on unexpanded SymPy expressions.

Where the expanded polynomials would explode (an all-symbolic 20-section RC
ladder's determinant has about 1.7e8 terms), the same elimination is done in
the field of fractions without expanding anything: each Schur update
``a_ij - a_ic a_rj / p`` is a new node over the old ones, so a ladder's
answer comes out as its continued fraction, linear in the circuit's size
to build. Which entries are zero cannot be read from an unexpanded
expression, so every entry carries a shadow: its value at a random point of
the symbols, modulo a large prime. A nonzero shadow proves the entry
nonzero, so pivots are always safe; an entry whose shadow vanishes at two
independent points is taken as zero (a wrong guess has a chance of about
1e-30, and the self-check of every result would still catch it).
"""

from __future__ import annotations

import random

import sympy

from .elimination import Singular, next_pivot
from .stamps import SparseRows
from .symbols import poly_expression

__all__ = ["PRIME", "shadow_point", "shadow", "nested_solve"]

#: the Mersenne prime 2^61 - 1: shadows are integers modulo it
PRIME = 2**61 - 1


def shadow_point(generators, seed: int) -> dict:
    """A random point (generator -> residue modulo PRIME), reproducible from ``seed``."""
    chooser = random.Random(seed)
    return {g: chooser.randrange(2, PRIME - 1) for g in generators}


def shadow(poly, point: list[int]) -> int:
    """The value modulo PRIME of a polynomial over QQ at ``point`` (one residue per ring generator)."""
    total = 0
    for monomial, coefficient in poly.terms():
        term = int(coefficient.numerator) * pow(int(coefficient.denominator), -1, PRIME)
        for x, e in zip(point, monomial):
            if e:
                term = term * pow(x, e, PRIME) % PRIME
        total = (total + term) % PRIME
    return total


def _weight(entry):
    return None if not any(entry[1]) else 0


def nested_solve(rows: SparseRows, size: int, table, *, seed: int = 20) -> dict[tuple[int, int], sympy.Expr]:
    """(O S^-1 R)_ij as unexpanded SymPy expressions in the element symbols (see `bareiss` for the layout).

    ``rows`` hold polynomials over the QQ ring of ``table``; each becomes an
    expression in the element symbols (a conductance generator as 1/R).

    Raises
    ------
    Singular
        When no pivot with a nonzero shadow is left.
    """
    generators = range(len(table.meanings))
    points = [[shadow_point(generators, seed + k)[g] for g in generators] for k in range(2)]
    entries: SparseRows = {}
    for i, row in rows.items():
        entries[i] = {
            j: (poly_expression(value, table), tuple(shadow(value, p) for p in points)) for j, value in row.items()
        }
    for i in range(size):
        entries.setdefault(i, {})
    columns: dict[int, set[int]] = {}
    for i, row in entries.items():
        for j in row:
            columns.setdefault(j, set()).add(i)
    for c in range(size):
        columns.setdefault(c, set())
    active, front = set(range(size)), set()
    for _ in range(size):
        r, c = next_pivot(entries, active, front, columns, size, _weight)
        pivot_row = entries.pop(r)
        active.discard(r)
        pivot, pivot_shadow = pivot_row.pop(c)
        if not all(pivot_shadow):
            raise Singular("a pivot vanishes at a random point")
        inverse = [pow(x, -1, PRIME) for x in pivot_shadow]
        for j in pivot_row:
            columns[j].discard(r)
        touched = columns.pop(c)
        touched.discard(r)
        for i in touched:
            row = entries[i]
            factor, factor_shadow = row.pop(c)
            ratio = factor / pivot
            ratio_shadow = [f * v % PRIME for f, v in zip(factor_shadow, inverse)]
            for j, (other, other_shadow) in pivot_row.items():
                value, value_shadow = row.get(j, (sympy.S.Zero, (0,) * len(points)))
                updated = tuple((v - q * o) % PRIME for v, q, o in zip(value_shadow, ratio_shadow, other_shadow))
                if any(updated):
                    row[j] = (value - ratio * other, updated)
                    columns.setdefault(j, set()).add(i)
                elif j in row:
                    del row[j]
                    columns[j].discard(i)
            front.add(i)
        front.discard(r)
    return {(i, j): -value for i, row in entries.items() if i >= size for j, (value, _) in row.items()}
