"""LU factorizations of E - c A (c real or complex) for time stepping, chosen by the band of the ordered pencil."""

from __future__ import annotations

from collections import OrderedDict

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import get_lapack_funcs

from .ordering import Ordered, lapack_band

__all__ = ["Factorizations", "sparse_lu", "NARROW"]

#: the widest half-band whose leading blocks may be stepped alone (``Factorizations.leading``)
_BANDED = 64
#: the widest half-band factored by LAPACK's banded LU; wider goes to SuperLU, whose
#: fill-reducing order keeps the factors of a mesh much smaller than its band
NARROW = 8
#: SuperLU keeps a diagonal pivot at least this fraction of its column's largest entry
_DIAGONAL_PIVOT = 0.1


def sparse_lu(M, *, ordered: bool = False):
    """SuperLU's factors of a square sparse M, ordered by minimum degree on the pattern of M + M^T.

    MNA matrices are structurally symmetric but for controlled sources, so
    the symmetric ordering with diagonal pivots preferred (threshold partial
    pivoting) keeps the fill near that of a symmetric factorization, much
    below a column ordering's. ``ordered``: M is already in a fill-reducing
    order (one found once for many matrices of one pattern), kept as it is.

    Raises
    ------
    RuntimeError
        When M is singular (from SuperLU).
    """
    return spla.splu(
        sp.csc_array(M),
        permc_spec="NATURAL" if ordered else "MMD_AT_PLUS_A",
        diag_pivot_thresh=_DIAGONAL_PIVOT,
        options={"SymmetricMode": True},
    )


class Factorizations:
    """The factors of M(c) = E - c A for the step coefficients c in use, least recently used dropped.

    Parameters
    ----------
    pencil : E and A in a band-reducing order
    keep : how many factorizations to hold at once

    Attributes
    ----------
    leading : bool
        Whether :meth:`solver` can factor a leading block M(c)[:m, :m] alone:
        true for pencils of half-band at most 64, where only the last 64
        unknowns of a leading block couple to the unknowns past it (a narrow
        band's diagonal storage holds the block in its first m columns, less
        the entries past column m, which LAPACK's layouts leave out; a wider
        one's block is cut from the sparse matrices).

    Raises
    ------
    ZeroDivisionError
        From :meth:`solver` when M(c) is singular.
    """

    def __init__(self, pencil: Ordered, *, keep: int = 8):
        self.pencil = pencil
        self.keep = keep
        self._cache: OrderedDict = OrderedDict()
        self.band = pencil.banded() if pencil.half <= NARROW else None
        self.leading = pencil.half <= _BANDED

    def solver(self, c: complex, size: int | None = None):
        """A function b -> M(c)^-1 b (vectors in the pencil's order; complex ones when c is complex).

        With ``size`` (and :attr:`leading`), the matrix is the leading block M(c)[:size, :size].
        """
        size = self.pencil.size if size is None else size
        key = (float(f"{c.real:.12e}"), float(f"{c.imag:.12e}"), size)
        if key in self._cache:
            self._cache.move_to_end(key)
            return self._cache[key]
        solve = self._factor(c, size)
        self._cache[key] = solve
        if len(self._cache) > self.keep:
            self._cache.popitem(last=False)
        return solve

    def _factor(self, c: complex, size: int):
        c = complex(c) if complex(c).imag else float(complex(c).real)  # a real c keeps M(c) real
        band = self.band
        if size != self.pencil.size and not self.leading:
            raise ValueError(f"a half-band of {self.pencil.half} cannot be factored by leading blocks")
        if band is None:
            E, A = self.pencil.E, self.pencil.A
            if size != self.pencil.size:
                E, A = E[:size, :size], A[:size, :size]
            try:
                return sparse_lu(E - c * A).solve
            except RuntimeError as exc:
                raise ZeroDivisionError("singular step matrix") from exc
        store = band.E[:, :size] - c * band.A[:, :size]
        b = band.half
        if b == 0:
            d = store[0]
            if np.any(d == 0):
                raise ZeroDivisionError("singular step matrix")
            return lambda rhs: rhs / d
        if b == 1 and size >= 3:  # ?gttrf's wrapper refuses n = 2 (its du2 has n - 2 entries)
            gttrf, gttrs = get_lapack_funcs(("gttrf", "gttrs"), (store,))
            dl, d, du, du2, ipiv, info = gttrf(store[0, 1:], store[1], store[2, :-1])
            if info != 0:
                raise ZeroDivisionError("singular step matrix")
            return lambda rhs: gttrs(dl, d, du, du2, ipiv, rhs)[0]
        gbtrf, gbtrs = get_lapack_funcs(("gbtrf", "gbtrs"), (store,))
        lu, piv, info = gbtrf(lapack_band(store, b), b, b)
        if info != 0:
            raise ZeroDivisionError("singular step matrix")
        return lambda rhs: gbtrs(lu, b, b, rhs, piv)[0]
