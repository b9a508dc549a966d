"""``netc reduce FILE --order N | --tol E``: a model with few states (PRIMA, balanced truncation) and its error."""

from __future__ import annotations

import sys

from ._common import add_netlist_argument, add_output_argument, load_circuit, report_warnings, write_json

__all__ = ["SUMMARY", "EXAMPLES", "FORMATS", "add_arguments", "run", "read_band", "summary_text"]

SUMMARY = "model-order reduction: a state-space model with few states and its error measured against the full one"
EXAMPLES = [
    "netc reduce big_rc_ladder.cir --order 20",
    "netc reduce rc_mesh.cir --tol 1e-4 --format json",
    'netc reduce rlc_line.cir --order 30 --method prima --band "0 10meg"',
    "netc reduce filter.cir --order 4 --method balanced --format matlab -o filter_reduced.m",
    'netc reduce samples/s0_ex6_3c_rc_cr_ladder.cir --order 1 --output "v(3)"',
]

#: the --format choices: text, then the formats the reduced model is exported in
FORMATS = ("text", "json", "npz", "mat", "matlab", "modelica", "latex", "spice")


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    size = parser.add_mutually_exclusive_group(required=True)
    size.add_argument("--order", type=int, metavar="N", help="the number of states of the reduced model")
    size.add_argument(
        "--tol",
        type=float,
        metavar="E",
        help="the smallest order whose error, max |H - Hr| over each pair's peak |H| on the grid, is at most E",
    )
    parser.add_argument(
        "--method",
        choices=("auto", "prima", "balanced"),
        default="auto",
        help="prima (passive for RLC circuits), balanced (balanced truncation with its error bound; "
        "large models through PRIMA first) or auto (the default: PRIMA for RLC circuits, else balanced)",
    )
    parser.add_argument(
        "--band",
        metavar='"F1 F2"',
        help='the band [Hz] to measure the error over and to expand PRIMA across, e.g. "0 1meg" '
        "(default: DC to 100 x the dominant pole)",
    )
    parser.add_argument(
        "--input",
        action="append",
        metavar="SRC",
        help="a source driving the model; repeat for more (default: every independent source)",
    )
    add_output_argument(parser)
    parser.add_argument(
        "--format",
        choices=FORMATS,
        default="text",
        help="text (the default), json (compile's keys plus error and method), npz, mat, matlab, modelica, latex, "
        "spice (a .subckt of the reduced state equations)",
    )
    parser.add_argument(
        "-o", dest="path", metavar="FILE", help="write to FILE (needed for binary formats on a terminal)"
    )


def read_band(text: str) -> tuple[float, float]:
    """``"0 1meg"`` -> (0.0, 1e6); SPICE scale factors allowed. UsageError otherwise."""
    from netc.console import UsageError
    from netc.netlist.values import read_number

    words = text.replace(",", " ").split()
    numbers = [read_number(w) for w in words]
    if len(words) != 2 or any(n is None for n in numbers):
        raise UsageError(f'--band {text!r}: write two frequencies "F1 F2" in Hz, e.g. "0 1meg"')
    f1, f2 = (n.value for n in numbers)
    if not 0 <= f1 < f2:
        raise UsageError(f"--band {text!r}: the frequencies must be 0 <= F1 < F2")
    return f1, f2


def _check(args) -> None:
    from netc.console import UsageError

    if args.order is not None and args.order < 1:
        raise UsageError(f"--order {args.order}: the reduced model needs at least one state")
    if args.tol is not None and not 0 < args.tol < float("inf"):
        raise UsageError(f"--tol {args.tol:g}: give a positive tolerance, e.g. 1e-4")


def summary_text(reduction) -> str:
    """What the reduction did, its error per pair, its bound and passivity, for people."""
    grid = reduction.grid.to_json()
    lines = [
        f"reduced by {reduction.method} to {reduction.order} state{'s' if reduction.order != 1 else ''} "
        f"from {reduction.full_unknowns} MNA unknowns"
        + (f" ({reduction.full_states} states)" if reduction.full_states is not None else ""),
        f"  why: {reduction.reason}",
    ]
    if reduction.exact:
        lines.append("  the reduced model reproduces the full model (nothing was left out)")
    if reduction.expansion_points:
        points = (
            f"j{p.imag:.4g}" if isinstance(p, complex) and p.imag else f"{p.real:.4g}"
            for p in map(complex, reduction.expansion_points)
        )
        lines.append("  expansion points: " + ", ".join(points) + " rad/s")
    if reduction.intermediate is not None:
        lines.append(f"  balanced a PRIMA model of order {reduction.intermediate}")
    span = ("DC and " if grid["dc"] else "") + f"{grid['fmin']:.4g} to {grid['fmax']:.4g} Hz"
    lines.append(f"error on {grid['points']} frequencies, {span}:")
    for e in reduction.accuracy.pairs:
        bound = "" if e.bound is None else f" (bound {e.bound:.3g})"
        lines.append(
            f"  {e.input} -> {e.output}: max |H - Hr| = {e.absolute:.3g}{bound}, {e.relative:.3g} of its peak "
            f"{e.peak:.4g}, at {e.freq:.4g} Hz"
        )
    lines.append(f"error: {reduction.error:.3g} (relative to the peak)")
    if reduction.tol is not None:
        lines.append(f"tolerance {reduction.tol:g}: {'met' if reduction.tol_met else 'NOT met'}")
    if reduction.error_bound is not None:
        which = " of the balanced step" if reduction.method == "prima+balanced" else ""
        lines.append(
            f"a-priori bound{which}: error <= {reduction.error_bound_relative:.3g}, max |H - Hr| <= "
            f"{reduction.error_bound:.3g} (2 x the discarded Hankel singular values)"
        )
    lines.append(f"passivity: {reduction.passivity.statement}")
    lines.append(f"full response: {reduction.reference}")
    return "\n".join(lines) + "\n\n"


def _write(data, args, out) -> None:
    from netc.console import UsageError

    if args.path:
        with open(args.path, "wb" if isinstance(data, bytes) else "w") as stream:
            stream.write(data)
    elif isinstance(data, bytes):
        if sys.stdout.isatty():
            raise UsageError(f"--format {args.format} is binary: give -o FILE")
        sys.stdout.buffer.write(data)
    else:
        out.write(data)


def run(args, out) -> int:
    import io

    import netc
    from netc.compiler.report import model_text

    _check(args)
    band = read_band(args.band) if args.band else None
    circuit = load_circuit(args)
    reduction = netc.reduce(
        circuit,
        order=args.order,
        tol=args.tol,
        method=args.method,
        band=band,
        inputs=args.input,
        outputs=args.output,
    )
    report_warnings(reduction.diagnostics)
    if args.format == "text":
        _write(summary_text(reduction) + model_text(reduction.model), args, out)
    elif args.format == "json":
        text = io.StringIO()
        write_json(reduction.to_json(), text)
        _write(text.getvalue(), args, out)
    else:
        from netc.compiler.exporters import export

        _write(export(reduction.model, args.format), args, out)
    return 0
