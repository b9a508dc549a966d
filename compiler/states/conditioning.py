"""Numerical honesty: how far the circuit's equations can be trusted, and what to say when they cannot.

The MNA pencil is equilibrated (powers of two, as the reduction does) and
its condition number estimated at a frequency typical of the circuit. When
it is poor, the unknowns that dominate the smallest singular vector name
the part of the circuit that is nearly singular (a nearly floating node,
a nearly perfect coupling, resistors many orders apart), so the warning can
point at elements instead of printing a bare number.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as la

from netc.compiler.mna.descriptor import Descriptor
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError, Diagnostic, warning

from .candidates import Candidates
from .scaling import equilibrate

__all__ = ["condition_warnings", "check_finite", "zero_value_warnings", "degeneracy_warnings"]

#: condition numbers above this lose more than 6 of the 16 digits
POOR = 1e10


def _suspects(circuit: Circuit, unknowns: list[str]) -> list[str]:
    """Elements touching the named unknowns (nodes ``v(n)`` or branches ``i(X)``)."""
    nodes = {u[2:-1].lower() for u in unknowns if u.startswith("v(")}
    branches = {u[2:-1].lower() for u in unknowns if u.startswith("i(")}
    found = []
    for e in circuit.elements:
        if e.name.lower() in branches or any(n.lower() in nodes for n in e.nodes):
            found.append(e.name)
    return found


def condition_warnings(
    circuit: Circuit, descriptor: Descriptor, rate: float, *, limit: int = 2000
) -> tuple[Diagnostic, ...]:
    """A warning when the equations at s = j*rate are ill-conditioned, naming the suspicious elements."""
    if not 0 < descriptor.size <= limit:
        return ()
    E, A = descriptor.E.toarray(), descriptor.A.toarray()
    rows, cols = equilibrate(E, A)
    pencil = (1j * rate * E - A) * rows[:, None] * cols
    try:
        _, s, Vh = la.svd(pencil)
    except (la.LinAlgError, ValueError):
        return ()
    if s[-1] > s[0] / POOR:
        return ()
    condition = s[0] / s[-1] if s[-1] > 0 else np.inf
    vector = np.abs(Vh[-1])
    names = [descriptor.unknowns[i] for i in np.flatnonzero(vector > 0.3 * vector.max())]
    suspects = _suspects(circuit, names)
    digits = min(16, int(np.log10(condition))) if np.isfinite(condition) else 16
    return (
        warning(
            None,
            f"the circuit equations are ill-conditioned (condition number ~{condition:.1e}): results may "
            f"have lost about {digits} of 16 digits; the weak part involves {', '.join(names[:6])}",
            f"check the values of {', '.join(suspects[:8])}: a nearly floating node, a nearly perfect "
            "coupling or values many orders of magnitude apart"
            if suspects
            else None,
        ),
    )


def degeneracy_warnings(margin: float, *, clear: float = 1e-13) -> tuple[Diagnostic, ...]:
    """A warning when the reduction took a nearly degenerate circuit as exactly degenerate."""
    if margin <= clear:
        return ()
    return (
        warning(
            None,
            f"the circuit is within {margin:.1e} (relative) of a degeneracy that lowers its order, such as a "
            "coupling factor k just below 1; netc treated it as exactly degenerate",
            "if the fast mode matters, make the parameters less extreme (for example k = 0.999)",
        ),
    )


def zero_value_warnings(candidates: Candidates) -> tuple[Diagnostic, ...]:
    """Say that a zero capacitor is an open and a zero inductor a short."""
    return tuple(
        warning(e.span, f"{e.name} has zero capacitance: it is an open circuit and not a state")
        if isinstance(e, el.Capacitor)
        else warning(e.span, f"{e.name} has zero inductance: it is a short circuit and not a state")
        for e in candidates.zero_valued
    )


def check_finite(name: str, *matrices) -> None:
    """Refuse a result that overflowed: an answer with inf or nan in it is no answer."""
    for matrix in matrices:
        values = matrix.data if hasattr(matrix, "data") and not isinstance(matrix, np.ndarray) else np.asarray(matrix)
        if not np.all(np.isfinite(values)):
            raise CircuitError.at(
                None,
                f"the {name} overflowed: some element values are too extreme for double precision",
                "rescale the circuit (for example ohms to kilohms and farads to microfarads) and try again",
            )
