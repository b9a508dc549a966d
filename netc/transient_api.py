"""``netc.transient``: time responses of a circuit, by the path its elements call for.

A circuit with devices or behavioural sources is simulated itself
(``netc.solvers.ntran``), beside its linearization on request; one with
transmission lines by the method of characteristics
(``netc.solvers.delayed_tran``); a linear one through its model: the exact
hold of a small state-space model, or Radau IIA on the sparse descriptor
(``netc.solvers.transient``).
"""

from __future__ import annotations

from collections.abc import Sequence

from netc.netlist.circuit import Transient
from netc.netlist.diagnostics import CircuitError, error

from .located import circuit_of, in_time, issued, located

__all__ = ["transient"]


@located(linearize=False)
def transient(
    subject,
    *,
    tstep: float | None = None,
    tstop: float | None = None,
    tstart: float | None = None,
    tmax: float | None = None,
    uic: bool | None = None,
    outputs: Sequence[str] | None = None,
    linearized: bool = False,
):
    """Time responses on the ``tstep`` grid (default: the netlist's ``.tran`` line).

    Returns ``(time, {signal: ndarray})``. A circuit with devices or
    behavioural sources is simulated itself (`netc.solvers.ntran`); a linear
    one through its model (`netc.solvers.transient`). With ``linearized``
    (non-linear circuits only) it returns ``(time, responses, linearized)``:
    ``linearized`` the same signals from the small-signal model at the DC
    operating point driven by the sources' deviations from their DC values,
    the operating point added back (`netc.solvers.ntran.linearized`).
    """
    held = getattr(subject, "linearization", None)
    if held is not None:  # the non-linear circuit itself, not its small-signal model
        subject = held.source
    card = circuit_of(subject).analysis(Transient)
    if card is None and (tstep is None or tstop is None):
        raise CircuitError.at(None, "the netlist has no .tran line", "give --tstep and --tstop")
    tstep = tstep if tstep is not None else card.tstep
    tstop = tstop if tstop is not None else card.tstop
    tstart = tstart if tstart is not None else (card.tstart if card else 0.0)
    tmax = tmax if tmax is not None else (card.tmax if card else None)
    uic = uic if uic is not None else (card.uic if card else False)
    grid = {"tstep": tstep, "tstop": tstop, "tstart": tstart, "tmax": tmax, "uic": uic}
    if linearized:
        return _beside_linearization(circuit_of(subject), grid, outputs)
    if circuit_of(subject).nonlinear:  # devices or behavioural sources: the circuit itself in time
        from netc.solvers.ntran import transient as _nonlinear

        return _nonlinear(circuit_of(subject), outputs=outputs, **grid)
    from netc.compiler.mna.delays import has_lines
    from netc.solvers.transient import transient as _transient
    from netc.vector_forms import with_forms

    runs = []

    def run(signals):
        if has_lines(circuit_of(subject)):  # the method of characteristics, on the circuit's own equations
            runs.append(_line_transient(circuit_of(subject), signals, tstep=tstep, tstop=tstop, tstart=tstart,
                                        tmax=tmax, uic=uic))  # fmt: skip
            return runs[-1][1]
        model = _transient_model(subject, signals)
        if hasattr(model, "diagnostics") and not runs:
            issued(model)
        runs.append(_transient(model, tstep=tstep, tstop=tstop, tstart=tstart, tmax=tmax, uic=uic))
        return runs[-1][1]

    formed = with_forms(circuit_of(subject), outputs, run)
    if formed is None:
        run(outputs)
        return runs[-1]
    return (runs[-1][0], formed, *runs[-1][2:])  # vector forms of the responses (netc.vector_forms)


def _beside_linearization(circuit, grid: dict, outputs):
    """The non-linear transient and the linearized one (deviations added back to the operating point)."""
    from netc.solvers.ntran import transient as _nonlinear
    from netc.solvers.ntran.linearized import deviation_circuit, operating_outputs

    from .arguments import ArgumentError
    from .linearize_api import linearize

    if not circuit.nonlinear:
        message = "the circuit has no devices or behavioural sources: it is its own linearization"
        raise ArgumentError("linearized", "True", error(None, message))
    time, responses = _nonlinear(circuit, outputs=outputs, **grid)
    held = linearize(circuit)
    at = operating_outputs(held, list(responses))
    _, deviations = transient(deviation_circuit(held), outputs=list(at), **grid)
    return time, responses, {signal: at[signal] + deviations[signal] for signal in at}


def _line_transient(circuit, outputs, *, tstep, tstop, tstart, tmax, uic):
    """The transient of a circuit with transmission lines (`netc.solvers.delayed_tran`)."""
    from netc.compiler.mna.delays import assemble_delayed, line_waves
    from netc.netlist import elements as el
    from netc.solvers.delayed_tran import delayed_transient

    delayed = assemble_delayed(circuit, outputs=outputs)
    node_ic = {ic.node: ic.voltage for ic in circuit.initial_conditions}
    unknown_ic = {f"i({e.name})": e.ic for e in circuit.elements if type(e) is el.Inductor and e.ic is not None}
    for e in circuit.elements:  # a grounded capacitor's IC= is its node's voltage
        if type(e) is el.Capacitor and e.ic is not None and "0" in (e.n_pos, e.n_neg):
            node, sign = (e.n_pos, 1.0) if e.n_neg == "0" else (e.n_neg, -1.0)
            unknown_ic[f"v({node})"] = sign * e.ic
    return delayed_transient(delayed, tstep=tstep, tstop=tstop, tstart=tstart, tmax=tmax, uic=uic, node_ic=node_ic,
                             line_ic=line_waves(circuit, delayed), unknown_ic=unknown_ic)  # fmt: skip


def _transient_model(subject, outputs):
    """A state-space model for circuits small enough for matrix exponentials, else the descriptor."""
    from netc.compiler import build_descriptor, compile_model, is_small

    subject, outputs = in_time(subject, outputs)  # the transient uses R, not a resistor's ac= value
    circuit = circuit_of(subject)
    if is_small(circuit):
        return compile_model(subject, outputs=outputs)
    return build_descriptor(circuit, outputs=outputs)
