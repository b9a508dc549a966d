"""``netc impedance FILE NODE [NODE2]``: the impedance seen between two nodes, every source zeroed."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_pade_argument,
    load_circuit,
    warnings_printed,
    write_json,
)
from ._symbolic import add_symbolic_arguments, prepare, symbols_of, transfer_extras, transfer_lines

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "impedance Z(s) (or admittance) between NODE and NODE2 (default ground), independent sources zeroed"
EXAMPLES = [
    "netc impedance samples/degenerate_current_driven_series_rlc.cir 1",
    "netc impedance samples/course_parallel_rlc.cir 1 0 --admittance",
    "netc impedance samples/s0_ex6_3c_rc_cr_ladder.cir 1 --sense 3 --format json",
    "netc impedance samples/s0_ex6_3c_rc_cr_ladder.cir --source V1",
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_pade_argument(parser)
    parser.add_argument("node", metavar="NODE", nargs="?", help="the node the test current enters (or give --source)")
    parser.add_argument("node2", metavar="NODE2", nargs="?", default="0", help="the node it leaves by (default 0)")
    parser.add_argument(
        "--source",
        metavar="SRC",
        help="instead of NODE: the impedance the independent source SRC sees at its terminals, SRC removed",
    )
    parser.add_argument("--admittance", action="store_true", help="give Y(s) = 1/Z(s)")
    parser.add_argument(
        "--sense",
        nargs="+",
        metavar="NODE",
        help="a transfer impedance: the voltage between these nodes (second default 0) per current into NODE",
    )
    add_format_argument(parser)
    add_symbolic_arguments(parser)


def run(args, out) -> int:
    import netc
    from netc.compiler.report import transfer_text
    from netc.console import UsageError
    from netc.results import impedance_json, linearized_json, linearized_text

    if (args.node is None) == (args.source is None):
        raise UsageError("give NODE [NODE2], or --source SRC for the impedance a source sees (not both)")
    if args.source is not None and (args.sense or args.admittance or args.symbolic is not None):
        raise UsageError(
            "--source gives the impedance a source sees; it does not combine with --sense, --admittance or --symbolic"
        )
    circuit = prepare(args, load_circuit(args))
    if args.source is not None:
        z = netc.impedance(circuit, source=args.source)
        node, node2 = circuit.element(args.source).nodes  # the source's terminals
        if args.format == "json":
            write_json(linearized_json(impedance_json(z, node, node2), circuit), out)
        else:
            out.write(linearized_text(circuit) + transfer_text(z))
        return 0
    if args.symbolic is not None and args.admittance:
        raise UsageError("--symbolic gives Z(s); it does not combine with --admittance")
    if args.sense:
        if args.admittance or len(args.sense) > 2:
            raise UsageError("--sense takes one or two nodes and does not combine with --admittance")
        sense = (args.sense + ["0"])[:2]
        z = netc.transfer_impedance(circuit, (args.node, args.node2), tuple(sense))
    elif args.admittance:
        z = netc.admittance(circuit, args.node, args.node2)
    else:
        with warnings_printed():
            z = netc.impedance(circuit, args.node, args.node2)
    symbolic = None
    if args.symbolic is not None:
        sense = (args.sense + ["0"])[:2] if args.sense else None
        symbolic = netc.symbolic_impedance(circuit, args.node, args.node2, sense=sense, symbols=symbols_of(args))
    if args.format == "json":
        data = linearized_json(impedance_json(z, args.node, args.node2), circuit)
        data.update(transfer_extras(symbolic) if symbolic else {})
        write_json(data, out)
    else:
        out.write(linearized_text(circuit) + transfer_text(z) + ("\n" + transfer_lines(symbolic) if symbolic else ""))
    return 0
