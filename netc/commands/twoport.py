"""``netc twoport FILE --port1 A B --port2 C D``: the two-port parameters between two ports, each entry an H(s)."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, load_circuit, write_json

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "two-port parameters (z, y, h, g, abcd or s) between two ports, with reciprocity and passivity"
EXAMPLES = [
    "netc twoport samples/s0_ex6_3c_rc_cr_ladder.cir --port1 1 0 --port2 3 0",
    "netc twoport samples/s0_ex6_3c_rc_cr_ladder.cir --port1 1 0 --port2 3 0 --params abcd",
    "netc twoport samples/s0_ex6_3c_rc_cr_ladder.cir --port1 1 0 --port2 3 0 --params s --z0 75 --format json",
]

PARAMS_HELP = (
    "z: [V1, V2] = Z [I1, I2]; y: [I1, I2] = Y [V1, V2]; h: [V1, I2] = H [I1, V2]; g: [I1, V2] = G [V1, I2]; "
    "abcd: [V1, I1] = T [V2, -I2]; s: scattering parameters for the reference resistance --z0 (default z)"
)


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    parser.add_argument("--port1", nargs=2, required=True, metavar=("A", "B"), help="port 1: its current enters at A")
    parser.add_argument("--port2", nargs=2, required=True, metavar=("C", "D"), help="port 2: its current enters at C")
    parser.add_argument("--params", choices=("z", "y", "h", "g", "abcd", "s"), default="z", help=PARAMS_HELP)
    parser.add_argument(
        "--z0", default="50", metavar="OHM", help="reference resistance of --params s [ohm] (default 50)"
    )
    add_format_argument(parser)


def run(args, out) -> int:
    import netc
    from netc.compiler.report.course import twoport_text
    from netc.console import UsageError
    from netc.netlist.values import read_number
    from netc.results import twoport_json

    z0 = read_number(args.z0)
    if z0 is None or not z0.value > 0:
        raise UsageError(f"--z0 {args.z0!r}: give a positive resistance, e.g. 50 or 1k")
    circuit = load_circuit(args)
    twoport = netc.twoport(circuit, args.port1, args.port2, args.params, z0=z0.value)
    if args.format == "json":
        write_json(twoport_json(twoport), out)
    else:
        out.write(twoport_text(twoport, circuit.title))
    return 0
