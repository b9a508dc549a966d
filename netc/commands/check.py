"""``netc check FILE``: the diagnostics and a summary of the circuit's topology."""

from __future__ import annotations

import dataclasses
import gc
from collections import Counter

from ._common import add_format_argument, add_netlist_argument, load_circuit, write_json

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run", "summary"]

SUMMARY = "check a netlist: diagnostics and a topology report (nodes, elements, instances, analyses)"
EXAMPLES = [
    "netc check samples/course_first_order_step_rc.cir",
    "netc check samples/opamp_sallen_key_lowpass.cir --format json",
    "cat samples/course_parallel_rlc.cir | netc check -",
]

_ANALYSIS_NAMES = {"Transient": "tran", "AcSweep": "ac", "DcSweep": "dc", "OperatingPoint": "op"}
_SHOWN = 20


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_format_argument(parser)


def _plain(value):
    if dataclasses.is_dataclass(value):
        data = {"type": type(value).__name__.lower()}
        data.update({f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value) if f.name != "span"})
        return data
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


def _element(element) -> dict:
    data = {"name": element.name, "kind": element.kind, "nodes": list(element.nodes), "value": element.value}
    for field in dataclasses.fields(element):
        if field.name not in ("name", "span") and field.name not in data:
            data[field.name] = _plain(getattr(element, field.name))
    if element.span is not None:
        data["source"] = str(element.span)
    return data


def _analysis(analysis) -> dict:
    data = _plain(analysis)
    data["type"] = _ANALYSIS_NAMES[type(analysis).__name__]
    return data


def _card(analysis) -> str:
    """The analysis as a card: ``.tran 1e-06 0.001``, ``.ac dec 10 1 1e+06``."""
    data = _analysis(analysis)
    kind = data.pop("type")
    if kind == "tran":
        words = [data["tstep"], data["tstop"]] + ([data["tstart"]] if data["tstart"] or data["tmax"] else [])
        words += ([data["tmax"]] if data["tmax"] else []) + (["uic"] if data["uic"] else [])
    else:
        words = list(data.values())
    return " ".join([f".{kind}", *(f"{w:g}" if isinstance(w, float) else str(w) for w in words)])


def _listed(names) -> str:
    names = list(names)
    text = ", ".join(names[:_SHOWN])
    return text + (f", ... ({len(names) - _SHOWN} more)" if len(names) > _SHOWN else "")


def summary(circuit) -> str:
    """The text report of ``circuit``'s topology."""
    from netc.netlist.kinds import KIND_NAMED
    from netc.netlist.topology import dc_floating_nodes

    counts = Counter(e.kind for e in circuit.elements)
    kinds = ", ".join(f"{n} {KIND_NAMED[k].singular if n == 1 else KIND_NAMED[k].plural}" for k, n in counts.items())
    lines = [
        f"title: {circuit.title}",
        f"nodes ({len(circuit.nodes)}): {_listed(circuit.nodes)}",
        f"elements ({len(circuit.elements)}): {kinds}",
    ]
    if circuit.instances:
        lines.append(f"subcircuit instances ({len(circuit.instances)}): {_listed(circuit.instances)}")
    lines.append("analyses: " + ("; ".join(_card(a) for a in circuit.analyses) or "none"))
    lines.append(
        "outputs: " + (", ".join(str(s) for s in circuit.outputs) or "every node voltage (no .print/.probe/.save)")
    )
    floating = dc_floating_nodes(circuit)
    if floating:
        lines.append(
            f"no DC path to ground (the operating point is undefined): {'; '.join(_listed(g) for g in floating)}"
        )
    warnings = len(circuit.warnings)
    lines.append(f"{warnings} warning{'s' * (warnings != 1)}, no errors")
    return "\n".join(lines) + "\n"


def run(args, out) -> int:
    # A big netlist makes millions of objects that all live on; the garbage
    # collector's default thresholds walk them again and again. The command
    # (not the library) collects less often while it runs.
    previous = gc.get_threshold()
    gc.set_threshold(100_000, 20, 20)
    try:
        return _report(args, out)
    finally:
        gc.set_threshold(*previous)


def _report(args, out) -> int:
    circuit = load_circuit(args)
    if args.format == "json":
        write_json(
            {
                "title": circuit.title,
                "file": circuit.file,
                "elements": [_element(e) for e in circuit.elements],
                "nodes": list(circuit.nodes),
                "instances": list(circuit.instances),
                "analyses": [_analysis(a) for a in circuit.analyses],
                "outputs": [str(s) for s in circuit.outputs],
                "initial_conditions": {f"v({ic.node})": ic.voltage for ic in circuit.initial_conditions},
                "diagnostics": [d.to_json() for d in circuit.diagnostics],
            },
            out,
        )
    else:
        out.write(summary(circuit))
    return 0
