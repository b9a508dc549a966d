"""Small-signal AC analysis: (jwE - A) X = B U and Y = (C + jwF) X + D U at each frequency.

U superposes every source's AC phasor (magnitude, phase in degrees), as
SPICE does. The work is arranged so that each frequency costs little:

1. the purely algebraic unknowns are eliminated once, exactly
   (``netc.solvers.condense``);
2. only the unknowns connected to the outputs are kept, ordered
   breadth-first toward the outputs so the matrix is banded and the
   outputs come last (``netc.solvers.ordering``);
3. small systems are solved densely, all frequencies in one batched call;
   narrow bands by elimination vectorized over all frequencies that stops
   at the outputs (``netc.solvers.frontal``; a chain toward one output, segment
   by segment: ``netc.solvers.chain``); wide sparse systems at many
   frequencies by a projection sweep on a few factorizations, every point's
   error checked (``netc.solvers.projection_sweep``), where a factorization
   costs enough more than a solve for it to pay (``_sweep_pays``); the others,
   when their factorizations add up to enough work, by a LU of every point on
   the fill pattern found once, compiled and vectorized over the frequencies,
   every point checked (``netc.solvers.pattern_lu``, ``_patterned``); anything else, the
   points that sweep or that check leaves, and any frequency where an unpivoted
   elimination lost accuracy, by a pivoting banded or sparse LU per
   frequency (the sparse ones on as many threads as there are cores, up to
   four).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack

from .chain import last_unknown, segments_for
from .condense import Reduced, condense
from .factor import NARROW, sparse_lu
from .frontal import eliminate
from .ordering import Ordered, lapack_band, narrowest, permuted, toward
from .projection_sweep import projected_sweep
from .singular import singular_error, undetermined
from .threads import one_blas_thread, threaded_map

__all__ = ["ac"]

#: systems up to this size are solved densely
_DENSE = 80
#: the widest window the vectorized elimination takes
_FRONTAL = 8
#: complex entries of one batch of dense matrices
_BATCH = 4_000_000
#: wide sparse systems at this many frequencies or more take the projection sweep
_SWEEP_POINTS = 12
#: and of this many unknowns or more (smaller ones factor faster than a large basis projects)
_SWEEP_SIZE = 2000
#: and whose factorization costs at least this many of its solves (multiply-adds of the fill pattern)
_SWEEP_FACTOR_COST = 11.0
#: the multiply-adds of all points' factorizations from which `_patterned` takes them: its compiled passes
#: cost about 3 ns a multiply-add, SuperLU 25 to 50 (network 5000: 1.9 M a point; load 10), and numba's
#: import and first kernel call about 0.55 s of CPU (that path alone loads numba), saved past some 2e7
_PATTERN_WORK = 3e7
#: the largest error of an unrefined solution's output, relative to it, at which `_patterned` keeps the point
_REFINED = 1e-8
#: and the rounding of the output map it is floored at, in units of |C| |x| + |s F| |x|
_ROUNDING = 64 * np.finfo(float).eps
#: the sweep factors at most one point in this many before the rest are factored each
_SHIFT_SHARE = 4
#: and at most this many in all (past them the basis grows too large to pay)
_MAX_SHIFTS = 48


def ac(desc, freqs) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The AC response of every output of a descriptor at ``freqs``.

    Parameters
    ----------
    desc : compiler.Descriptor
    freqs : frequencies [Hz], e.g. from :func:`solvers.sweep_frequencies`

    Returns
    -------
    freqs : ndarray
        The frequencies [Hz] (a float copy of the argument, 1-D).
    responses : dict
        Output signal -> complex ndarray over ``freqs`` (V or A per unit of
        the sources' AC phasors).

    Raises
    ------
    CircuitError
        When the equations are singular at some frequency; it names the
        unknowns left undetermined.

    Examples
    --------
    >>> import netc
    >>> from netc.compiler import build_descriptor
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> f, y = ac(build_descriptor(ckt, outputs=["v(2)"]), [1000 / (2 * 3.141592653589793)])
    >>> print(f"{abs(y['v(2)'][0]):.6f}")
    0.707107
    """
    freqs = np.atleast_1d(np.asarray(freqs, dtype=float)).ravel()
    s = 2j * np.pi * freqs
    U = desc.ac_inputs()
    reduced = condense(desc)
    direct = reduced.D @ U if U.size else np.zeros(len(desc.outputs), dtype=complex)
    Y = np.repeat(np.asarray(direct, dtype=complex)[:, None], freqs.size, axis=1)
    targets = np.unique(np.concatenate([sp.csr_array(reduced.C).indices, sp.csr_array(reduced.F).indices]))
    if targets.size and freqs.size:
        order = toward(targets, reduced.E, reduced.A)
        if targets.size > _FRONTAL:  # every unknown is solved for (`_response`): only the band matters
            order = narrowest(order, reduced.E, reduced.A)
        rhs = (reduced.B @ U)[order] if U.size else np.zeros(order.size, dtype=complex)
        with one_blas_thread():
            Y += _response(reduced, order, rhs.astype(complex), s, targets.size)
    return freqs, {name: Y[i].copy() for i, name in enumerate(desc.outputs)}


