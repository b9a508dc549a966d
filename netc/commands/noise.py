"""``netc noise FILE``: output and input-referred noise, each element's contribution and the integrated totals."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, load_circuit, write_json
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "noise analysis (.noise): output and input-referred noise spectra, contributions and totals"
EXAMPLES = [
    'netc noise samples/course_first_order_step_rc.cir --output "v(2)" --input V1 --sweep "dec 10 1 1e5"',
    "netc noise amplifier.cir --format json",
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    parser.add_argument("--output", metavar="SIG", help="v(NODE) or v(NODE,REF) (default: the .noise card's)")
    parser.add_argument(
        "--input", metavar="SRC", help="the source the input-referred noise refers to (default: the .noise card's)"
    )
    parser.add_argument(
        "--sweep",
        metavar='"KIND POINTS FSTART FSTOP"',
        help='dec|oct|lin, points, start and stop [Hz], e.g. "dec 10 1 1e6" (default: the .noise card\'s)',
    )
    add_format_argument(parser)
    add_step_arguments(parser)


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import number

    from .ac import read_sweep, table

    circuit = load_circuit(args)
    sweep = read_sweep(args.sweep) if args.sweep else None
    result = netc.noise(circuit, args.output, args.input, sweep=sweep)
    if args.format == "json":
        write_json(result.to_json(arrays=True), out)
        return 0
    names = list(result.contributions)
    header = ["freq [Hz]", "onoise [V/rtHz]", "inoise [/rtHz]"] + [f"{name} [V^2/Hz]" for name in names]
    rows = [
        [number(f), number(result.onoise[k]), number(result.inoise[k])]
        + [number(result.contributions[name][k]) for name in names]
        for k, f in enumerate(result.freq)
    ]
    out.write(table(header, rows))
    out.write(f"onoise_total = {number(result.onoise_total)} V rms\n")
    out.write(f"inoise_total = {number(result.inoise_total)} (V or A) rms, referred to the input\n")
    ranked = sorted(result.contribution_totals.items(), key=lambda item: -item[1])
    for name, total in ranked:
        out.write(f"  {name}: {number(total)} V rms\n")
    return 0
