"""Transient analysis (``.tran``): exact holds for state-space models, an L-stable Radau IIA for sparse pencils."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

from netc.compiler.mna.descriptor import Descriptor
from netc.netlist.diagnostics import CircuitError
from netc.netlist.elements import VoltageSource

from .condense import condense
from .dc import dc_solve
from .hold import HoldMatrices, propagate
from .implicit import radau
from .ordering import driven, outward, permuted, toward
from .steady import SteadySines
from .threads import one_blas_thread
from .timegrid import corner_stops, output_grid, stops
from .waveforms import SourceSignals

__all__ = ["transient", "simulate", "shift_matrix"]

#: a dense A with a larger condition number (1-norm estimate) has no usable DC operating point
_SINGULAR = 1e14


def transient(
    model,
    *,
    tstep: float,
    tstop: float,
    tstart: float = 0.0,
    tmax: float | None = None,
    uic: bool = False,
    node_ic: Mapping[str, float] | None = None,
    rtol: float = 1e-4,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The time response of every output of a model, on the ``tstep`` grid.

    Parameters
    ----------
    model : compiler.StateSpace or compiler.Descriptor
        A dense state-space model is integrated exactly: first-order hold
        over every interval between breakpoints for DC, PULSE and PWL inputs,
        a cubic Hermite hold on sub-intervals that follow SIN and EXP inputs
        to 1e-9 of their amplitude; one without states (no capacitor or
        inductor) responds algebraically, y = D u at each output time. A
        descriptor (or a sparse state-space model) is integrated by the
        fifth-order Radau IIA with local error
        control (``netc.solvers.implicit``), its steps chosen by their
        local error (in every unknown, or in its response at the outputs
        where that passes) and read at the output times through their collocation
        polynomials: with the default ``rtol`` its error on RLC ladders
        (Q ~ 300), RC meshes and random RLC networks with controlled
        sources, under PULSE, SIN and PWL inputs and steps, stays within 2e-3
        of full scale of a tight ngspice run (``tests/solvers/test_transient.py``,
        ``tests/solvers/test_shapes_tran.py``). A lightly damped response
        accumulates the steps' phase errors, which the default ``rtol`` is
        chosen to keep there. A SIN input's sinusoid is split off once the
        response has reached every unknown: its steady state is solved
        exactly, and the steps follow only the rest, which on a damped
        circuit dies out (``netc.solvers.steady``).
    tstep, tstop, tstart : the output grid [s] (see ``netc.solvers.timegrid.output_grid``:
        tstart, tstart + tstep, ..., and tstop); the integration starts at t = 0
    tmax : largest internal step of the Radau IIA [s]; default
        (tstop - tstart) / 50. Its steps are chosen by their local error, not
        by ``tstep``: the outputs between them are read from each step's
        collocation polynomial (``netc.solvers.collocation``). The exact hold
        has no step error and ignores it.
    uic : start from the model's initial state (``IC=``/``.ic``, the
        ``x0`` of a StateSpace; a descriptor starts from zero) instead of the
        DC operating point
    node_ic : node -> voltage [V] from ``.ic``: without ``uic`` these nodes are
        held at those voltages while the initial operating point is solved,
        then released (ngspice's semantics); ignored with ``uic`` (their
        effect on the states is already in ``x0``). Default: the ``.ic``
        lines of the circuit a StateSpace was compiled from (a descriptor
        carries none).
    rtol : local error tolerance of the Radau IIA (on its embedded
        third-order estimate), relative to each unknown's largest magnitude

    Returns
    -------
    time : ndarray
        The output grid [s].
    responses : dict
        Output signal -> ndarray over ``time`` [V or A].

    Raises
    ------
    CircuitError
        For an impossible grid, a singular DC operating point (naming the
        floating nodes) or a step that shrinks without bound.

    Notes
    -----
    Without ``uic`` the sources take their values at t = 0 (their transient
    functions, not their DC values) and the initial state is the DC solution
    there; with a state-space model whose voltage sources close capacitor
    loops, the model's state is x~ = z - input_shift u and x~(0) = x0 -
    input_shift u(0).

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 PULSE(0 1 0 1n 1n 1 2)\\nR1 1 2 1k\\nC1 2 0 1u\\n")
    >>> t, y = transient(netc.compile(ckt, outputs=["v(2)"]), tstep=1e-3, tstop=2e-3)
    >>> print(" ".join(f"{v:.4f}" for v in y["v(2)"]))
    0.0000 0.6321 0.8647
    """
    grid = output_grid(tstep, tstop, tstart)
    tmax = (tstop - tstart) / 50 if tmax is None else float(tmax)
    if not tmax > 0:
        raise CircuitError.at(None, f"the largest transient step must be positive, not {tmax:g} s")
    signals = SourceSignals.from_sources(model.sources, tstep=tstep, tstop=tstop)
    u0 = signals.values(np.zeros(1))[:, 0]
    if node_ic is None and getattr(model, "circuit", None) is not None:
        node_ic = {ic.node: ic.voltage for ic in model.circuit.initial_conditions}
    if _is_dense(model):
        x0 = model.x0 - shift_matrix(model) @ u0 if uic else _state_space_dc(model, u0, node_ic)
        return grid, simulate(model, signals, x0, grid)
    desc = _pencil_of(model)
    held = _held(desc, node_ic)
    if uic:
        x0 = _uic_unknowns(model, desc, held, u0)
    else:
        x0 = dc_solve(desc, u0, held=held)
    outputs = _stepped(desc, signals, x0, grid, tmax=tmax, consistent=not uic, rtol=rtol)
    return grid, dict(zip(desc.outputs, outputs))


