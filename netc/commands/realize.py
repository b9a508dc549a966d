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

#: models with more states than this show their controllability and observability matrices as sizes only
_SHOWN = 12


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


def _matrix(name: str, matrix, rows, cols) -> str:
    from netc.text import matrix_text

    if len(rows) > _SHOWN or len(cols) > _SHOWN * max(1, len(cols) // max(len(rows), 1)):
        return f"{name}: {matrix.shape[0]}x{matrix.shape[1]} (use --format json for its entries)\n"
    return matrix_text(name, matrix, rows, cols)


def _power(k: int) -> str:
    return "" if k == 0 else ("A " if k == 1 else f"A^{k} ")


def _part_text(part, label: str, noun: str, model) -> str:
    from netc.text import number

    n = part.size
    kept, dropped = part.margin
    lines = [
        f"{label}: rank {part.rank} of {n} (orthogonal staircase on the balanced model, tolerance "
        f"{number(part.tolerance)} = rtol {number(part.rtol)} x the scale of A and {'B' if noun == 'uncontrollable' else 'C'}; "
        f"smallest kept {number(kept)}, largest dropped {number(dropped)})\n"
    ]
    if noun == "uncontrollable":
        cols = [f"{_power(k)}{u}" for k in range(n) for u in model.inputs]
        lines.append(_matrix("  [B AB ... A^(n-1)B]", part.matrix, model.states, cols))
    else:
        rows = [f"{y} {_power(k)}".strip() for k in range(n) for y in model.outputs]
        lines.append(_matrix("  [C; CA; ...; CA^(n-1)]", part.matrix, rows, model.states))
    modes = "; ".join(m.text() for m in part.modes) or "none"
    lines.append(f"  {noun} modes: {modes}\n")
    return "".join(lines)


def kalman_text(model, decomposition) -> str:
    """The ``--form kalman`` report: both subspaces, the four parts, the hidden modes, the minimal model."""
    from netc.text import model_text

    n = model.shape[0]
    out = [f"{model.title}\n" if model.title else ""]
    out.append(f"states ({n}): {', '.join(model.states) or 'none'}\n")
    out.append(f"inputs: {', '.join(model.inputs) or 'none'}; outputs: {', '.join(model.outputs) or 'none'}\n\n")
    out.append(_part_text(decomposition.controllability, "controllability", "uncontrollable", model))
    out.append(_part_text(decomposition.observability, "observability", "unobservable", model))
    d = decomposition.dimensions
    out.append(
        "\nKalman parts: controllable and observable {}, controllable but unobservable {}, "
        "uncontrollable but observable {}, uncontrollable and unobservable {}\n".format(
            d["controllable_observable"],
            d["controllable_unobservable"],
            d["uncontrollable_observable"],
            d["uncontrollable_unobservable"],
        )
    )
    if decomposition.hidden:
        out.append("hidden modes (not in the transfer functions):\n")
        for mode in decomposition.hidden:
            elements = f" -> {', '.join(mode.elements)}" if mode.elements else ""
            out.append(f"  {mode.text()}{elements}\n")
    else:
        out.append("hidden modes: none (the model is minimal)\n")
    minimal = decomposition.minimal
    out.append(f"\nminimal realization ({minimal.shape[0]} state{'s' if minimal.shape[0] != 1 else ''}):\n")
    out.append(model_text(minimal).lstrip("\n").split("\n", 1)[1] if minimal.title else model_text(minimal))
    return "".join(out)


def run(args, out) -> int:
    from netc import realize_api
    from netc.netlist.circuit import Circuit
    from netc.text import model_text

    system = _system(args)
    if args.form == "kalman":
        inputs, outputs = args.input, args.output
        model = realize_api.as_model(system, inputs, outputs)
        decomposition = realize_api.kalman(system, inputs=inputs, outputs=outputs)
        report_warnings(model.diagnostics)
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
    if args.form in ("dual", "minimal") and isinstance(system, Circuit):
        from netc import compile as compile_

        model = compile_(system, outputs=args.output)
        report_warnings(model.diagnostics)
        if args.input:
            model = realize_api.as_model(model, args.input, None)
        result = realize_api.realize(model, args.form)
    else:
        result = realize_api.realize(
            system, args.form, input=_single(args.input, "--input"), output=_single(args.output, "--output")
        )
    if args.format == "json":
        write_json({**result.to_json(), "form": args.form}, out)
    else:
        out.write(model_text(result) + _check_text(result))
    return 0


def _check_text(model) -> str:
    """The notes' check: C (sI - A)^-1 B + D recomputed from the realization (SISO only)."""
    if model.shape[1:] != (1, 1):
        return ""
    import numpy as np

    from netc.compiler.lti.siso import siso_transfer

    A, B, C, D = (np.asarray(M, dtype=float) for M in model.dense())
    h = siso_transfer(A, B[:, 0], C[0], [D[0, 0]], input=model.inputs[0], output=model.outputs[0])
    return "\ncheck, C (sI - A)^-1 B + D in lowest terms:\n" + h.text() + "\n"