def _response(reduced: Reduced, order: np.ndarray, rhs: np.ndarray, s: np.ndarray, wanted: int) -> np.ndarray:
    """(C + sF) X over the unknowns in ``order`` (outputs last), one column per frequency."""
    C = sp.csr_array(reduced.C)[:, order]
    F = sp.csr_array(reduced.F)[:, order]
    n = order.size
    pencil = permuted(order, reduced.E, reduced.A)
    if n <= _DENSE:
        X = _dense(reduced, order, pencil, rhs, s)
        return C @ X + (F @ X) * s
    width = max(pencil.half + 1, wanted)
    if width > _FRONTAL:
        if pencil.half > NARROW and s.size >= _SWEEP_POINTS and n >= _SWEEP_SIZE:
            fill = _fill_order(pencil.E, pencil.A)
            factor = _factor(reduced, order, pencil, fill=fill)
            if _sweep_pays(fill):
                return _swept(reduced, order, pencil, rhs, s, C, F, factor)
            if fill.products * s.size >= _PATTERN_WORK:
                return _patterned(reduced, order, pencil, rhs, s, C, F, fill, factor)
            X = _pivoted(reduced, order, pencil, rhs, s, np.arange(s.size), factor=factor)
        else:
            X = _pivoted(reduced, order, pencil, rhs, s, np.arange(s.size))
        return C @ X + (F @ X) * s
    segments = segments_for(n, s.size)
    if pencil.half == 1 and wanted == 1 and segments >= 4:
        x, suspect = last_unknown(pencil.banded(), rhs, s, segments=segments)
        last = x[None, :]
    else:
        last, suspect = eliminate(pencil.banded(), rhs, s, width=width)
    tail = slice(n - last.shape[0], n)
    Y = C[:, tail] @ last + (F[:, tail] @ last) * s
    redo = np.flatnonzero(suspect)
    if redo.size:
        X = _pivoted(reduced, order, pencil, rhs, s, redo)
        Y[:, redo] = C @ X + (F @ X) * s[redo]
    return Y


def _sweep_pays(fill: _Fill) -> bool:
    """Whether a projection sweep can beat a LU per frequency on a pencil whose fill is ``fill``.

    Every point the sweep does not factor still takes its correction steps
    (at least two solves with a shift's factors, each a few sparse products
    besides) and its projection: a sweep saves time only where a
    factorization costs many solves, as on a mesh, whose separators make
    dense blocks in the factors. A network whose factors stay as sparse as
    a path's (random links of short reach) factors in the time of a few
    solves, and its sweep, whose basis also grows slowly, is no faster than
    factoring every point. The cost is the structure's (``_Fill.cost``), the
    same on every machine and at every frequency.
    """
    return fill.cost >= _SWEEP_FACTOR_COST


