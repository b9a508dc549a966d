"""``netc op FILE``: the DC operating point, every node voltage and branch current, and each device's bias."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, load_circuit, report_warnings, write_json
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "DC operating point: every node voltage and branch current (capacitors open, inductors short), and each device's bias"
EXAMPLES = [
    "netc op samples/course_first_order_step_rc.cir",
    "netc op samples/opamp_inverting.cir --format json",
    "netc op samples/nonlinear/ce_amplifier.cir",
]

#: the unit of a device vector, by its name's first letter
_UNITS = {"i": "A", "g": "S", "c": "F", "v": "V", "q": "C"}
#: each device kind's name in the table
_KINDS = {"diode": "diode", "bjt": "BJT", "mosfet": "MOSFET", "jfet": "JFET"}


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_format_argument(parser)
    add_step_arguments(parser)


@stepped
def run(args, out) -> int:
    import netc

    circuit = load_circuit(args)
    if not getattr(args, "_sweeps_warned", False):  # once, not once per step or run
        report_warnings(netc.sweep_warnings(circuit))
        args._sweeps_warned = True
    values = netc.operating_point(circuit)
    report_warnings(getattr(values, "diagnostics", ()))
    if args.format == "json":
        write_json(values, out)
        return 0
    out.write(_text(values))
    return 0


def _text(values) -> str:
    """The signals, one per line, then a block per device: its region, terminal currents and small-signal parameters."""
    from netc.compiler.report import number

    signals = {name: value for name, value in values.items() if not name.startswith("@")}
    width = max((len(name) for name in signals), default=0)
    lines = []
    for name, value in signals.items():
        unit = "V" if name.lower().startswith("v(") else "A"
        lines.append(f"{name.ljust(width)} = {number(value)} {unit}")
    devices = getattr(values, "devices", ())
    if devices:
        lines += ["", "devices:"]
    for device in devices:
        lines.append(f"  {device.name} ({_KINDS[device.kind]}, model {device.model}): {device.region}")
        currents = ", ".join(f"{terminal} {number(current)} A" for terminal, current in device.currents.items())
        lines.append(f"    currents into the terminals: {currents}")
        parameters = ", ".join(
            f"{key} = {number(value)} {_UNITS.get(key[0], '')}".rstrip() for key, value in device.reported.items()
        )
        lines.append(f"    {parameters}")
    return "\n".join(lines) + "\n"
