"""Circuit -> state equations: the MNA descriptor reduced to capacitor-voltage and inductor-current states.

``reduce_circuit`` does the reduction and returns what it learned
(``ReducedCircuit``); ``netc.compiler.compilation`` holds it for the caller
and builds the model from it.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from netc.compiler.mna.assemble import assemble_mna
from netc.compiler.mna.descriptor import Descriptor
from netc.compiler.states.btf import StructurallySingular
from netc.compiler.states.candidates import Candidates, find_candidates
from netc.compiler.states.conditioning import check_finite, condition_warnings, degeneracy_warnings, zero_value_warnings
from netc.compiler.states.derivatives import ShiftedModel, remove_input_derivatives
from netc.compiler.states.normal_tree import dc_spread, dynamic_rank, topological_states
from netc.compiler.states.reduction import Realization, reduce_dense
from netc.compiler.states.refinement import refine
from netc.compiler.states.relations import Unsupported
from netc.compiler.states.resolution import Resolution, resolution, resolution_warnings
from netc.compiler.states.sparse_reduction import SparseRealization, reduce_sparse
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError
from netc.netlist.signals import Signal

__all__ = ["reduce_circuit", "ReducedCircuit", "is_small", "DENSE_LIMIT", "SPARSE_STATES"]

#: MNA size up to which the dense general reduction may be used
DENSE_LIMIT = 2000
#: states beyond which the model's matrices stay sparse
SPARSE_STATES = 1000
#: the rounding floor of a DC gain, beside it, above which compile tries another tree (six digits)
SIGNIFICANT = 1e-6
#: how many times smaller the other tree's worst floor must be for its states to be taken (a digit)
GAIN = 10.0


def is_small(circuit: Circuit, *, limit: int = DENSE_LIMIT) -> bool:
    """True when the circuit's MNA system is small enough for dense methods."""
    from netc.compiler.mna.unknowns import Unknowns

    return Unknowns(circuit).size <= limit


@dataclass(frozen=True, eq=False)
class ReducedCircuit:
    """Everything the reduction learned: the descriptor, the candidates, the
    realization with input derivatives, the model after the change of state,
    its warnings, how well it holds its DC gains (None where not examined), and
    the note saying why its states are not the netlist-order tree's, if so."""

    descriptor: Descriptor
    candidates: Candidates
    realization: Realization | SparseRealization
    shifted: ShiftedModel
    diagnostics: tuple = ()
    resolved: Resolution | None = None
    note: str | None = None

    @property
    def states(self) -> tuple[str, ...]:
        return tuple(self.candidates.names[i] for i in self.realization.selected)


def _rate(descriptor: Descriptor, A: np.ndarray) -> float:
    """A typical rate of the circuit [1/s]: the larger of ||A|| and the MNA pencil's ||A|| / ||E||."""
    e, a = sp.linalg.norm(descriptor.E), sp.linalg.norm(descriptor.A)
    pencil = float(a / e) if e > 0 else 1.0
    return max(float(np.linalg.norm(A, 2)) if A.size else 0.0, pencil)


def reduce_circuit(
    circuit: Circuit,
    outputs: Sequence[str | Signal] | None = None,
    *,
    method: str = "auto",
    dense_limit: int = DENSE_LIMIT,
) -> ReducedCircuit:
    """Reduce ``circuit`` to state equations, keeping input-derivative terms (see ``ReducedCircuit``).

    ``method`` is ``"sparse"`` (exact and linear-time, for circuits whose loops
    and cutsets go through independent sources only and whose states are the
    normal tree's), ``"dense"`` (the general reduction: controlled sources or
    op-amps in loops, perfect coupling; up to a few thousand unknowns) or
    ``"auto"``: sparse, falling back to dense up to ``dense_limit`` unknowns.

    Each call reduces anew; a caller that asks several questions of one
    circuit holds its ``netc.compiler.compilation.Compilation`` instead.
    Callers must not modify the arrays of the result.
    """
    return _reduce_circuit(circuit, None if outputs is None else tuple(outputs), method=method, dense_limit=dense_limit)


def _reduce_circuit(circuit: Circuit, outputs, *, method: str, dense_limit: int) -> ReducedCircuit:
    """The reduction to the states of the netlist-order tree; where those hold some DC gain to fewer than
    six digits (``Resolution.worst`` above ``SIGNIFICANT``), the reduction to the tree of the smallest DC
    voltages instead if that holds every DC gain to six digits (``_better``). Measured, not assumed: neither tree
    holds every circuit best (``netc.compiler.states.resolution``)."""
    descriptor, index = assemble_mna(circuit, outputs)
    candidates = find_candidates(index, descriptor.E)
    reduce = functools.partial(_reduce, circuit, descriptor, index, candidates, method=method, dense_limit=dense_limit)
    first = topological_states(candidates, index)
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            reduced = reduce(first)
    except _INTRACTABLE as exc:
        raise CircuitError.at(
            None,
            f"the circuit equations are numerically intractable ({exc}): {_extremes(circuit)}",
            "rescale the circuit (for example ohms to kilohms, farads to microfarads) or use less extreme values",
        ) from None
    if reduced.resolved is None or reduced.resolved.worst <= SIGNIFICANT:
        return reduced
    spread = dc_spread(descriptor, candidates, index)
    keep = None if spread is None else topological_states(candidates, index, spread)
    if keep is None or np.array_equal(keep, first):
        return reduced
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            return _better(reduced, reduce(keep))
    except (*_INTRACTABLE, CircuitError):  # the netlist-order model stands
        return reduced


