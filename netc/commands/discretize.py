"""``netc discretize FILE --ts T --method M``: a discrete-time model or transfer function and its difference equation."""

from __future__ import annotations

from ._common import add_format_argument, add_netlist_argument, add_output_argument, load_circuit, write_json

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "discretize: zoh, foh, tustin/bilinear, forward/backward Euler, matched, impulse invariance"
EXAMPLES = [
    "netc discretize samples/course_first_order_step_rc.cir --ts 1m --method zoh",
    'netc discretize samples/opamp_sallen_key_lowpass.cir --ts 10u --method tustin --input V1 --output "v(out)"',
    'netc discretize samples/opamp_sallen_key_lowpass.cir --ts 10u --method tustin --prewarp 6283 --input V1 --output "v(out)"',
]

_METHODS = ("zoh", "foh", "tustin", "bilinear", "forward_euler", "backward_euler", "matched", "impulse")


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    parser.add_argument("--ts", metavar="T", required=True, help="sample time [s], SPICE suffixes allowed")
    parser.add_argument("--method", required=True, choices=_METHODS, help="discretization method")
    parser.add_argument("--input", metavar="SRC", help="with --output: discretize that one transfer function")
    add_output_argument(parser)
    parser.add_argument("--prewarp", metavar="W", help="tustin only: the frequency [rad/s] the map makes exact")
    add_format_argument(parser)


def run(args, out) -> int:
    import netc
    from netc.compiler.report import difference_equation, discrete_model_text, discrete_transfer_text
    from netc.console import UsageError
    from netc.netlist.values import read_number
    from netc.results import linearized_json, linearized_text

    from .tran import read_time

    circuit = load_circuit(args)
    ts = read_time("--ts", args.ts)
    prewarp = None
    if args.prewarp is not None:
        reading = read_number(args.prewarp)
        if reading is None:
            raise UsageError(f"--prewarp {args.prewarp!r}: give a frequency in rad/s")
        prewarp = reading.value
    if args.input is not None or args.method == "matched":
        if args.output is not None and len(args.output) != 1:
            raise UsageError("a transfer function has one output: give --output once")
        output = args.output[0] if args.output else None
        h, numd, dend = netc.discretize_transfer(
            circuit, ts, args.method, input=args.input, output=output, prewarp=prewarp
        )
        equation = difference_equation(numd, dend, output=h.output, input=h.input)
        if args.format == "json":
            write_json(
                linearized_json(
                    {
                        "ts": ts,
                        "method": args.method,
                        "input": h.input,
                        "output": h.output,
                        "num": numd.tolist(),
                        "den": dend.tolist(),
                        "difference_equation": equation,
                    },
                    circuit,
                ),
                out,
            )
            return 0
        out.write(linearized_text(circuit) + discrete_transfer_text(h, numd, dend, ts, args.method))
        return 0
    model = netc.discretize(circuit, ts, args.method, outputs=args.output, prewarp=prewarp)
    if args.format == "json":
        write_json(linearized_json(model.to_json(), circuit), out)
        return 0
    out.write(linearized_text(circuit) + discrete_model_text(model))
    return 0
