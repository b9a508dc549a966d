"""The DC operating point: capacitors open, inductors shorted, sources at their DC values."""

from __future__ import annotations

import sys
from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .singular import SINGULAR_PIVOT, equilibrate, singular_error, undetermined

__all__ = ["operating_point", "dc_inputs", "dc_solve"]


def dc_inputs(desc) -> np.ndarray:
    """The source values of ``.op``: each source's DC value.

    That is the card's DC value, ``DC 0`` included, or, when the card gives
    none, its waveform's value at t = 0, as ngspice takes it: the front end
    writes either into the source's ``dc``.
    """
    return desc.dc_inputs()


def dc_solve(desc, u: np.ndarray, *, held: Mapping[int, float] | None = None) -> np.ndarray:
    """The MNA unknowns x with 0 = A x + B u (capacitors open, inductors shorted).

    Parameters
    ----------
    desc : compiler.Descriptor
    u : source values [V or A], one per input
    held : unknown index -> value: node voltages forced during the solve
        (ngspice's ``.ic`` without ``uic``); their KCL rows are replaced by
        v = value, as if an ideal source held each node

    Returns
    -------
    ndarray
        x, length ``desc.size``.

    Raises
    ------
    CircuitError
        When the DC equations are singular; it names the nodes without a DC
        path to ground (or the currents of inductor/voltage-source loops).
    """
    A = sp.csr_array(desc.A, dtype=float)
    rhs = -(desc.B @ np.asarray(u, dtype=float)) if desc.B.shape[1] else np.zeros(desc.size)
    if held:
        rows = np.array(sorted(held), dtype=np.int64)
        keep = np.ones(desc.size)
        keep[rows] = 0.0
        A = sp.diags_array(keep) @ A + sp.csr_array((np.ones(rows.size), (rows, rows)), shape=A.shape)
        rhs = rhs.copy()
        rhs[rows] = [held[i] for i in rows]
    if desc.size == 0:
        return np.zeros(0)
    scaled, r, c = equilibrate(A)
    try:
        lu = spla.splu(scaled)
        ok = np.min(np.abs(lu.U.diagonal())) > SINGULAR_PIVOT
    except RuntimeError:
        ok = False
    if not ok:
        raise singular_error(desc.unknowns, undetermined(A))
    return c * lu.solve(r * rhs)


def operating_point(desc) -> dict[str, float]:
    """The DC operating point of every output of a descriptor, or of a non-linear system.

    Capacitors are open and inductors short (F x' = 0); each source is at
    its DC value, or its waveform at t = 0 when it has none (see
    :func:`dc_inputs`). A linear circuit's descriptor is solved directly; a
    `netc.compiler.nonlinear.NonlinearSystem` goes to Newton's method
    (`netc.solvers.newton.operating_point`, which says what its mapping holds).

    Parameters
    ----------
    desc : compiler.Descriptor or compiler.nonlinear.NonlinearSystem

    Returns
    -------
    dict
        Output signal -> value [V or A], in ``desc.outputs`` order.

    Raises
    ------
    CircuitError
        When some node has no DC path to ground; the error names the nodes
        and suggests a leak resistor.

    Examples
    --------
    >>> import netc
    >>> from netc.compiler import build_descriptor
    >>> ckt = netc.parse("divider\\nV1 1 0 10\\nR1 1 2 1k\\nR2 2 0 1k\\n")
    >>> operating_point(build_descriptor(ckt, outputs=["v(2)", "i(V1)"]))
    {'v(2)': 5.0, 'i(V1)': -0.005}
    """
    nonlinear = sys.modules.get("netc.compiler.nonlinear.system")  # loaded wherever a NonlinearSystem exists
    if nonlinear is not None and isinstance(desc, nonlinear.NonlinearSystem):
        from .newton import operating_point as newton_operating_point

        return newton_operating_point(desc)
    u = dc_inputs(desc)
    x = dc_solve(desc, u)
    y = desc.C @ x + (desc.D @ u if desc.D.shape[1] else 0.0)
    return {name: float(value) for name, value in zip(desc.outputs, np.atleast_1d(y))}