#: what a reduction raises on equations it cannot handle in double precision
_INTRACTABLE = (FloatingPointError, ArithmeticError, np.linalg.LinAlgError, ValueError)


def _better(first: ReducedCircuit, other: ReducedCircuit) -> ReducedCircuit:
    """Of the netlist-order tree's model and the minimum spanning tree's (``dc_spread``), the other one where
    it holds every DC gain to six digits (``SIGNIFICANT``) and its worst has a digit more (``GAIN``), with a
    note saying why; the first otherwise. Floors near rounding-size responses, or within a few times of each
    other, move with the circuit's units, and the states would with them."""
    if other.resolved is None or other.resolved.worst > min(SIGNIFICANT, first.resolved.worst / GAIN):
        return first
    states, usual = set(other.states), set(first.states)
    i, j = np.unravel_index(np.argmax(first.resolved.relative), first.resolved.relative.shape)
    note = (
        f"{', '.join(n for n in other.states if n not in usual)} are states instead of "
        f"{', '.join(n for n in first.states if n not in states)} (the netlist's first in their capacitor loops): "
        f"those would hold the DC gain of {first.descriptor.outputs[i]} from {first.descriptor.inputs[j]} to "
        f"{first.resolved.worst:.0e} of its size, these to {other.resolved.relative[i, j]:.0e} (every DC gain to "
        f"{other.resolved.worst:.0e}); the tree of the smallest DC voltages per unit input reaches no node "
        "as the small difference of large state voltages"
    )
    return dataclasses.replace(other, note=note)


def _extremes(circuit: Circuit) -> str:
    """The elements with the largest and smallest values, which usually explain a numerical failure."""
    valued = [e for e in circuit.elements if e.value is not None and e.value != 0 and np.isfinite(e.value)]
    if not valued:
        return "no element value stands out"
    low = min(valued, key=lambda e: abs(e.value))
    high = max(valued, key=lambda e: abs(e.value))
    return f"its values span {low.name} = {low.value:.3g} to {high.name} = {high.value:.3g}"


def _reduce(circuit, descriptor, index, candidates, keep, *, method: str, dense_limit: int) -> ReducedCircuit:
    """The reduction to the states ``keep`` allows (the normal tree's), with its warnings."""
    if method != "dense":
        try:
            realization, shifted = reduce_sparse(circuit, descriptor, index, candidates, keep)
            check_finite("state-space model", shifted.A, shifted.B, shifted.C, *shifted.D)
            if shifted.A.shape[0] <= SPARSE_STATES:
                shifted = _dense_model(shifted)
            resolved = resolution(shifted)
            warnings = zero_value_warnings(candidates) + resolution_warnings(
                descriptor, resolved, significant=SIGNIFICANT
            )
            return ReducedCircuit(descriptor, candidates, realization, shifted, warnings, resolved)
        except (Unsupported, StructurallySingular) as exc:
            if method == "sparse" or descriptor.size > dense_limit:
                raise CircuitError.at(
                    None,
                    f"this circuit ({descriptor.size} unknowns) has no sparse state-space reduction: {exc}",
                    "export the sparse descriptor instead: netc compile FILE --form descriptor",
                ) from None
    dense = [
        m.toarray()
        for m in (descriptor.E, descriptor.A, descriptor.B, candidates.P, descriptor.C, descriptor.F, descriptor.D)
    ]
    check_finite("circuit equations", *dense)
    reduction = reduce_dense(*dense[:4], eligible=keep, rank=dynamic_rank(candidates, index))
    realization = refine(circuit, descriptor, candidates, reduction, functools.partial(_rate, descriptor))
    realization = realization or reduction.realization(*dense[4:])
    rate = _rate(descriptor, realization.A)
    shifted = remove_input_derivatives(realization, rate)
    check_finite("state-space model", shifted.A, shifted.B, shifted.C, *shifted.D)
    resolved = resolution(shifted)
    warnings = (
        zero_value_warnings(candidates)
        + degeneracy_warnings(realization.margin)
        + condition_warnings(circuit, descriptor, rate)
        + resolution_warnings(descriptor, resolved, significant=SIGNIFICANT)
    )
    return ReducedCircuit(descriptor, candidates, realization, shifted, warnings, resolved)


def _dense_model(model: ShiftedModel) -> ShiftedModel:
    """The same model with dense arrays (what small models are everywhere else)."""
    dense = lambda m: m.toarray() if sp.issparse(m) else m  # noqa: E731
    shift = None if model.shift is None else dense(model.shift)
    return ShiftedModel(dense(model.A), dense(model.B), dense(model.C), tuple(dense(d) for d in model.D), shift)
