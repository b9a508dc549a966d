"""``netc realize FILE --form F`` (or ``--tf NUM DEN``): canonical forms, the dual, the minimal model, the Kalman report."""

from __future__ import annotations

import re

from ._common import add_format_argument, load_circuit, report_warnings, write_json

__all__ = ["SUMMARY", "EXAMPLES", "FORMS", "add_arguments", "run", "parse_coefficients"]

SUMMARY = "realizations: controllable, observable, modal or Jordan form, the dual, the minimal model, the Kalman report"
EXAMPLES = [
    "netc realize samples/s1_ex1_11_rrlc.cir --form controllable",
    'netc realize --tf "1 0 -2" "1 2 1" --form jordan',
    'netc realize --tf "1 2 -1" "1 2 3 4" --form controllable --format json',
    'netc realize --tf "1 1 0" "1 2 1" --form minimal',
    "netc realize samples/s1_ex1_11_rrlc_cancellation.cir --form kalman",
    "netc realize samples/course_series_rlc_ic_vc.cir --form dual",
]

#: the --form choices, in the order --help lists them
FORMS = ("controllable", "observable", "modal", "jordan", "dual", "minimal", "kalman")


def add_arguments(parser) -> None:
    parser.add_argument(
        "netlist", metavar="FILE", nargs="?", help="netlist path, or - for standard input (or give --tf)"
    )
    parser.add_argument(
        "--tf",
        nargs=2,
        metavar=("NUM", "DEN"),
        help='a transfer function instead of a netlist: coefficients in descending powers, e.g. --tf "1 0 -2" "1 2 1"',
    )
    parser.add_argument(
        "--form",
        choices=FORMS,
        default="controllable",
        help="controllable (the default), observable, modal, jordan, dual, minimal, "
        "or kalman (ranks, hidden modes and the elements carrying them, minimal model)",
    )
    parser.add_argument(
        "--input",
        action="append",
        metavar="SRC",
        help="an independent source (default: the only one; all for dual, minimal, kalman)",
    )
    parser.add_argument(
        "--output",
        action="append",
        metavar="SIG",
        help="a signal v(NODE), v(N1,N2) or i(ELEMENT) (default: the netlist's .print/.probe signals)",
    )
    add_format_argument(parser)


def parse_coefficients(text: str, what: str) -> list[float]:
    """``"1 0 -2"``, ``"1, 0, -2"`` or ``"[1, 0, -2]"`` -> [1.0, 0.0, -2.0]; UsageError otherwise."""
    from netc.console import UsageError

    words = [w for w in re.split(r"[\s,;\[\]()]+", text) if w]
    try:
        values = [float(w) for w in words]
    except ValueError:
        raise UsageError(f'--tf {what}: {text!r} is not a list of numbers (e.g. "1 0 -2")') from None
    if not values:
        raise UsageError(f"--tf {what} is empty")
    return values


def _system(args):
    from netc.console import UsageError

    if (args.netlist is None) == (args.tf is None):
        raise UsageError("give a netlist FILE or --tf NUM DEN (one of them)")
    if args.tf is not None:
        if args.input or args.output:
            raise UsageError("--input and --output choose signals of a netlist; --tf has one input x and one output y")
        return parse_coefficients(args.tf[0], "NUM"), parse_coefficients(args.tf[1], "DEN")
    return load_circuit(args)


def _single(values, option: str):
    from netc.console import UsageError

    if values and len(values) > 1:
        raise UsageError(f"canonical forms realize one transfer function: give one {option}")
    return values[0] if values else None


def _model(system, args):
    """The model the report is about: the circuit compiled (its warnings reported), or the companion form of --tf."""
    import netc

    if args.tf is not None:
        return netc.realize(system, "controllable")
    model = netc.compile(system, outputs=args.output)
    report_warnings(model.diagnostics)
    return model if args.input is None else model.select(args.input)


def run(args, out) -> int:
    import netc
    from netc.compiler.report import fraction_text, kalman_text, model_text
    from netc.results import linearized_json, linearized_text

    system = _system(args)
    if args.form == "kalman":
        model = _model(system, args)
        decomposition = netc.kalman(model)
        if args.format == "json":
            data = {
                "title": model.title,
                "form": "kalman",
                "states": list(model.states),
                "inputs": list(model.inputs),
                "outputs": list(model.outputs),
            }
            data.update(decomposition.to_json())
            write_json(data, out)
        else:
            out.write(kalman_text(model, decomposition))
        return 0
    if args.form in ("dual", "minimal") and args.tf is None:
        result = netc.realize(_model(system, args), args.form)
    else:
        result = netc.realize(
            system, args.form, input=_single(args.input, "--input"), output=_single(args.output, "--output")
        )
    if args.format == "json":
        write_json(linearized_json({**result.to_json(), "form": args.form}, system), out)
        return 0
    out.write(linearized_text(system) + model_text(result))
    if result.shape[1:] == (1, 1):  # the notes' check: C (sI - A)^-1 B + D recomputed from the realization
        (h,) = netc.transfer_functions(result)
        out.write("\ncheck, C (sI - A)^-1 B + D in lowest terms:\n" + fraction_text(h) + "\n")
    return 0