def simulate(model, signals: SourceSignals, x0: np.ndarray, grid: np.ndarray) -> dict[str, np.ndarray]:
    """The outputs of a dense state-space model from state ``x0`` at t = 0, reported on ``grid``."""
    A, B, C, D = model.dense()
    if A.shape[0]:
        times, reported = stops(grid, signals.corners(grid[-1]))
        states = propagate(HoldMatrices(A, B), signals, np.asarray(x0, dtype=float), times)[:, reported]
        Y = C @ states
    else:  # a memoryless circuit: its response is the algebraic one, y = D u, at each output time
        Y = np.zeros((C.shape[0], grid.size))
    if signals.size:
        Y = Y + D @ signals.values(grid)
    return {name: Y[i].copy() for i, name in enumerate(model.outputs)}


def _is_dense(model) -> bool:
    return hasattr(model, "states") and not sp.issparse(model.A)


def shift_matrix(model) -> np.ndarray:
    n, m, _ = model.shape
    if model.input_shift is None:
        return np.zeros((n, m))
    shift = model.input_shift
    return shift.toarray() if sp.issparse(shift) else np.asarray(shift)


def _state_space_dc(model, u0: np.ndarray, node_ic) -> np.ndarray:
    """x~ at the DC operating point: 0 = A x~ + B u0, or through the descriptor when nodes are held."""
    A, B, _, _ = model.dense()
    if A.size == 0:
        return np.zeros(0)
    lu, pivots, info = lapack.dgetrf(A)
    rcond = lapack.dgecon(lu, np.abs(A).sum(axis=0).max(), norm="1")[0] if info == 0 else 0.0
    if node_ic or not rcond * _SINGULAR > 1.0:
        if model.descriptor is None or model.state_map is None:
            raise CircuitError.at(
                None,
                "this state-space model has no DC operating point (its A matrix is singular)",
                "start from the initial conditions with uic",
            )
        x = dc_solve(model.descriptor, u0, held=_held(model.descriptor, node_ic))
        return model.state_map @ x - shift_matrix(model) @ u0
    return lapack.dgetrs(lu, pivots, -(B @ u0))[0]


