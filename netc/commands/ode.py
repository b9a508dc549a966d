"""``netc ode FILE``: the differential equation Q(D) y = P(D) x of one output and one input, with y's values at 0-."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_pade_argument,
    load_circuit,
    report_warnings,
    write_json,
)
from ._symbolic import add_symbolic_arguments, prepare, symbols_of

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = (
    "the input-output differential equation Q(D) y = P(D) x, its initial values y(0-), y'(0-), ... and cancellations"
)
EXAMPLES = [
    "netc ode samples/course_series_rlc_ic_vc.cir",
    "netc ode samples/course_series_rlc_ic_current.cir --format json",
    'netc ode samples/s1_ex1_11_rrlc_cancellation.cir --input V1 --output "i(R2)"',
    'netc ode samples/degenerate_cap_across_source.cir --output "i(C1)"   # improper: deg P > deg Q',
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_pade_argument(parser)
    parser.add_argument("--input", metavar="SRC", help="the independent source x (default: the only one)")
    parser.add_argument(
        "--output",
        metavar="SIG",
        help="the signal y: v(NODE), v(NODE1,NODE2) or i(ELEMENT) (default: the only .print/.probe signal)",
    )
    add_format_argument(parser)
    add_symbolic_arguments(parser)


def run(args, out) -> int:
    import netc
    from netc.compiler.report import ode_text
    from netc.results import linearized_json, linearized_text

    circuit = prepare(args, load_circuit(args))
    equation = netc.ode(circuit, input=args.input, output=args.output)
    report_warnings(equation.diagnostics)
    symbolic = None
    if args.symbolic is not None:
        symbolic = netc.symbolic_ode(circuit, input=args.input, output=args.output, symbols=symbols_of(args))[1]
    if args.format == "json":
        data = {**equation.to_json(), **({"symbolic": symbolic.to_json()} if symbolic else {})}
        write_json(linearized_json(data, circuit), out)
    else:
        out.write(
            linearized_text(circuit) + ode_text(equation) + (f"in letters: {symbolic.text()}\n" if symbolic else "")
        )
    return 0
