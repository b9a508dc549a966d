"""Which unknowns a singular DC system leaves undetermined, and the error that names them."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from netc.compiler.states.scaling import balance
from netc.netlist.diagnostics import CircuitError, error

__all__ = ["equilibrate", "undetermined", "singular_error", "SINGULAR_PIVOT"]

#: a pivot below this, in a matrix whose rows and columns are scaled to unit
#: largest entry, means the matrix is singular to working precision
SINGULAR_PIVOT = 1e-13

#: components up to this size get a dense SVD; larger ones inverse iteration
_DENSE_LIMIT = 400


def equilibrate(matrix: sp.csr_array) -> tuple[sp.csc_array, np.ndarray, np.ndarray]:
    """Row and column scalings r, c with every entry of diag(r) M diag(c) at most 1 and every nonzero
    column's largest entry 1 (rows are brought to largest entry 1 first, then columns).

    The scalings start from a geometric balance (``netc.compiler.states.scaling.balance``), so the
    pivot test does not depend on units: largest-entry scaling alone leaves a KCL row's
    conductances of 1e-16 S beside a voltage source's incidence of 1 (every admittance written
    1e12 times smaller), and its pivots then look singular. An all-zero row or column keeps
    scale 1 (and stays zero).
    """
    coo = sp.coo_array(matrix)
    r0, c0 = balance(coo.row, coo.col, np.abs(coo.data), matrix.shape)
    magnitude = abs(sp.diags_array(r0) @ sp.csr_array(matrix) @ sp.diags_array(c0))
    rows = magnitude.max(axis=1).toarray().ravel()
    r = r0 * np.divide(1.0, rows, out=np.ones_like(rows), where=rows > 0)
    cols = (sp.diags_array(r) @ abs(sp.csr_array(matrix))).max(axis=0).toarray().ravel() * c0
    c = c0 * np.divide(1.0, cols, out=np.ones_like(cols), where=cols > 0)
    scaled = sp.diags_array(r) @ matrix @ sp.diags_array(c)
    return sp.csc_array(scaled), r, c


def undetermined(matrix: sp.csr_array) -> list[np.ndarray]:
    """Groups of unknowns a singular square matrix leaves free, one group per singular block.

    The pattern of the matrix splits into connected components (its blocks
    after a symmetric permutation); each singular block's null vector marks
    the unknowns it leaves undetermined: a node with no DC path to ground,
    a loop of inductors and voltage sources.

    Returns
    -------
    list of ndarray
        Indices of the undetermined unknowns of each singular block.
    """
    scaled, _, _ = equilibrate(matrix)
    pattern = (abs(scaled) + abs(scaled.T)).tocsr()
    count, labels = connected_components(pattern, directed=False)
    groups = []
    for component in range(count):
        members = np.flatnonzero(labels == component)
        block = scaled[members][:, members]
        vector = _null_vector(block)
        if vector is not None:
            weight = np.abs(vector)
            groups.append(members[weight > 1e-6 * weight.max()])
    return groups


def _null_vector(block: sp.csc_array) -> np.ndarray | None:
    """A null vector of a scaled block when it is singular, else None."""
    n = block.shape[0]
    if n <= _DENSE_LIMIT:
        _, sigma, vt = np.linalg.svd(block.toarray())
        return vt[-1] if sigma[-1] <= SINGULAR_PIVOT * max(sigma[0], 1e-300) else None
    try:
        lu = spla.splu(sp.csc_array(block))
        if np.min(np.abs(lu.U.diagonal())) > SINGULAR_PIVOT:
            return None
    except RuntimeError:
        pass
    shifted = spla.splu(sp.csc_array(block + 1e-9 * sp.eye_array(n)))
    vector = np.random.default_rng(0).standard_normal(n)
    for _ in range(3):
        vector = shifted.solve(vector)
        vector /= np.linalg.norm(vector)
    return vector


def singular_error(unknowns, groups: list[np.ndarray]) -> CircuitError:
    """The error naming, for each undetermined group, its floating nodes or undetermined currents."""
    diagnostics = []
    for group in groups or [np.arange(len(unknowns))]:
        names = [unknowns[i] for i in group]
        nodes = [n[2:-1] for n in names if n.lower().startswith("v(")]
        currents = [n[2:-1] for n in names if n.lower().startswith("i(")]
        if nodes:
            listed = ", ".join(nodes)
            plural = "s" if len(nodes) > 1 else ""
            message = f"node{plural} {listed} ha{'ve' if plural else 's'} no DC path to ground (the DC equations are singular)"
            hint = f"add a resistor to ground, e.g. R_leak {nodes[0]} 0 1G"
        else:
            listed = ", ".join(currents)
            message = (
                f"the DC current{'s' if len(currents) > 1 else ''} of {listed} "
                "cannot be determined: a loop of inductors and voltage sources is a short circuit at DC"
            )
            hint = f"add a small resistance in series with {currents[0]}, e.g. 1m"
        diagnostics.append(error(None, message, hint))
    return CircuitError(*diagnostics)
