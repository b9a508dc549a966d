"""``.meas`` cards of a netlist measured on its tran, ac or dc results (``netc.measure``)."""

from __future__ import annotations

from netc.located import located
from netc.netlist.circuit import Circuit

__all__ = ["measure"]


def measure(subject, analysis: str, *, tstep: float | None = None, tstop: float | None = None,
            uic: bool | None = None, sweep=None, sweep2=None) -> dict[str, float]:  # fmt: skip
    """Every ``.meas`` card of ``analysis`` (``"tran"``, ``"ac"`` or ``"dc"``), by name, in card order.

    ``subject`` is a circuit or a ``netc.deck`` (a dc sweep of TEMP or a
    parameter needs the deck). The analysis runs as its command would: the
    netlist's own line unless ``tstep``/``tstop``/``uic`` (tran), ``sweep`` (ac: as
    ``netc.ac`` takes it; dc: as ``netc.dc_sweep``) or ``sweep2`` say
    otherwise. A measurement that finds nothing is NaN. A nested dc sweep
    is measured as ngspice 39 measures it: over every outer value, one
    inner sweep after another (`_swept`).

    Examples
    --------
    >>> import netc
    >>> ckt = netc.parse("rc\\nV1 1 0 AC 1\\nR1 1 2 1k\\nC1 2 0 1u\\n.ac dec 100 10 10k\\n"
    ...                  ".meas ac f3db WHEN vdb(2)=-3.0103\\n")
    >>> round(netc.measure(ckt, "ac")["f3db"], 1)  # 1/(2 pi R C)
    159.2
    """
    circuit = subject if isinstance(subject, Circuit) else subject.base
    return _measure(circuit, subject, analysis, (tstep, tstop, uic), sweep, sweep2)


@located(linearize=False)  # each analysis takes the circuit as its command does: tran and dc the non-linear one
def _measure(circuit: Circuit, subject, analysis, times, sweep, sweep2) -> dict[str, float]:
    import numpy as np

    import netc
    from netc.solvers.measure import measure as _measure_card
    from netc.vector_forms import canonical_name

    cards = [card for card in circuit.measures if card.analysis == analysis]
    if not cards:
        return {}
    signals = []
    for card in cards:
        conditions = [c for c in (card.condition, card.target) if c is not None]
        signals += [s for s in [card.signal, *(c.signal for c in conditions), *(c.signal2 for c in conditions)] if s]
    names = {signal: canonical_name(circuit, signal) for signal in signals}
    wanted = list(dict.fromkeys(names.values()))
    starts = None
    if analysis == "tran":
        tstep, tstop, uic = times
        x, responses = netc.transient(circuit, tstep=tstep, tstop=tstop, uic=uic, outputs=wanted)[:2]
    elif analysis == "ac":
        x, responses = netc.ac(circuit, outputs=wanted, sweep=sweep)
    else:
        result = netc.dc_sweep(subject, sweep=sweep, sweep2=sweep2, outputs=wanted)
        x, responses, starts = _swept(result)

    def read(signal):
        return np.real(np.asarray(responses[names[signal]]))

    results: dict[str, float] = {}
    for card in cards:
        results[card.name] = (
            _parameter(card, results) if card.kind == "param" else _measure_card(card, x, read, starts=starts)
        )
    return results


def _swept(result):
    """The scale, responses and inner sweeps' first samples a dc measurement reads: every outer value in turn.

    ngspice 39 keeps a nested sweep as one vector, the inner sweep run again at
    each outer value, over a scale that is the inner value (it jumps back at
    each new outer value), and measures that whole vector: a MAX is the
    largest over every outer value, a WHEN the first crossing in that order,
    an INTEG the trapezoids of the whole path, the jumps back included (and
    crossings counted as `netc.solvers.measure.measure` says of ``starts``).
    """
    import numpy as np

    outputs = {k: np.asarray(v) for k, v in result.outputs.items()}
    if result.values2 is None:
        return result.values, outputs, [0]
    inner, repeats = len(result.values), len(result.values2)
    starts = list(range(0, inner * repeats, inner))
    return np.tile(result.values, repeats), {k: v.reshape(-1) for k, v in outputs.items()}, starts


def _parameter(card, results: dict[str, float]) -> float:
    """A ``PARAM=`` measurement: its expression of the measurements above it (NaN when it cannot be evaluated)."""
    import math

    from netc.netlist.diagnostics import NetlistError
    from netc.netlist.expressions import evaluate

    known = {name.lower(): value for name, value in results.items() if not math.isnan(value)}
    try:
        return evaluate(card.expression, known.get)
    except NetlistError:
        return math.nan
