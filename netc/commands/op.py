"""``netc op FILE``: the DC operating point, every node voltage and branch current."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, load_circuit, report_warnings, write_json
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "DC operating point: every node voltage and branch current (capacitors open, inductors short)"
EXAMPLES = [
    "netc op samples/course_first_order_step_rc.cir",
    "netc op samples/opamp_inverting.cir --format json",
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_format_argument(parser)
    add_step_arguments(parser)


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import number

    circuit = load_circuit(args)
    if not getattr(args, "_sweeps_warned", False):  # once, not once per step or run
        report_warnings(netc.sweep_warnings(circuit))
        args._sweeps_warned = True
    values = netc.operating_point(circuit)
    if args.format == "json":
        write_json(values, out)
        return 0
    width = max((len(name) for name in values), default=0)
    for name, value in values.items():
        unit = "V" if name.lower().startswith("v(") else "A"
        out.write(f"{name.ljust(width)} = {number(value)} {unit}\n")
    return 0
