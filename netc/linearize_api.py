"""``netc.linearize``: a non-linear circuit's small-signal circuit at its operating point, and that point."""

from __future__ import annotations

from netc.netlist.circuit import Circuit

__all__ = ["linearize", "held_linearization"]


def linearize(circuit: Circuit, *, at: str = "op"):
    """The small-signal circuit of ``circuit`` at its DC operating point (a `netc.compiler.linearize.Linearization`).

    The operating point is ngspice's (`netc.solvers.newton`); the
    small-signal circuit is linear, in deviations from it (see
    `netc.compiler.linearize`), and every linear function of ``netc``
    accepts it.

    Parameters
    ----------
    circuit : a circuit with devices or behavioural sources
    at : ``"op"``: the DC operating point, where ngspice's ``.ac`` linearizes

    Raises
    ------
    CircuitError
        For models netc cannot reproduce, or when no operating point is found.

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("d\\nV1 1 0 DC 5 AC 1\\nR1 1 2 1k\\nD1 2 0 dm\\n.model dm D(IS=1e-14 CJO=1p)\\n")
    >>> held = netc.linearize(ckt)
    >>> round(held.operating_point["v(2)"], 6), [e.name for e in held.circuit.elements]
    (0.692888, ['V1', 'R1', 'D1.g_d_d', 'D1'])
    >>> netc.compile(held.circuit).states
    ('v_D1',)
    """
    from netc.compiler.linearize import linearization_at
    from netc.compiler.nonlinear import build_system
    from netc.solvers.newton import operating_point

    from .arguments import ArgumentError

    if at != "op":
        from netc.netlist.diagnostics import error

        raise ArgumentError("at", at, error(None, f"at={at!r}: linearize at 'op' (the DC operating point)"))
    system = build_system(circuit)
    return linearization_at(system, operating_point(system), at=at)


def held_linearization(circuit: Circuit):
    """A `netc.compiler.Compilation` of ``circuit``'s small-signal circuit, holding its linearization."""
    from netc.compiler import Compilation

    held = linearize(circuit)
    return Compilation(held.circuit, linearization=held)
