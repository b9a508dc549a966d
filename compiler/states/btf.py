"""Solve K X = R for sparse K and sparse R, keeping X sparse: block triangular back-substitution.

A maximum transversal puts a structural nonzero on every diagonal entry;
the strongly connected components of the resulting graph are the
irreducible diagonal blocks of K's block triangular form (Dulmage–Mendelsohn),
and X is computed level by level of the block dependency graph, each level
with one sparse product and one block-diagonal inverse (blocks of equal size
inverted together). The fill of X is exactly the coupling the circuit has: a
ladder's unknowns depend on a few neighbours each, so the work is linear in
its size.

Alongside X the same recursion carries a bound on what each entry is made
of (absolute values throughout): the sum of its terms' magnitudes. An entry
that exact arithmetic makes zero (a balanced bridge's, a sum of element
values that cancel) comes out as the rounding of those terms, a few eps of
its bound once the solve is refined; it is set to zero when it is below
``noise`` (64 eps) of its bound. The cleaning is for that rounding and
nothing else: a true entry many decades below its bound is no noise (a
junction's gmin of 1e-12 S beside a 1-ohm collector resistance leaves an
entry 5e-13 of its bound, exact to 1e-3 of itself), and any looser rule
would drop it.

A single unknown's pivot counts as singular only when it is zero: a
triangular solve is backward stable whatever the pivots' sizes, and the
entries of the systems solved here are element values or sums cleaned of
cancellation noise. A larger block counts as singular when its condition
number (in the 1-norm, from the inverse the solve needs anyway), after the
block's own rows and columns are equilibrated, exceeds ``1 / rtol``, unless
it stays below ``1 / noise`` and elimination that tracks cancellation meets
no pivot that is rounding (``netc.compiler.states.pivots``): conductances
twelve decades apart cancel exactly in the sum of two KCL rows, and such a
block is regular, its solve refined to working accuracy. So the decision
does not depend on the units the circuit is written in. K should still be
equilibrated (entries near 1), for the cleaning of the results.

References
----------
I. S. Duff, J. K. Reid, "An implementation of Tarjan's algorithm for the
block triangularization of a matrix", ACM TOMS 4(2), 1978.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components, maximum_bipartite_matching

from .pivots import regular_by_elimination
from .scaling import balance, pow2

__all__ = ["solve_block_triangular", "clean", "StructurallySingular"]


class StructurallySingular(ValueError):
    """K has no block triangular solve: it is (structurally or numerically) singular, or too coupled."""


def _levels(rows: np.ndarray, cols: np.ndarray, labels: np.ndarray, count: int, max_depth: int) -> np.ndarray:
    """Level of each block: 0 for blocks that depend on no other, else 1 + the deepest dependency
    (``rows``, ``cols``: the dependency graph's edges)."""
    src, dst = labels[rows], labels[cols]
    keep = src != dst
    src, dst = src[keep], dst[keep]
    level = np.zeros(count, dtype=np.int64)
    for _ in range(max_depth + 1):
        proposed = level.copy()
        np.maximum.at(proposed, src, level[dst] + 1)
        if np.array_equal(proposed, level):
            return level
        level = proposed
    raise StructurallySingular(f"the unknowns depend on each other in chains deeper than {max_depth}")


def _check_regular(regular: np.ndarray) -> None:
    """Raise unless every block is regular: a 1 x 1 block nonzero, a larger one with a finite condition
    number below 1 / rtol once equilibrated."""
    if not np.all(regular):
        raise StructurallySingular("a diagonal block is numerically singular")


def _norm1(blocks: np.ndarray) -> np.ndarray:
    """The 1-norm (largest column sum of magnitudes) of each of a stack of square blocks."""
    return np.abs(blocks).sum(axis=-2).max(axis=-1)


def _equilibrate_blocks(blocks: np.ndarray, *, passes: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings (powers of two) of each of a stack of square blocks, on its own entries.

    A block is singular or not whatever the scaling of the whole system, which equilibration
    fixes only up to a family of equally balanced scalings; its own rows and columns decide,
    balanced geometrically before their largest entries are brought to 1 (``scaling.balance``).
    """
    magnitude = np.abs(blocks)
    count, size = blocks.shape[:2]
    b, i, j = np.nonzero(magnitude)  # the stack as one block-diagonal matrix, balanced geometrically first
    rows, cols = (
        x.reshape(count, size) for x in balance(b * size + i, b * size + j, magnitude[b, i, j], (count * size,) * 2)
    )
    for _ in range(passes):
        rows *= pow2((magnitude * rows[:, :, None] * cols[:, None, :]).max(axis=2))
        cols *= pow2((magnitude * rows[:, :, None] * cols[:, None, :]).max(axis=1))
    return rows, cols


def _regular(scaled: np.ndarray, condition: np.ndarray, *, rtol: float, noise: float, max_checked: int = 200):
    """Which of a stack of equilibrated blocks are regular (see the module docstring): a condition number
    up to ``1 / rtol``, or up to ``1 / noise`` where elimination meets no pivot that is cancellation
    noise (``pivots.regular_by_elimination``; blocks of up to ``max_checked`` unknowns)."""
    regular = np.isfinite(condition) & (condition * rtol < 1)
    doubtful = np.flatnonzero(~regular & np.isfinite(condition) & (condition * noise < 1))
    if doubtful.size and scaled.shape[1] <= max_checked:
        regular[doubtful] = [regular_by_elimination(scaled[i], noise=noise) for i in doubtful]
    return regular


def _block_inverse(K, labels: np.ndarray, *, max_block: int, rtol: float, noise: float):
    """The inverse of K's block-diagonal part, where ``labels`` (sorted) names each row's block;
    sparse when K is sparse, else a dense array."""
    size = K.shape[0]
    new_block = labels[1:] != labels[:-1]
    if new_block.all():  # every block a single unknown (most levels): the inverse is diagonal
        diagonal = K.diagonal()
        _check_regular(diagonal != 0)
        return sp.diags_array(1.0 / diagonal, format="csr") if sp.issparse(K) else np.diag(1.0 / diagonal)
    starts = np.concatenate(([0], np.flatnonzero(new_block) + 1))
    sizes = np.diff(np.append(starts, size))
    if sizes.max() > max_block:
        raise StructurallySingular(f"{sizes.max()} unknowns are all coupled to each other")
    block_of = np.repeat(np.arange(starts.size), sizes)  # block number of each row
    offset = np.arange(size) - starts[block_of]
    if sp.issparse(K):
        coo = K.tocoo()
        rows, cols, vals = coo.row, coo.col, coo.data
    else:
        rows, cols = np.nonzero(K)
        vals = K[rows, cols]
    inside = block_of[rows] == block_of[cols]
    rows, cols, vals = rows[inside], cols[inside], vals[inside]
    out_rows, out_cols, out_vals = [], [], []
    for s in np.unique(sizes):
        members = np.flatnonzero(sizes == s)  # blocks of this size
        slot = np.full(starts.size, -1)
        slot[members] = np.arange(members.size)
        blocks = np.zeros((members.size, s, s))
        mine = slot[block_of[rows]] >= 0
        blocks[slot[block_of[rows[mine]]], offset[rows[mine]], offset[cols[mine]]] = vals[mine]
        if s == 1:
            _check_regular(blocks[:, 0, 0] != 0)
            inverse = 1.0 / blocks
        else:
            r, c = _equilibrate_blocks(blocks)
            scaled = blocks * r[:, :, None] * c[:, None, :]
            with np.errstate(all="ignore"):
                try:
                    inverse = np.linalg.inv(scaled)
                except np.linalg.LinAlgError:
                    raise StructurallySingular("a diagonal block is numerically singular") from None
                condition = _norm1(scaled) * _norm1(inverse)  # from the inverse at hand: no SVD of a large block
            _check_regular(_regular(scaled, condition, rtol=rtol, noise=noise))
            inverse = inverse * c[:, :, None] * r[:, None, :]  # B^-1 = diag(c) (diag(r) B diag(c))^-1 diag(r)
        first = starts[members][:, None, None]
        grid = np.arange(s)
        out_rows.append(np.broadcast_to(first + grid[None, :, None], inverse.shape).ravel())
        out_cols.append(np.broadcast_to(first + grid[None, None, :], inverse.shape).ravel())
        out_vals.append(inverse.ravel())
    triplets = (np.concatenate(out_vals), (np.concatenate(out_rows), np.concatenate(out_cols)))
    if sp.issparse(K):
        return sp.csr_array(triplets, shape=(size, size))
    inverse = np.zeros((size, size))
    inverse[triplets[1]] = triplets[0]
    return inverse


class _Rows:
    """The rows solved so far, stacked: filled in place for dense arrays, kept as parts and stacked
    on demand for sparse ones."""

    def __init__(self, dense: bool, shape: tuple[int, int], dtype):
        self.dense, self.count, self.columns = dense, 0, shape[1]
        self.rows = np.empty(shape, dtype) if dense else []

    def append(self, rows) -> None:
        if self.dense:
            self.rows[self.count : self.count + rows.shape[0]] = rows
        else:
            self.rows.append(rows)
        self.count += rows.shape[0]

    def stacked(self):
        if self.dense:
            return self.rows[: self.count]
        return sp.vstack(self.rows, format="csr") if self.rows else sp.csr_array((0, self.columns))


@dataclass(frozen=True, eq=False)
class _Levels:
    """K in block triangular form: its rows in level order, and for each level its coupling to the
    rows before it and the inverse of its diagonal blocks."""

    dense: bool
    order: np.ndarray  # the rows of K in level order
    columns: np.ndarray  # the unknown each of those rows solves for
    spans: list[tuple[int, int]]
    couplings: list
    inverses: list

    def solve(self, R, *, noise: float, cleaned: bool = True):
        """X and its bound for the right-hand sides R, level by level (entries below ``noise`` of
        their bound set to zero at each level when ``cleaned``)."""
        n = self.order.size
        Ro = np.asarray(R)[self.order] if self.dense else sp.csr_array(R)[self.order]
        solved, bounds = _Rows(self.dense, Ro.shape, Ro.dtype), _Rows(self.dense, Ro.shape, float)
        for (start, stop), coupling, inverse in zip(self.spans, self.couplings, self.inverses):
            rhs, rhs_bound = Ro[start:stop], abs(Ro[start:stop])
            if start:
                rhs = rhs - coupling @ solved.stacked()
                rhs_bound = rhs_bound + abs(coupling) @ bounds.stacked()
            value, bound = _product(inverse, rhs), _product(abs(inverse), rhs_bound)
            solved.append(clean(value, bound, noise) if cleaned else value)
            bounds.append(bound)
        solved_in = np.empty(n, dtype=np.int64)
        solved_in[self.columns] = np.arange(n)  # unknown j is solved in row solved_in[j] of the level order
        Xo, Bo = solved.stacked(), bounds.stacked()
        if self.dense:
            return Xo[solved_in], Bo[solved_in]
        return sp.csr_array(Xo[solved_in]), sp.csr_array(Bo[solved_in])


def _product(inverse, rhs, *, dense_above: float = 0.1):
    """inverse @ rhs; a sparse inverse that is mostly full (a large coupled block) is applied as
    dense arrays, where BLAS is a hundred times faster than a sparse product."""
    if not sp.issparse(inverse) or inverse.nnz <= dense_above * inverse.shape[0] * inverse.shape[1]:
        return inverse @ rhs
    return sp.csr_array(inverse.toarray() @ (rhs.toarray() if sp.issparse(rhs) else rhs))


def _factor(K, *, max_depth: int, max_block: int, rtol: float, noise: float) -> _Levels:
    """The block triangular form of K (see ``solve_block_triangular``)."""
    dense = not sp.issparse(K)
    n = K.shape[0]
    if dense:
        rows, cols = np.nonzero(K)
    else:
        K = sp.csr_array(K)
        rows, cols = np.repeat(np.arange(n), np.diff(K.indptr)), K.indices
    indptr, ones = np.searchsorted(rows, np.arange(n + 1)), np.ones(rows.size)  # the rows come sorted

    def pattern(columns):
        return sp.csr_array((ones, columns, indptr), shape=K.shape)

    match = maximum_bipartite_matching(pattern(cols), perm_type="column")
    if np.any(match < 0):
        raise StructurallySingular("the equations have no perfect transversal")
    unknown = np.empty(n, dtype=np.int64)
    unknown[match] = np.arange(n)
    cols = unknown[cols]  # column i is unknown match[i]; entry (i, i) is a structural nonzero
    count, labels = connected_components(pattern(cols), directed=True, connection="strong")
    level = _levels(rows, cols, labels, count, max_depth)[labels]
    order = np.lexsort((labels, level))  # rows grouped by level, then by block
    columns = match[order]
    Ko = K[np.ix_(order, columns)] if dense else sp.csr_array(K[order][:, columns])
    lo, lab = level[order], labels[order]
    starts = np.concatenate(([0], np.flatnonzero(lo[1:] != lo[:-1]) + 1))
    spans = list(zip(starts.tolist(), np.append(starts[1:], n).tolist()))
    couplings = [Ko[start:stop, :start] if start else None for start, stop in spans]
    inverses = [
        _block_inverse(Ko[start:stop, start:stop], lab[start:stop], max_block=max_block, rtol=rtol, noise=noise)
        for start, stop in spans
    ]
    return _Levels(dense, order, columns, spans, couplings, inverses)


def _two_sum(a, b):
    """a + b as a rounded sum and its exact error (Knuth)."""
    total = a + b
    virtual = total - a
    return total, (a - (total - virtual)) + (b - virtual)


def _split(a):
    """a as a high part of 26 significant bits and the low rest (Dekker)."""
    scaled = a * 134217729.0  # 2^27 + 1
    high = scaled - (scaled - a)
    return high, a - high


def _two_product(a, b):
    """a * b as a rounded product and its exact error (Dekker, without a fused multiply-add)."""
    product = a * b
    (a1, a2), (b1, b2) = _split(a), _split(b)
    return product, a2 * b2 - (((product - a1 * b1) - a2 * b1) - a1 * b2)


def _residual_twice_precise(K: np.ndarray, X: np.ndarray, R: np.ndarray) -> np.ndarray:
    """R - K X for dense real arrays, as accurate as if computed in twice the working precision
    (Ogita, Rump and Oishi's Dot2), rounded to doubles.

    An extended-precision residual is no more accurate than 2^-64 of |K| |X|: where a solution
    entry is eight decades below the others in its rows (a small coil's flux beside a large
    coil's), that floor stalls the refinement at 1e-13 of the entry. The products are taken one
    nonzero of each row at a time, so the work is that of a sparse product.
    """
    rows, cols = np.nonzero(K)
    rank = np.arange(rows.size) - np.searchsorted(rows, rows)  # the position of each nonzero in its row
    value, error = np.array(R, dtype=float), np.zeros(R.shape)
    for t in range(int(rank.max(initial=-1)) + 1):
        i, j = rows[rank == t], cols[rank == t]
        product, product_error = _two_product(-K[i, j][:, None], X[j])
        value[i], sum_error = _two_sum(value[i], product)
        error[i] += sum_error + product_error
    return value + error


def _residual(K, X, R):
    """R - K X in extended precision (np.longdouble: 64 significant bits on x86), rounded to doubles;
    dense real arrays in twice the working precision (``_residual_twice_precise``)."""
    wide = np.longdouble
    if not sp.issparse(K) and all(np.isrealobj(m) for m in (K, X, R)):
        with np.errstate(over="ignore", invalid="ignore"):
            residual = _residual_twice_precise(np.asarray(K, float), np.asarray(X, float), np.asarray(R, float))
        if np.all(np.isfinite(residual)):
            return residual
    if sp.issparse(K):
        residual = sp.csr_array(R).astype(wide) - sp.csr_array(K).astype(wide) @ sp.csr_array(X).astype(wide)
        return sp.csr_array(residual).astype(float)
    return (np.asarray(R, dtype=wide) - np.asarray(K, dtype=wide) @ np.asarray(X, dtype=wide)).astype(float)


def _within(delta, bound):
    """``delta`` where ``bound`` has an entry, zero elsewhere (a structural zero of X stays one)."""
    if sp.issparse(delta):
        return sp.csr_array(delta.multiply(sp.csr_array(bound) != 0))
    return np.where(np.asarray(bound) != 0, delta, 0.0)


def solve_block_triangular(
    K,
    R,
    *,
    max_depth: int = 500,
    max_block: int = 4000,
    rtol: float = 1e-12,
    noise: float = 2.0**-46,
    refinements: int = 3,
) -> tuple[sp.csr_array, sp.csr_array]:
    """X with K X = R, and the bound on each entry's magnitude; entries below
    ``noise`` of their bound are rounding and set to zero (``clean``), and a
    block whose condition number exceeds ``1 / rtol`` is singular unless elimination
    shows it regular (see the module docstring). Sparse K
    and R give sparse results; dense arrays (small systems, where scipy.sparse
    costs more than it saves) give dense ones, by the same algorithm.

    The back-substitution is backward stable, but K can be worse conditioned than
    X is sensitive to the circuit (coupled coils of very different sizes): X is
    then accurate only to K's condition. Up to ``refinements`` steps of iterative
    refinement, each with the residual computed in extended precision (np.longdouble;
    where that is no wider than a double, the steps still help the backward error),
    bring X to working accuracy; they stop as soon as a correction is below the
    rounding of its bound.

    Raises
    ------
    StructurallySingular
        When K has no perfect transversal or a singular diagonal block, when the
        dependency chain is deeper than ``max_depth`` or a block larger than
        ``max_block`` (the answer would be dense: use the descriptor instead).
    """
    levels = _factor(K, max_depth=max_depth, max_block=max_block, rtol=rtol, noise=noise)
    X, bound = levels.solve(R, noise=noise)
    eps = np.finfo(float).eps
    for _ in range(refinements):
        delta, _ = levels.solve(_residual(K, X, R), noise=noise, cleaned=False)
        delta = _within(delta, bound)
        X = X + delta
        change = abs(delta) - eps * bound
        if (change.max(initial=0.0) if not sp.issparse(change) else change.data.max(initial=0.0)) <= 0:
            break
    return clean(X, bound, noise), bound


def clean(value, bound, rtol: float = 2.0**-46):
    """``value`` without the entries that are below ``rtol`` times their bound (dense or sparse).

    The default, 64 eps, is the rounding of a sum that ``bound`` bounds term by term (see the
    module docstring): an entry above it is the circuit's, however small next to its terms.
    """
    if not sp.issparse(value):
        value = np.array(value, dtype=float)
        value[np.abs(value) <= rtol * np.asarray(bound)] = 0.0
        return value
    value = sp.csr_array(value)
    keep = (abs(value) - rtol * sp.csr_array(bound)) > 0  # one merge of the two patterns: linear in their entries
    cleaned = sp.csr_array(value.multiply(keep))
    cleaned.eliminate_zeros()
    return cleaned
