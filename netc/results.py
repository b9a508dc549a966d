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
    "dc_json",
    "run_statistics",
    "run_yield",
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


def _values(values, arrays: bool):
    """A response's values as a list, or (``arrays``) as a float64 array for ``json_text`` to write at C speed."""
    import numpy as np

    values = np.ascontiguousarray(values, dtype=float)
    return values if arrays else values.tolist()


def ac_json(freqs, responses: Mapping, *, arrays: bool = False) -> dict:
    """``{"freq": [...], "outputs": {SIG: {"re": [...], "im": [...]}}}``; frequencies in Hz. With ``arrays``,
    the lists are numpy arrays, which the command line's writer encodes by orjson."""
    return {
        "freq": _values(freqs, arrays),
        "outputs": {s: {"re": _values(y.real, arrays), "im": _values(y.imag, arrays)} for s, y in responses.items()},
    }


def tran_json(time, responses: Mapping, delta: Mapping | None = None, *, arrays: bool = False) -> dict:
    """``{"time": [...], "outputs": {SIG: [...]}}`` (plus ``"delta"``: impulse weights, when there are any);
    ``arrays`` as `ac_json`'s."""
    data = {"time": _values(time, arrays), "outputs": {s: _values(y, arrays) for s, y in responses.items()}}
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
    from netc.netlist.circuit import Circuit

    if not isinstance(subject, Circuit) or not subject.nonlinear:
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


def dc_json(result) -> dict:
    """``{"sweep": {"name", "values"}, "sweep2"?: {...}, "outputs": {SIG: [...]}}``; two sweeps: SIG -> one list per outer value."""
    data = {"sweep": {"name": result.sweep.source, "values": result.values.tolist()}}
    if result.values2 is not None:
        data["sweep2"] = {"name": result.sweep.sweep2.source, "values": result.values2.tolist()}
    data["outputs"] = {s: y.tolist() for s, y in result.outputs.items()}
    return data


def run_statistics(runs: list[dict]) -> dict:
    """Per measurement (or, for op, per signal): ``{"mean", "std", "min", "max", "count"}`` over the runs.

    The measurements of ``"measurements"`` when the runs have them, else every number at
    the top level of a run's JSON; ``std`` is the sample standard deviation (n - 1);
    runs where a measurement failed (null) are left out of its figures.
    """
    import math
    import statistics

    def numbers(run: dict) -> dict:
        source = run.get("measurements", run)
        return {k: v for k, v in source.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}

    names = list(dict.fromkeys(name for run in runs for name in numbers(run)))
    figures = {}
    for name in names:
        values = [v for run in runs if (v := numbers(run).get(name)) is not None and math.isfinite(v)]
        figures[name] = {
            "mean": statistics.fmean(values) if values else None,
            "std": statistics.stdev(values) if len(values) > 1 else None,
            "min": min(values, default=None),
            "max": max(values, default=None),
            "count": len(values),
        }
    return figures


def run_yield(runs: list[dict], limits: list[tuple[str, float, float]]) -> float:
    """The fraction of runs whose every limited measurement (or op signal) lies in its [lo, hi] (a failed one: out)."""

    def passes(run: dict) -> bool:
        source = run.get("measurements", run)
        return all(isinstance(v := source.get(name), (int, float)) and lo <= v <= hi for name, lo, hi in limits)

    return sum(map(passes, runs)) / len(runs) if runs else 0.0


def _source(held):
    """The circuit itself behind a held compilation: a non-linear circuit, not its small-signal circuit."""
    from netc.located import circuit_of

    linearization = getattr(held, "linearization", None)
    return linearization.source if linearization is not None else circuit_of(held)


def _measured(data: dict, held, analysis: str) -> dict:
    """``data`` with ``"measurements"`` when the netlist has ``.meas`` cards of ``analysis``, as the single command adds."""
    import netc

    circuit = _source(held)
    if any(card.analysis == analysis for card in circuit.measures):
        data["measurements"] = netc.measure(circuit, analysis)
    return data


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

    return _measured(linearized_json(ac_json(*netc.ac(circuit)), circuit), circuit, "ac")


def _tran(circuit) -> dict:
    import netc

    return _measured(tran_json(*netc.transient(circuit)), circuit, "tran")


def _dc(held) -> dict:
    import netc

    return _measured(dc_json(netc.dc_sweep(_source(held))), held, "dc")


def _noise(held) -> dict:
    import netc

    return netc.noise(_source(held)).to_json()


def _sens(held) -> dict:
    import netc

    return netc.sensitivity(_source(held)).to_json()


#: analysis name -> circuit (or its held ``netc.compilation``, which they share) -> its JSON
#: (the netlist's own .ac, .tran, .dc, .noise and .sens lines; ac, tran and dc add their .meas results)
ANALYSES: dict[str, Callable] = {
    "compile": _compile,
    "tf": _tf,
    "op": _op,
    "ac": _ac,
    "tran": _tran,
    "dc": _dc,
    "noise": _noise,
    "sens": _sens,
}
