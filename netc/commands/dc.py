"""``netc dc FILE``: the DC operating point over the ``.dc`` sweep (or ``--sweep``, and ``--sweep2`` outside it)."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_output_argument,
    add_plot_argument,
    load_deck,
    plot,
    write_json,
)
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run", "unit"]

SUMMARY = "DC sweep: every output's operating point as a source, a resistor, TEMP or a .param is swept"
EXAMPLES = [
    'netc dc samples/opamp_inverting.cir --sweep "V1 -1 1 0.1"',
    'netc dc samples/opamp_inverting.cir --sweep "V1 0 1 0.5" --sweep2 "R2 10k 30k 10k" --format json',
]

_SWEEP_HELP = (
    "NAME START STOP STEP: NAME is an independent source (its DC value), a resistor (its resistance), "
    "TEMP (degrees C) or a .param (netc's extension; also written param NAME ...)"
)


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_output_argument(parser)
    parser.add_argument("--sweep", metavar='"NAME START STOP STEP"',
                        help=_SWEEP_HELP + ", e.g. \"V1 0 5 0.1\" (default: the netlist's .dc line)")  # fmt: skip
    parser.add_argument("--sweep2", metavar='"NAME START STOP STEP"',
                        help="an outer sweep: the whole --sweep runs at each of its values")  # fmt: skip
    add_format_argument(parser, choices=("text", "json", "csv"))
    add_plot_argument(parser, "the outputs against the swept value")
    add_step_arguments(parser)


def unit(name: str, kind: str) -> str:
    """The unit of a swept quantity: V or A for a source, ohm for a resistor, degrees C for TEMP."""
    if kind == "source":
        return "V" if name[:1].lower() == "v" else "A"
    return {"resistor": "ohm", "temp": "degC"}.get(kind, "")


def _signal_unit(name: str) -> str:
    """V or A, dB for a ``vdb``/``idb`` form, rad for ``vp``/``ip``."""
    form = name[1 : name.index("(")].lower()
    return {"db": "dB", "p": "rad"}.get(form, "V" if name[:1].lower() == "v" else "A")


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import number
    from netc.console import UsageError
    from netc.results import dc_json

    if args.sweep2 and not args.sweep:
        raise UsageError("--sweep2 needs --sweep (the inner sweep)")
    subject = load_deck(args)
    try:
        result = netc.dc_sweep(subject, sweep=args.sweep, sweep2=args.sweep2, outputs=args.output)
    except ValueError as exc:
        raise UsageError(f"--sweep: {exc}") from None
    sweep, outer = result.sweep, result.sweep.sweep2
    if args.plot:
        from netc.plots import sweep_plot

        label = f"{sweep.source} [{unit(sweep.source, sweep.kind)}]"
        plot(sweep_plot, result.values, result.outputs, args.plot, label, title=subject.base.title)
    if args.format == "json":
        write_json(dc_json(result), out)
        return 0
    names = list(result.outputs)
    header = ([outer.source] if outer else []) + [sweep.source] + names
    rows = []
    for j, value2 in enumerate(result.values2 if outer else [None]):
        for k, value in enumerate(result.values):
            row = [value2] if outer else []
            row += [value] + [float(y[j, k] if outer else y[k]) for y in result.outputs.values()]
            rows.append(row)
    if args.format == "csv":
        import csv
        import io

        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerow(header)
        writer.writerows([repr(float(v)) for v in row] for row in rows)
        out.write(text.getvalue())
        return 0
    from .ac import table

    units = ([unit(outer.source, outer.kind)] if outer else []) + [unit(sweep.source, sweep.kind)]
    units += [_signal_unit(n) for n in names]
    titles = [f"{h} [{u}]" if u else h for h, u in zip(header, units)]
    out.write(table(titles, [[number(v) for v in row] for row in rows]))
    return 0
