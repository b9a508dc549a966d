"""``netc sens FILE``: the sensitivity of one output to every element value (ngspice's ``.sens``), DC or AC."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, load_circuit, write_json
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "sensitivity analysis (.sens): d(output)/d(value) for every element, at DC or over an AC sweep"
EXAMPLES = [
    'netc sens samples/course_first_order_step_rc.cir --output "v(2)"',
    'netc sens samples/course_first_order_step_rc.cir --output "v(2)" --ac "dec 1 1 1e3" --format json',
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    parser.add_argument(
        "--output", metavar="SIG", help="v(NODE), v(NODE,REF) or i(ELEMENT) (default: the .sens card's)"
    )
    parser.add_argument(
        "--ac",
        metavar='"KIND POINTS FSTART FSTOP"',
        help='AC sensitivities over a sweep, e.g. "dec 10 1 1e6" (default: the sweep of the .sens card, else DC)',
    )
    add_format_argument(parser)
    add_step_arguments(parser)


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import number

    from .ac import read_sweep, table

    circuit = load_circuit(args)
    ac = read_sweep(args.ac) if args.ac else None
    result = netc.sensitivity(circuit, args.output, ac=ac)
    if args.format == "json":
        write_json(result.to_json(), out)
        return 0
    if result.freq is None:
        rows = sorted(result.sensitivities.items(), key=lambda item: -abs(item[1]))
        out.write(f"DC sensitivities of {result.output}, largest first:\n")
        out.write(table(["element", f"d {result.output}/d value"], [[name, number(d)] for name, d in rows]))
        return 0
    names = list(result.sensitivities)
    header = ["freq [Hz]"] + [f"|d/d {name}|" for name in names]
    rows = [
        [number(f)] + [number(abs(result.sensitivities[name][k])) for name in names] for k, f in enumerate(result.freq)
    ]
    out.write(f"AC sensitivities of {result.output} (magnitudes; --format json for re, im):\n")
    out.write(table(header, rows))
    return 0
