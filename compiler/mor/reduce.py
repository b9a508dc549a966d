"""Reduce a circuit's model to a few states: choose the method, measure the error, pick the order."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from netc.compiler.compilation import compile_model
from netc.compiler.mna.assemble import build_descriptor
from netc.compiler.mna.descriptor import Descriptor
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, Span, warning

from .balanced import BALANCED_LIMIT, Unstable, balance, pair_scales
from .measure import Measure, measure_on_grid, smallest_order
from .model import reduced_state_space
from .multipoint import expansion, refine
from .passivity import passivity
from .pencil import factor
from .prima import Prima
from .projection import DenseStateSpace, NotStateSpace
from .response import pairs_reached
from .result import Reduction
from .system import MnaSystem, mna_system

__all__ = ["reduce_order", "METHODS", "GRID_ORDER", "TOL_ORDER"]

#: what ``method`` may be
METHODS = ("auto", "prima", "balanced")
#: PRIMA builds at least this many basis vectors, so that the grid comes from poles close to the full model's
GRID_ORDER = 40
#: the largest PRIMA order a tolerance is searched up to
TOL_ORDER = 200


@dataclass(frozen=True)
class _Request:
    order: int | None
    tol: float | None
    band: tuple[float, float] | None


def _check_request(order, tol, method: str, band) -> _Request:
    if (order is None) == (tol is None):
        raise ValueError("give either order= or tol= (one of them)")
    if order is not None and (isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 1):
        raise ValueError(f"order must be a positive integer, not {order!r}")
    if tol is not None and not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be a positive number (relative to the peak |H|), not {tol!r}")
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; choose from {', '.join(METHODS)}")
    if band is not None:
        f1, f2 = (float(f) for f in band)
        if not (math.isfinite(f1) and math.isfinite(f2) and 0 <= f1 < f2):
            raise ValueError(f"band must be two frequencies 0 <= F1 < F2 [Hz], not {tuple(band)!r}")
        band = (f1, f2)
    return _Request(None if order is None else int(order), None if tol is None else float(tol), band)


def _dynamic_elements(circuit: Circuit) -> int:
    """Capacitors and inductors: an upper bound on the full model's order."""
    return sum(isinstance(e, (el.Capacitor, el.Inductor)) for e in circuit.elements)


def _choose(method: str, system: MnaSystem, circuit: Circuit) -> tuple[str, str]:
    """The method to use and why."""
    size = _dynamic_elements(circuit)
    if method == "prima":
        return "prima", "asked for"
    if method == "balanced":
        return (
            ("balanced", "asked for")
            if size <= BALANCED_LIMIT
            else (
                "prima+balanced",
                f"asked for balanced truncation; with up to {size} states (more than {BALANCED_LIMIT}) "
                "a PRIMA model is balanced instead of the full one",
            )
        )
    if system.structure is None:
        return "prima", "auto: an RLC circuit, so PRIMA, whose congruence keeps the reduced model passive"
    if size <= BALANCED_LIMIT:
        return "balanced", (
            f"auto: not an RLC circuit ({system.structure}) and small (at most {size} states), "
            "so balanced truncation, with its error bound"
        )
    return "prima+balanced", (
        f"auto: not an RLC circuit ({system.structure}) and large (up to {size} states), "
        "so PRIMA first, then balanced truncation of the PRIMA model"
    )


def _finish(
    circuit: Circuit,
    system: MnaSystem,
    request: _Request,
    measure: Measure,
    model: DenseStateSpace,
    *,
    method: str,
    reason: str,
    exact: bool,
    expansion_points: tuple[float, ...] = (),
    bounds: np.ndarray | None = None,
    hankel: np.ndarray | None = None,
    full_states: int | None = None,
    intermediate: int | None = None,
    diagnostics=(),
) -> Reduction:
    """The reduction's result: the model with its names, its error (and bounds), its passivity."""
    found = measure(model)
    if bounds is not None:
        found = found.bounded(bounds)
    checked = passivity(
        model,
        structure=system.structure,
        port_signs=system.port_signs,
        omega=measure.grid.omega,
        preserved=method == "prima",
    )
    diagnostics = list(diagnostics)
    if request.tol is not None and found.relative > request.tol:
        diagnostics.append(
            warning(
                Span(circuit.file, 1, 1),
                f"the tolerance {request.tol:g} was not met: the reduced model of order {model.order} "
                f"is off by {found.relative:.3g} of the peak",
                "the largest order was tried; give --order, another --method, or a --band to measure on",
            )
        )
    state_space = reduced_state_space(circuit, system, model, method=method, hankel=hankel)
    return Reduction(
        state_space,
        method,
        reason,
        found,
        measure.grid,
        measure.full.method,
        checked,
        system.size,
        full_states=full_states,
        tol=request.tol,
        hankel=hankel,
        expansion_points=expansion_points,
        intermediate=intermediate,
        exact=exact,
        diagnostics=tuple(diagnostics),
    )


