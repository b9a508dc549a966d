"""Results in the JSON shapes of DESIGN.md, one function per analysis, shared by the CLI and ``netc batch``.

Each ``*_json`` function shapes what the library returned; ``ANALYSES`` maps
an analysis name to the library call plus its shaping, so a batch run and
the single commands can never disagree on a shape.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

__all__ = [
    "compile_json",
    "tf_json",
    "impedance_json",
    "op_json",
    "ac_json",
    "tran_json",
    "twoport_json",
    "thevenin_json",
    "metrics_json",
    "linearized_json",
    "linearized_text",
    "ANALYSES",
]


def compile_json(model) -> dict:
    """``{"title", "states", "inputs", "outputs", "A", "B", "C", "D", "x0", "eliminated", ...}``.

    Raises CircuitError for a model too large for dense JSON (``netc.compiler.exporters.numbers``).
    """
    from netc.compiler.exporters.numbers import check_dense_text

    check_dense_text(model, "json")
    return model.to_json()


def tf_json(functions) -> dict:
    """``{"transfer_functions": [{"input", "output", "num", "den", "zeros", "poles", "gain"}, ...]}``."""
    return {"transfer_functions": [h.to_json() for h in functions]}


def impedance_json(z, node: str, node2: str) -> dict:
    """``{"from", "to", "num", "den", "zeros", "poles", "gain"}``."""
    data = z.to_json()
    return {"from": node, "to": node2, **{k: data[k] for k in ("num", "den", "zeros", "poles", "gain")}}


def op_json(values: Mapping[str, float]) -> dict:
    """``{"v(1)": float, ..., "i(V1)": float, ...}``."""
    return {name: float(value) for name, value in values.items()}


def ac_json(freqs, responses: Mapping) -> dict:
    """``{"freq": [...], "outputs": {SIG: {"re": [...], "im": [...]}}}``; frequencies in Hz."""
    return {
        "freq": [float(f) for f in freqs],
        "outputs": {s: {"re": y.real.tolist(), "im": y.imag.tolist()} for s, y in responses.items()},
    }


def tran_json(time, responses: Mapping, delta: Mapping | None = None) -> dict:
    """``{"time": [...], "outputs": {SIG: [...]}}`` (plus ``"delta"``: impulse weights, when there are any)."""
    data = {"time": [float(t) for t in time], "outputs": {s: y.tolist() for s, y in responses.items()}}
    if delta is not None:
        data["delta"] = dict(delta)
    return data


def twoport_json(twoport) -> dict:
    """``{"params", "matrix": [[F, F], [F, F]], "reciprocal", "passive", ...}``, F as impedance's JSON (+ ``"name"``)."""
    return twoport.to_json()


def thevenin_json(equivalent) -> dict:
    """``{"voc", "zth": F, "isc", "voc_s": F, "yn": F, "notes", ...}``; an infinite or undefined value is null."""
    return equivalent.to_json()


def metrics_json(metrics: Mapping) -> dict:
    """The ``"metrics"`` of tran or ac: the metrics object of the one output, or ``{SIG: metrics}`` for several."""
    shaped = {signal: m.to_json() for signal, m in metrics.items()}
    return next(iter(shaped.values())) if len(shaped) == 1 else shaped


def _note(subject) -> str | None:
    """The linearization note of a circuit with devices or behavioural sources, or of its held compilation."""
    held = getattr(subject, "linearization", None)
    if held is not None:
        return held.note
    from netc.compiler.nonlinear import is_nonlinear
    from netc.netlist.circuit import Circuit

    if not isinstance(subject, Circuit) or not is_nonlinear(subject):
        return None
    from netc.compiler.linearize import NOTE

    return NOTE


def linearized_json(data: dict, subject) -> dict:
    """``data`` with the linearization note added to its ``"notes"`` when ``subject`` is a non-linear circuit."""
    note = _note(subject)
    if note is not None:
        data["notes"] = [*data.get("notes", ()), note]
    return data


def linearized_text(subject) -> str:
    """``"note: linearized at the DC operating point..."`` and a newline for a non-linear circuit, else ``""``."""
    note = _note(subject)
    return "" if note is None else f"note: {note}\n"


def _compile(circuit) -> dict:
    import netc

    return compile_json(netc.compile(circuit))


def _tf(circuit) -> dict:
    import netc

    return linearized_json(tf_json(netc.transfer_functions(circuit)), circuit)


def _op(circuit) -> dict:
    import netc

    return op_json(netc.operating_point(circuit))


def _ac(circuit) -> dict:
    import netc

    return linearized_json(ac_json(*netc.ac(circuit)), circuit)


def _tran(circuit) -> dict:
    import netc

    return tran_json(*netc.transient(circuit))


#: analysis name -> circuit (or its held ``netc.compilation``, which they share) -> its JSON
#: (the netlist's own .ac / .tran lines for ac and tran)
ANALYSES: dict[str, Callable] = {
    "compile": _compile,
    "tf": _tf,
    "op": _op,
    "ac": _ac,
    "tran": _tran,
}
