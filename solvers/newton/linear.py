"""The linear solve of each Newton iteration: compiled dense elimination for a small system, SuperLU for a large one.

Up to `netc.compiler.nonlinear.pattern.DENSE_SIZE` unknowns a dense solve
is fastest and needs no sparse machinery, and a Newton run does thousands
of them, so its fixed costs count: one compiled call scatters the pattern's
data into a matrix kept between solves, checks it is finite and solves by
Gaussian elimination with threshold pivoting, ngspice's rule: a column's
pivot is its own diagonal entry (the original row of its unknown, where
that row is not yet a pivot) while that entry is at least PIVREL (1e-3)
times the largest of the column, else the first entry of largest
magnitude, skipping the zero multipliers a circuit's sparse rows give.
Partial pivoting (LAPACK's choice) is not used: a chain of gain stages
gives a bidiagonal Jacobian whose subdiagonal (each stage's gain) exceeds
its diagonal, and partial pivoting, taking every subdiagonal, multiplies the
last pivot by the inverse of the whole chain's gain (3.8 ** -50 on a
50-stage CMOS chain at a GMIN step of 1e-4 S): it rounds to zero and the
matrix is taken for singular, where the diagonal pivots are the diagonal
itself and forward substitution solves it to rounding. The threshold rule
has its own weakness, which ngspice's Markowitz ordering hides: the same
gain stages closed into a ring keep every diagonal pivot, and the column
that closes the loop fills with the product of the gains (3.8 ** 50 on 50
stages, a matrix of condition 1.7 solved to a residual of 6e9). So the
solve watches the factors' growth, max |U| over max |A| (the multipliers
stay within 1 / PIVREL), and where it passes 1e4 eliminates again with
partial pivoting, whose growth is the textbook's. On circuit
matrices of up to DENSE_SIZE unknowns that takes half to a third of
``dgesv``'s time, calls included. Beyond, SuperLU factors the
matrix in the minimum-degree order of A + A^T (MNA matrices are nearly
symmetric in structure), computed from the pattern alone at a small
fraction of the factorization's cost, and pivots on the diagonal unless an
entry of its column is a thousand times larger: ngspice's PIVREL of 1e-3.
SuperLU's default (partial pivoting) leaves the diagonal for the largest
entry and, on the matrices of a circuit with junctions far off, fills the
factors thirtyfold. A matrix that is singular, or whose solution is not
finite, raises `Singular`.

The order depends on the pattern alone, so it is found once, at the first
factorization; every later matrix is gathered straight into that order
(rows and columns permuted alike, so its diagonal stays the diagonal) and
factored in it, which gives the same factors as ordering it afresh.
Supernodes are not relaxed (``relax=1``, ``panel_size=1``): a circuit's
factors are too sparse for dense blocks to pay, and SuperLU's default
padding made each factorization several times slower.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices.compiled import kernel
from netc.compiler.nonlinear.pattern import Pattern

from .refactor import Refactor, factor_solve

__all__ = ["LinearSolver", "Singular", "dense_solve", "SOLVED", "PROBLEMS"]

_PIVREL = 1e-3  # ngspice's relative pivot threshold
#: the growth max |U| / max |A| of the threshold-pivoted factors beyond which the dense solve pivots partially
_GROWTH = 1e4
_SPARSE = {"diag_pivot_thresh": _PIVREL, "relax": 1, "panel_size": 1}  # SuperLU's options for circuit matrices
SOLVED, _NOT_FINITE, _SINGULAR, _NO_SOLUTION = 0, 1, 2, 3  # the dense solve's outcomes
#: the message of each dense outcome but `SOLVED`
PROBLEMS = {
    _NOT_FINITE: "the Newton matrix is not finite",
    _SINGULAR: "the Newton matrix is singular",
    _NO_SOLUTION: "the Newton solution is not finite",
}


class Singular(ArithmeticError):
    """The Newton matrix is singular (or gave no finite solution)."""


class LinearSolver:
    """Solves ``A x = b`` for matrices given as data on one `Pattern`."""

    def __init__(self, pattern: Pattern, *, fixed_order: bool = False):
        self.pattern = pattern
        self._order: _Order | None = None
        n = pattern.size if pattern.dense else 0
        self.places = pattern.rows * n + pattern.cols  # row-major positions of the slots in the dense matrix
        self.scratch = np.zeros(n * n)  # the dense matrix `dense_solve` writes and factors in place
        # a dense pattern's fixed pivot order: None until the first matrix, False where dense elimination is cheaper
        self._fixed: Refactor | bool | None = None if fixed_order and pattern.dense else False
        #: a sparse pattern's fixed pivot order where the compiled Newton iteration found one (it sets it)
        self.sparse_order: Refactor | None = None

    def fixed_order(self, data: np.ndarray) -> Refactor | None:
        """The fixed pivot order a dense pattern's matrices are refactored in, or None to eliminate them dense.

        With ``fixed_order``, the order SuperLU finds for the first matrix
        (``data``, `Refactor.ordered`) where a refactorization in it costs
        less than dense elimination (`Refactor.beats_dense`: a banded chain
        of stages, not a matrix that fills in); found once, kept for every
        later matrix. A transient's Newton matrices, thousands on one
        pattern, are solved so, and the operating point's, by the compiled
        iterations and the Python ones alike (`netc.solvers.ntran`,
        `netc.solvers.newton`).
        """
        if self._fixed is None:
            order = Refactor.ordered(self.pattern, data)
            self._fixed = order if order is not None and order.beats_dense() else False
        return self._fixed or None

    @property
    def fixes_order(self) -> bool:
        """Whether a dense pattern's matrices may be refactored in a `fixed_order` (not yet refused)."""
        return self._fixed is not False

    def solve(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """The solution of the matrix with ``data`` on the pattern times x = ``rhs``.

        A dense pattern's matrix is factored in its `fixed_order` where it
        has one, and by dense elimination where that order cannot pivot it
        (or without one), as `netc.solvers.ntran.kernels.newton` solves.
        """
        if self.pattern.dense:
            order = self.fixed_order(data) if self._fixed is not False else None
            if order is not None:
                x, solved = factor_solve(order.arrays, data, rhs)
                if solved:
                    return x
            x, outcome = dense_solve(self.scratch, self.places, data, rhs)
            if outcome != SOLVED:
                raise Singular(PROBLEMS[outcome])
            return x
        if not np.all(np.isfinite(data)) or not np.all(np.isfinite(rhs)):
            raise Singular(PROBLEMS[_NOT_FINITE])
        try:
            x = self._sparse(data, rhs)
        except RuntimeError:
            raise Singular(PROBLEMS[_SINGULAR]) from None
        if not np.all(np.isfinite(x)):
            raise Singular(PROBLEMS[_NO_SOLUTION])
        return x

    def solve_in_order(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """`solve`, refactored in `sparse_order` where there is one and it pivots the matrix: the operating
        point's polish, whose few matrices SuperLU would order afresh at several times the cost."""
        if self.sparse_order is not None:
            x, solved = factor_solve(self.sparse_order.arrays, data, rhs)
            if solved:
                return x
        return self.solve(data, rhs)

    def _sparse(self, data: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        import scipy.sparse.linalg as spla

        if self._order is None:
            factors = spla.splu(self.pattern.matrix(data), permc_spec="MMD_AT_PLUS_A", **_SPARSE)
            self._order = _Order(self.pattern, factors.perm_c)
            return factors.solve(rhs)
        order = self._order
        factors = spla.splu(order.matrix(data), permc_spec="NATURAL", **_SPARSE)
        x = np.empty_like(rhs)
        x[order.inverse] = factors.solve(rhs[order.inverse])
        return x


class _Order:
    """A pattern renumbered by a fill-reducing order: where each slot's entry goes in the permuted CSC matrix."""

    def __init__(self, pattern: Pattern, perm: np.ndarray):
        import scipy.sparse as sp

        n = pattern.size
        rows, cols = perm[pattern.rows], perm[pattern.cols]  # unknown k becomes number perm[k]
        self.gather = np.argsort(cols * n + rows, kind="stable")
        self.indices = rows[self.gather].astype(np.int32)
        self.indptr = np.searchsorted(cols[self.gather], np.arange(n + 1)).astype(np.int32)
        self.inverse = np.argsort(perm)  # the unknown of each new number
        self._csc = sp.csc_matrix
        self.size = n

    def matrix(self, data: np.ndarray):
        """The permuted matrix P A P^T of the pattern's ``data``."""
        return self._csc((data[self.gather], self.indices, self.indptr), shape=(self.size, self.size))


@kernel
def dense_solve(matrix, places, data, rhs):
    """x with A x = ``rhs``, A the n x n matrix holding ``data`` at the row-major ``places`` (written into
    the scratch ``matrix``), by Gaussian elimination with ngspice's threshold pivoting, or partial pivoting
    where that lets the factors grow (the module docstring); and the outcome (`SOLVED`...)."""
    n = rhs.shape[0]
    x = rhs.copy()
    for i in range(n):
        if not np.isfinite(x[i]):
            return x, _NOT_FINITE
    for slot in range(places.shape[0]):
        if not np.isfinite(data[slot]):
            return x, _NOT_FINITE
    a = matrix.reshape(n, n)
    _scatter(matrix, places, data)
    growth = _eliminate(a, x, True)
    if growth > _GROWTH:
        _scatter(matrix, places, data)
        x[:] = rhs
        growth = _eliminate(a, x, False)
    if growth < 0.0:
        return x, _SINGULAR
    for k in range(n - 1, -1, -1):
        total = x[k]
        for j in range(k + 1, n):
            total -= a[k, j] * x[j]
        x[k] = total / a[k, k]
    for i in range(n):
        if not np.isfinite(x[i]):
            return x, _NO_SOLUTION
    return x, SOLVED


@kernel
def _scatter(matrix, places, data):
    """The matrix of the pattern's ``data`` at the row-major ``places`` of the zeroed scratch ``matrix``."""
    matrix[:] = 0.0
    for slot in range(places.shape[0]):
        matrix[places[slot]] = data[slot]


@kernel
def _eliminate(a, x, threshold):
    """Reduce ``a`` in place to U (its upper triangle) and ``x`` to L^-1 x, pivoting by ngspice's
    threshold rule (``threshold``) or partially; the growth max |U| / max |A|, or -1 for a column
    found zero (the matrix is singular)."""
    n = x.shape[0]
    scale = 0.0
    for i in range(n):
        for j in range(n):
            scale = max(scale, abs(a[i, j]))
    origin = np.arange(n)  # the original row now at each place
    place = np.arange(n)  # the place of each original row
    largest_u = 0.0
    for k in range(n):
        pivot, largest = k, abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > largest:
                pivot, largest = i, abs(a[i, k])
        if largest == 0.0:
            return -1.0
        own = place[k]  # the original diagonal, kept while within PIVREL of the column's largest
        if threshold and own >= k and abs(a[own, k]) >= _PIVREL * largest:
            pivot = own
        if pivot != k:
            for j in range(k, n):
                a[k, j], a[pivot, j] = a[pivot, j], a[k, j]
            x[k], x[pivot] = x[pivot], x[k]
            origin[k], origin[pivot] = origin[pivot], origin[k]
            place[origin[k]], place[origin[pivot]] = k, pivot
        for j in range(k, n):
            largest_u = max(largest_u, abs(a[k, j]))
        for i in range(k + 1, n):
            if a[i, k] == 0.0:  # no multiplier to make (a circuit's rows are sparse): skip its division too
                continue
            factor = a[i, k] / a[k, k]
            if factor != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= factor * a[k, j]
                x[i] -= factor * x[k]
    return largest_u / scale if scale > 0.0 else 0.0