def _reduce_prima(circuit, system, request, dc, reason: str) -> Reduction:
    columns = TOL_ORDER if request.tol is not None else max(2 * request.order, GRID_ORDER)
    start = expansion(system, columns=columns, band=request.band, dc=dc)
    basis = start.basis()
    biggest = basis.model(basis.size)
    measure = measure_on_grid(system, biggest, band=request.band, dc=dc)
    fit = lambda b: b.model(request.order if request.order is not None else _prima_order(b, measure, request.tol))  # noqa: E731
    if request.band is not None:
        basis, model = refine(start, measure, fit, tol=request.tol)
    else:
        model = fit(basis)
    return _finish(
        circuit,
        system,
        request,
        measure,
        model,
        method="prima",
        reason=reason,
        expansion_points=basis.points,
        exact=basis.exhausted and model.order >= biggest.order,
    )


def _prima_order(basis: Prima, measure: Measure, tol: float) -> int:
    """The smallest PRIMA order whose error is at most ``tol``."""
    return smallest_order(lambda q: measure(basis.model(q)).relative, basis.size, tol)


def _balance(
    circuit,
    system,
    request,
    measure,
    inner: DenseStateSpace,
    *,
    method: str,
    reason: str,
    inner_exact: bool = True,
    expansion_points: tuple[float, ...] = (),
    full_states: int | None = None,
    intermediate: int | None = None,
    diagnostics=(),
    reached: np.ndarray | None = None,
) -> Reduction:
    """Balanced truncation of ``inner`` (the compiled model, or a PRIMA model) to the order asked or needed.

    With several inputs or outputs, each is scaled by its share of the peaks
    (``balanced.pair_scales``), so that a pair measured in ohms does not
    outweigh one in volts per volt. ``inner_exact`` says ``inner`` is the
    full model's equal; ``reached``, where its exact zeros are the circuit's,
    the pairs its states connect (`_cut_by_structure`).
    """
    output_scale = input_scale = None
    if len(system.inputs) * len(system.outputs) > 1:
        output_scale, input_scale = pair_scales(measure.peaks)
    truncation = balance(inner, input_scale=input_scale, output_scale=output_scale)
    cut = (lambda model: model) if reached is None else _cut_by_structure(reached)
    if request.order is not None:
        order = min(request.order, truncation.rank)
    else:
        order = smallest_order(lambda q: measure(cut(truncation.model(q))).relative, truncation.rank, request.tol)
    model = cut(truncation.model(order))
    return _finish(
        circuit,
        system,
        request,
        measure,
        model,
        method=method,
        reason=reason,
        exact=inner_exact and model.order == truncation.rank,
        expansion_points=expansion_points,
        bounds=truncation.pair_bounds(model.order),
        hankel=truncation.hankel,
        full_states=full_states,
        intermediate=intermediate,
        diagnostics=diagnostics,
    )


def _cut_by_structure(reached: np.ndarray):
    """What makes a reduced model keep dead inputs and outputs dead, ``reached`` the pairs the full model's
    states connect (`pairs_reached`): B's column of an input that reaches no output through the states is
    zero, and so is C's row of an output no input reaches. Balanced coordinates mix every state, and would
    leave such a pair 1e-12 of the others' response instead of its exact 0."""
    dead_inputs, dead_outputs = ~reached.any(axis=0), ~reached.any(axis=1)

    def cut(model: DenseStateSpace) -> DenseStateSpace:
        if not (dead_inputs.any() or dead_outputs.any()):
            return model
        B, C = model.B.copy(), model.C.copy()
        B[:, dead_inputs], C[dead_outputs] = 0.0, 0.0
        return replace(model, B=B, C=C)

    return cut


