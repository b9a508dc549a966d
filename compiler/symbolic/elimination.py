"""Exact sparse elimination: O S^-1 R for a square S, right-hand sides R and output rows O, over ZZ[s, ...].

The matrix is bordered, ``[[S, R], [O, 0]]``, and S is eliminated pivot by
pivot with Bareiss' fraction-free rule (each entry stays a minor of the
original matrix, so every division is exact), done lazily for sparsity: a
row the pivot column does not touch is only multiplied by the ratio of two
pivots, which Bareiss' identity lets it skip until it is touched, carrying
the level at which it was last updated. After the last pivot, border entry
(i, j) at level t holds ``-p_t (O S^-1 R)_ij``, where ``p_t`` is the t-th
leading pivot: each transfer function comes out with the smallest
denominator the elimination order gives it, before any gcd.

Pivots follow Markowitz's rule (the fewest products of other entries in the
pivot's row and column), ties going to the shortest polynomial, so the fill
is what the circuit's structure forces: a ladder stays tridiagonal and its
determinant follows the three-term recurrence. A polynomial growing past
``budget`` terms stops the elimination (`TooLarge`), for the nested form to
take over (``netc.compiler.symbolic.nested``).

References
----------
E. H. Bareiss, "Sylvester's identity and multistep integer-preserving
Gaussian elimination", Math. Comp. 22(103), 1968. H. M. Markowitz, "The
elimination form of the inverse and its application to linear programming",
Management Science 3(3), 1957.
"""

from __future__ import annotations

from collections.abc import Callable
from math import lcm

from .ring import Ring
from .stamps import SparseRows

__all__ = ["TooLarge", "Singular", "choose_pivot", "next_pivot", "clear_rows", "bareiss"]


class TooLarge(ArithmeticError):
    """A polynomial of the elimination grew past its term budget."""


class Singular(ArithmeticError):
    """S is singular: no nonzero pivot is left for the rows still to eliminate."""


def choose_pivot(rows: SparseRows, candidates, columns: dict[int, set[int]], size: int, weight: Callable):
    """The (row, column) of the next pivot among the ``candidates`` rows and the unknown columns (< ``size``).

    Markowitz's cost (entries in the row - 1) x (entries in the column - 1), then a
    diagonal entry before an off-diagonal one, then the smaller ``weight(entry)``,
    then the lower row and column (deterministic). ``weight`` None marks an entry
    known to be zero, which cannot be a pivot.
    """
    best, best_key = None, None
    for r in candidates:
        row = rows[r]
        others = len(row) - 1
        for c, value in row.items():
            if c >= size:
                continue
            w = weight(value)
            if w is None:
                continue
            key = (others * (len(columns[c]) - 1), r != c, w, r, c)
            if best_key is None or key < best_key:
                best, best_key = (r, c), key
    return best


def next_pivot(rows: SparseRows, active: set[int], front: set[int], columns, size: int, weight: Callable):
    """The next pivot, taken from the front (the active rows touched so far) while it has one.

    Keeping the eliminated part connected makes the elimination one front that
    sweeps the circuit: Bareiss' leading minors then grow with it, instead of
    multiplying the determinants of separate parts together, which every later
    entry would carry and divide out again.
    """
    pivot = choose_pivot(rows, front & active, columns, size, weight) if front else None
    if pivot is None:
        pivot = choose_pivot(rows, active, columns, size, weight)
    if pivot is None:
        raise Singular("no nonzero pivot is left")
    return pivot


def clear_rows(rows: SparseRows, ring: Ring) -> tuple[SparseRows, dict[int, int]]:
    """The rows over ZZ (each multiplied by the lcm of its coefficients' denominators), and each row's factor."""
    cleared, factors = {}, {}
    for i, row in rows.items():
        denominator = lcm(1, *(int(c.q) for value in row.values() for c in value.to_dict().values()))
        factors[i] = denominator
        cleared[i] = {j: ring(value * denominator) for j, value in row.items()}
    return cleared, factors


def _columns(rows: SparseRows) -> dict[int, set[int]]:
    columns: dict[int, set[int]] = {}
    for i, row in rows.items():
        for j in row:
            columns.setdefault(j, set()).add(i)
    return columns


def bareiss(rows: SparseRows, size: int, one, *, budget: int = 200_000) -> dict[tuple[int, int], tuple]:
    """(O S^-1 R)_ij as (numerator, denominator) for every nonzero border entry, by lazy Bareiss.

    Parameters
    ----------
    rows : the bordered matrix over ZZ[...]: rows 0..size-1 are S with R in the
        columns >= size, rows >= size are O (border entries must be zero)
    size : the order of S
    one : the ring's unit (the pivot before the first)
    budget : the most terms a polynomial may have before `TooLarge` is raised

    Raises
    ------
    Singular, TooLarge
    """
    rows = {i: dict(row) for i, row in rows.items()}
    for i in range(size):
        rows.setdefault(i, {})
    columns = _columns(rows)
    for c in range(size):
        columns.setdefault(c, set())
    level = dict.fromkeys(rows, 0)
    pivots = [one]
    active = set(range(size))
    front: set[int] = set()
    for step in range(1, size + 1):
        r, c = next_pivot(rows, active, front, columns, size, len)
        previous = pivots[-1]
        pivot_row = rows.pop(r)
        active.discard(r)
        if level[r] != step - 1:  # bring the stale pivot row to level step - 1
            below = pivots[level[r]]
            pivot_row = {j: v * previous / below for j, v in pivot_row.items()}
        pivot = pivot_row.pop(c)
        pivots.append(pivot)
        for j in pivot_row:
            columns[j].discard(r)
        touched = columns.pop(c)
        touched.discard(r)
        for i in touched:
            row = rows[i]
            below = pivots[level[i]]
            factor = row.pop(c)
            updated = {}
            for j in set(row) | set(pivot_row):
                value = row.get(j)
                value = pivot * value if value is not None else 0
                other = pivot_row.get(j)
                if other is not None:
                    value = value - factor * other
                if value:
                    value = value / below if below != one else value
                    if len(value) > budget:
                        raise TooLarge(f"an entry grew past {budget} terms")
                    updated[j] = value
                    columns.setdefault(j, set()).add(i)
                elif j in row:
                    columns[j].discard(i)
            rows[i] = updated
            level[i] = step
            front.add(i)
        front.discard(r)
    results = {}
    for i, row in rows.items():
        if i < size:
            continue
        for j, value in row.items():
            results[(i, j)] = (-value, pivots[level[i]])
    return results