def _swept(reduced: Reduced, order, pencil: Ordered, rhs, s, C, F, factor) -> np.ndarray:
    """The outputs by the projection sweep, and by a sparse LU at the points it leaves."""
    sweep = projected_sweep(
        pencil.E, pencil.A, rhs, s, C, F, factor=factor, budget=max(3, min(s.size // _SHIFT_SHARE, _MAX_SHIFTS))
    )
    Y = sweep.Y
    if sweep.pending.size:
        X = _pivoted(reduced, order, pencil, rhs, s, sweep.pending, factor=factor)
        Y[:, sweep.pending] = C @ X + (F @ X) * s[sweep.pending]
    return Y


def _patterned(reduced: Reduced, order, pencil: Ordered, rhs, s, C, F, fill: _Fill, factor) -> np.ndarray:
    """The outputs by the LU of every frequency on the fill pattern found once (``netc.solvers.pattern_lu``).

    That LU exchanges no pivots; a frequency is kept only where no pivot
    lost its row's digits and the refinement's step in each output (the
    error of the unrefined solution) is within ``_REFINED`` of the output,
    or of the rounding of the output map; the others, by a pivoting LU.
    """
    from .pattern_lu import solve, symbolic  # numba's import, paid only by the systems that take this path

    solved = solve(symbolic(pencil.E, pencil.A, fill.place), s, rhs)
    Y = C @ solved.X + (F @ solved.X) * s
    step = C @ solved.correction + (F @ solved.correction) * s
    rounding = _ROUNDING * (abs(C) @ abs(solved.X) + (abs(F) @ abs(solved.X)) * abs(s))
    trusted = ~solved.lost & np.all(abs(step) <= _REFINED * abs(Y) + rounding, axis=0)
    redo = np.flatnonzero(~trusted)
    if redo.size:
        X = _pivoted(reduced, order, pencil, rhs, s, redo, factor=factor)
        Y[:, redo] = C @ X + (F @ X) * s[redo]
    return Y


def _dense(reduced: Reduced, order: np.ndarray, pencil: Ordered, rhs: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Batched dense solves; X has one column per frequency."""
    E, A = pencil.E.toarray(), pencil.A.toarray()
    n = order.size
    X = np.empty((n, s.size), dtype=complex)
    step = max(1, _BATCH // max(n * n, 1))
    for k0 in range(0, s.size, step):
        sk = s[k0 : k0 + step]
        M = sk[:, None, None] * E[None] - A[None]
        try:
            X[:, k0 : k0 + step] = np.linalg.solve(M, np.broadcast_to(rhs, (sk.size, n))[:, :, None])[:, :, 0].T
        except np.linalg.LinAlgError:
            X[:, k0 : k0 + step] = _pivoted(reduced, order, pencil, rhs, sk, np.arange(sk.size))
    return X


def _pivoted(reduced: Reduced, order, pencil: Ordered, rhs, s, which, *, factor=None) -> np.ndarray:
    """Full solutions at the frequencies ``s[which]`` by a pivoting LU per frequency.

    ``factor``: the pencil's ``_factor`` when the caller has it already (its fill order is found once).
    """
    X = np.empty((order.size, len(which)), dtype=complex)
    E, A = pencil.E, pencil.A
    if pencil.half <= NARROW:
        band = pencil.banded()
        b = band.half
        ab_E, ab_A = lapack_band(band.E, b), lapack_band(band.A, b)
        for column, k in enumerate(which):
            _, _, x, info = lapack.zgbsv(b, b, s[k] * ab_E - ab_A, rhs)
            if info != 0:
                raise _singular(reduced, order, s[k] * E - A)
            X[:, column] = x
        return X

    factor = factor or _factor(reduced, order, pencil)
    for column, x in enumerate(threaded_map(lambda sk: factor(sk)(rhs), s[which])):
        X[:, column] = x
    return X


def _factor(reduced: Reduced, order, pencil: Ordered, *, fill: _Fill | None = None):
    """A function s -> the solve b -> (s E - A)^-1 b by SuperLU; a singular matrix names what it leaves undetermined.

    The fill-reducing order depends on the pattern alone, the same at every
    frequency: it is found once (``_fill_order``) and each matrix is
    factored in it, so that no factorization orders the matrix again (that
    took about half of each one's time). ``fill``: that order, when the caller has found it.
    """
    place = (fill or _fill_order(pencil.E, pencil.A)).place
    E, A = _in_order(pencil.E, place), _in_order(pencil.A, place)

    def factor(sk: complex):
        try:
            solve = sparse_lu(sp.csc_array(sk * E - A, dtype=complex), ordered=True).solve
        except RuntimeError:
            raise _singular(reduced, order, sk * pencil.E - pencil.A) from None

        def solved(b: np.ndarray, trans: str = "N") -> np.ndarray:
            x = np.empty(b.shape, dtype=complex)
            x[place] = solve(np.asfortranarray(b[place], dtype=complex), trans=trans)
            return x

        return solved

    return factor


class _Fill(NamedTuple):
    """The fill-reducing order of a pencil's pattern, and what its factors cost.

    Attributes
    ----------
    place : the unknowns in the order (``place[k]`` is the unknown at place k)
    products : multiply-adds of a factorization (sum over the pivots of the products of their
        column's and row's entries in L and U)
    cost : ``products`` over nnz(L) + nnz(U), the multiply-adds of a solve with the factors
    """

    place: np.ndarray
    products: float
    cost: float


def _fill_order(E, A) -> _Fill:
    """The unknowns in SuperLU's fill-reducing order for the pattern of s E - A at every s != 0, and its cost.

    The order depends on the pattern alone; it is taken from a factorization
    of a matrix of that pattern that is diagonally dominant, so that it exists
    even where the pencil is singular, and whose factors (no pivot is
    exchanged) have the fill of the pattern in that order.
    """
    pattern = sp.csc_array(abs(sp.csr_array(E)) + abs(sp.csr_array(A)))
    dominant = pattern + sp.diags_array(abs(pattern).sum(axis=0) + abs(pattern).sum(axis=1) + 1.0)
    lu = sparse_lu(sp.csc_array(dominant))
    L, U = sp.csc_array(lu.L), sp.csc_array(lu.U)
    below = np.diff(L.indptr) - 1  # L's unit diagonal is stored
    across = np.bincount(U.indices, minlength=U.shape[0])  # each row of U, its pivot included
    products = float(below @ across)
    # SuperLU's perm_c sends unknown i to place perm_c[i]; the unknowns by place:
    return _Fill(np.argsort(lu.perm_c), products, products / max(L.nnz + U.nnz, 1))


def _in_order(M, place: np.ndarray) -> sp.csc_array:
    return sp.csc_array(sp.csr_array(M)[place][:, place])


def _singular(reduced: Reduced, order, matrix):
    names = [reduced.names[i] for i in order]
    return singular_error(names, undetermined(sp.csr_array(matrix)))