def _reduce_balanced(circuit, system, request, dc, reason: str) -> Reduction:
    compiled = compile_model(circuit, outputs=list(system.outputs))
    if compiled.shape[0] > BALANCED_LIMIT or compiled.is_sparse:
        return _reduce_two_step(circuit, system, request, dc, reason)
    A, B, C, D = compiled.dense()
    columns = [compiled.inputs.index(name) for name in system.inputs]
    inner = DenseStateSpace(A, B[:, columns], C, D[:, columns])
    reached = pairs_reached(inner.A, inner.B, inner.C)
    measure = measure_on_grid(system, inner, band=request.band, dc=dc, reached=reached)
    return _balance(
        circuit,
        system,
        request,
        measure,
        inner,
        method="balanced",
        reason=reason,
        full_states=compiled.shape[0],
        reached=reached,
        diagnostics=compiled.diagnostics,
    )


def _reduce_two_step(circuit, system, request, dc, reason: str) -> Reduction:
    columns = TOL_ORDER if request.tol is not None else max(3 * request.order, GRID_ORDER)
    basis = expansion(system, columns=columns, band=request.band, dc=dc).basis()
    biggest = basis.model(basis.size)
    measure = measure_on_grid(system, biggest, band=request.band, dc=dc)
    if request.order is not None:
        inner_order = min(basis.size, BALANCED_LIMIT, max(3 * request.order, request.order + 30))
    else:
        inner_order = _prima_order(basis, measure, request.tol / 100)
    inner = basis.model(inner_order)
    return _balance(
        circuit,
        system,
        request,
        measure,
        inner,
        method="prima+balanced",
        reason=reason,
        expansion_points=basis.points,
        intermediate=inner.order,
        inner_exact=basis.exhausted and inner.order >= biggest.order,
    )


def reduce_order(
    circuit: Circuit,
    *,
    order: int | None = None,
    tol: float | None = None,
    method: str = "auto",
    band: tuple[float, float] | None = None,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    descriptor: Descriptor | None = None,
) -> Reduction:
    """A reduced model of ``circuit`` with ``order`` states, or the fewest that meet ``tol``.

    See ``netc.compiler.mor`` for the methods, the grid, the error and the
    names. ``descriptor`` is the circuit's MNA descriptor for ``outputs``, when
    the caller has it.

    Raises
    ------
    ValueError
        For a malformed request (both or neither of order and tol, a bad band).
    CircuitError
        For an unknown input or output, a circuit without sources, or balanced
        truncation asked of a model that is not asymptotically stable.
    """
    request = _check_request(order, tol, method, band)
    descriptor = descriptor if descriptor is not None else build_descriptor(circuit, outputs)
    system = mna_system(circuit, descriptor, inputs)
    dc = factor(system.E, system.A, 0.0)
    chosen, reason = _choose(method, system, circuit)
    try:
        return _reduce(circuit, system, request, dc, method, chosen, reason)
    except NotStateSpace as exc:
        raise CircuitError.at(
            None,
            f"the reduced model has no state-space form: {exc}",
            "ask for node voltages rather than capacitor currents, or try --method balanced",
        ) from None


def _reduce(circuit, system, request, dc, method: str, chosen: str, reason: str) -> Reduction:
    if chosen != "prima":
        try:
            if chosen == "balanced":
                return _reduce_balanced(circuit, system, request, dc, reason)
            return _reduce_two_step(circuit, system, request, dc, reason)
        except Unstable as exc:
            if method == "balanced":
                raise CircuitError.at(
                    None,
                    f"balanced truncation needs an asymptotically stable model: {exc}",
                    "use --method prima (it needs no stability), or remove the pole (a DC path, some loss)",
                ) from None
            reason = f"auto: balanced truncation needs a stable model ({exc}), so PRIMA"
    return _reduce_prima(circuit, system, request, dc, reason)
