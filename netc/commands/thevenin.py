"""``netc thevenin FILE NODE [NODE2]``: the Thévenin and Norton equivalents seen between two nodes."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, load_circuit, write_json

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "Thévenin and Norton equivalents between NODE and NODE2 (default ground): Voc, Zth(s), Isc"
EXAMPLES = [
    "netc thevenin samples/s2_ex1_8_three_resistor_rlc.cir 2",
    "netc thevenin samples/course_first_order_step_rc.cir 2 --format json",
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    parser.add_argument("node", metavar="NODE", help="the port's first node (Voc = v(NODE) - v(NODE2))")
    parser.add_argument("node2", metavar="NODE2", nargs="?", default="0", help="its second node (default 0)")
    add_format_argument(parser)


def run(args, out) -> int:
    import netc
    from netc.compiler.report.course import thevenin_text
    from netc.results import thevenin_json

    circuit = load_circuit(args)
    equivalent = netc.thevenin(circuit, args.node, args.node2)
    if args.format == "json":
        write_json(thevenin_json(equivalent), out)
    else:
        out.write(thevenin_text(equivalent, circuit.title))
    return 0