def _pencil_of(model) -> Descriptor:
    """A descriptor as it is, or a sparse state-space model as the descriptor E = I, F = 0."""
    if not hasattr(model, "states"):
        return model
    n, m, p = model.shape
    return Descriptor(
        E=sp.eye_array(n, format="csr"),
        A=sp.csr_array(model.A),
        B=sp.csr_array(model.B),
        C=sp.csr_array(model.C),
        F=sp.csr_array((p, n)),
        D=sp.csr_array(model.D),
        unknowns=tuple(model.states),
        inputs=tuple(model.inputs),
        outputs=tuple(model.outputs),
        sources=tuple(model.sources),
        title=model.title,
    )


def _held(desc, node_ic) -> dict[int, float]:
    """Unknown index -> voltage for the nodes of ``node_ic``."""
    if not node_ic:
        return {}
    index = {name.lower(): i for i, name in enumerate(desc.unknowns)}
    held = {}
    for node, volts in node_ic.items():
        key = f"v({node})".lower()
        if key in index:
            held[index[key]] = float(volts)
    return held


def _uic_unknowns(model, desc, held, u0) -> np.ndarray:
    """The unknowns at t = 0 with ``uic``: a sparse state-space model's x0, else zero but the held nodes."""
    if hasattr(model, "states"):
        return model.x0 - shift_matrix(model) @ u0
    x = np.zeros(desc.size)
    for i, volts in held.items():
        x[i] = volts
    return x


def _stepped(desc, signals, x0, grid, *, tmax, consistent, rtol) -> list[np.ndarray]:
    reduced = condense(desc)
    x0 = np.asarray(x0, dtype=float)[reduced.kept]
    targets = np.unique(np.concatenate([reduced.C.indices, reduced.F.indices]))
    p = len(desc.outputs)
    if targets.size == 0:
        Y = np.zeros((p, grid.size))
        if signals.size:
            Y += reduced.D @ signals.values(grid)
        return list(Y)
    order = toward(targets, reduced.E, reduced.A)
    pencil = permuted(order, reduced.E, reduced.A)
    # from the inputs outward, if the band is no wider: the stepper then leaves out what the inputs have not reached
    forward = outward(driven(reduced.B), order, reduced.E, reduced.A)
    candidate = permuted(forward, reduced.E, reduced.A)
    if candidate.half <= pencil.half:
        order, pencil = forward, candidate
    times = corner_stops(grid, signals.corners(grid[-1]))
    kinds = np.array([0 if reduced.names[i].lower().startswith("v(") else 1 for i in order])
    B = sp.csr_array(reduced.B[order])
    outputs = (sp.csr_array(reduced.C[:, order]), sp.csr_array(reduced.F[:, order]), sp.csr_array(reduced.D))
    reference = _reference(pencil, B, signals, np.union1d(times, grid), kinds, desc.sources)
    with one_blas_thread():  # the steps' products are small: on a busy machine BLAS's threads only contend
        steady = SteadySines.split(pencil, B, outputs, signals, scale=np.abs(reference).max(initial=0.0))
        Y = radau(
            pencil,
            B,
            outputs,
            signals,
            x0[order],
            times,
            grid,
            kinds=kinds,
            reference=reference,
            tmax=tmax,
            consistent=consistent,
            rtol=rtol,
            steady=steady,
        )
    return list(Y)


def _reference(pencil, B, signals: SourceSignals, times: np.ndarray, kinds: np.ndarray, sources) -> np.ndarray:
    """The circuit's scale for each unknown: |x| of the DC solution at each input's largest magnitude,
    and for node voltages (branch currents) at least the largest voltage (current) source.

    The DC part is left out where that solution does not exist (a node with no DC path).
    """
    reference = np.zeros(pencil.size)
    if not signals.size:
        return reference
    largest = signals.peaks(times)
    voltage = np.array([isinstance(source, VoltageSource) for source in sources], dtype=bool)
    reference[kinds == 0] = largest[voltage].max(initial=0.0)
    reference[kinds == 1] = largest[~voltage].max(initial=0.0)
    try:
        x = spla.spsolve(sp.csc_array(pencil.A), -(B @ largest))
    except RuntimeError:
        return reference
    return np.maximum(reference, np.abs(x)) if np.all(np.isfinite(x)) else reference
