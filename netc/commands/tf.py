"""``netc tf FILE``: transfer functions H(s) for every (input, output) pair."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_output_argument,
    add_plot_argument,
    load_circuit,
    plot,
    report_warnings,
    write_json,
)
from ._steps import add_step_arguments, stepped
from ._symbolic import add_symbolic_arguments, prepare, symbols_of, transfer_extras, transfer_lines

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "transfer functions H(s): fraction, factored form, poles, zeros, DC gain, stability"
EXAMPLES = [
    "netc tf samples/course_series_rlc_ic_vc.cir",
    'netc tf samples/opamp_sallen_key_lowpass.cir --input V1 --output "v(out)"',
    "netc tf samples/course_critically_damped_rlc.cir --format json",
    "netc tf samples/opamp_mfb_bandpass.cir --plot poles.png",
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    parser.add_argument(
        "--input", action="append", metavar="SRC", help="an independent source (default: all); repeat for more"
    )
    add_output_argument(parser)
    add_format_argument(parser)
    add_plot_argument(parser, "a pole-zero map")
    add_symbolic_arguments(parser)
    add_step_arguments(parser)


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import transfer_text
    from netc.results import tf_json

    circuit = prepare(args, load_circuit(args))
    functions = netc.transfer_functions(circuit, inputs=args.input, outputs=args.output)
    symbolic = None
    if args.symbolic is not None:
        symbolic = netc.symbolic_transfer_functions(circuit, args.input, args.output, symbols=symbols_of(args))
    report_warnings(functions.diagnostics)
    if args.plot:
        from netc.plots import pole_zero_map

        plot(pole_zero_map, functions, args.plot, title=circuit.title)
    if args.format == "json":
        data = tf_json(functions)
        for entry, h in zip(data["transfer_functions"], symbolic or ()):
            entry.update(transfer_extras(h))
        write_json(data, out)
    else:
        out.write("\n".join(transfer_text(h) for h in functions))
        out.write("".join("\n" + transfer_lines(h) for h in symbolic or ()))
    return 0
