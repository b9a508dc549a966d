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
    at : ``"op"``: the DC operating point, where ngspice's ``.ac`` linearizes;
        ``"ic"``: the state ``.ic``/``IC=`` give (capacitor voltages; the rest
        of the circuit settled around them), usually no equilibrium
        (`netc.compiler.linearize.affine`)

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

    if at not in ("op", "ic"):
        from netc.netlist.diagnostics import error

        raise ArgumentError("at", at, error(None, f"at={at!r}: linearize at 'op' (the DC operating point) or 'ic'"))
    system = build_system(circuit)
    if at == "op":
        return linearization_at(system, operating_point(system))
    held = operating_point(build_system(_held_at_ic(circuit)))
    return linearization_at(system, {name: held[name] for name in system.unknowns}, at="ic")


def _held_at_ic(circuit: Circuit) -> Circuit:
    """``circuit`` with every ``.ic`` node and every capacitor's ``IC=`` held by a voltage source (``V#ic.<name>``).

    Its DC solution is the point the ``.ic`` state fixes: the capacitors at
    their initial voltages, everything else settled around them.

    Raises
    ------
    CircuitError
        When the circuit gives no initial state.
    """
    import dataclasses

    from netc.netlist import elements as el
    from netc.netlist.circuit import GROUND
    from netc.netlist.diagnostics import CircuitError

    held = [el.VoltageSource(f"V#ic.{ic.node}", ic.node, GROUND, dc=ic.voltage, span=ic.span)
            for ic in circuit.initial_conditions]  # fmt: skip
    held += [el.VoltageSource(f"V#ic.{e.name}", e.n_pos, e.n_neg, dc=e.ic, span=e.span)
             for e in circuit.elements if isinstance(e, el.Capacitor) and e.ic is not None]  # fmt: skip
    if not held:
        raise CircuitError.at(
            None, "--at ic: the netlist gives no initial state", "add .ic v(NODE)=VALUE or IC= on a capacitor"
        )
    return dataclasses.replace(circuit, elements=circuit.elements + tuple(held), initial_conditions=(), nodesets=())


def held_linearization(circuit: Circuit, *, at: str = "op"):
    """A `netc.compiler.Compilation` of ``circuit``'s small-signal circuit, holding its linearization."""
    from netc.compiler import Compilation

    held = linearize(circuit, at=at)
    return Compilation(held.circuit, linearization=held)
