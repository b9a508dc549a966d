"""``netc compile FILE``: the state-space model (A, B, C, D), for people or for other tools."""

from __future__ import annotations

import sys

from ._common import add_netlist_argument, add_output_argument, add_pade_argument, load_circuit
from ._steps import add_step_arguments, stepped
from ._symbolic import add_symbolic_arguments, prepare, write_symbolic_model

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "compile a netlist into its state-space model x' = A x + B u, y = C x + D u"
EXAMPLES = [
    "netc compile samples/course_series_rlc_ic_vc.cir",
    'netc compile samples/opamp_sallen_key_lowpass.cir --output "v(out)" --format json',
    "netc compile samples/s0_ex6_3c_rc_cr_ladder.cir --format latex",
    "netc compile big_ladder.cir --form descriptor --format json > descriptor.json",
    "netc compile samples/course_series_rlc_ic_vc.cir -o rlc.mat",
    "netc compile samples/opamp_summer.cir --input V1",
]

#: the format a file name's extension stands for, when --format is not given
EXTENSIONS = {
    ".txt": "text",
    ".json": "json",
    ".npz": "npz",
    ".mat": "mat",
    ".m": "matlab",
    ".mo": "modelica",
    ".tex": "latex",
    ".cir": "spice",
    ".sp": "spice",
    ".spice": "spice",
    ".net": "spice",
}


#: what --help lists (kept light: the registry itself imports numpy); a test checks it matches
FORMATS_HELP = "text (the default, for people), json, npz, mat, matlab, modelica, latex, spice"


def _formats() -> list[str]:
    from netc.compiler.exporters import EXPORTERS

    return ["text", *EXPORTERS]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_pade_argument(parser)
    add_output_argument(parser)
    parser.add_argument(
        "--input",
        action="append",
        metavar="SRC",
        help="keep only these independent sources as inputs, in this order; repeat for more "
        "(the others are zeroed: a voltage source shorted, a current source opened)",
    )
    parser.add_argument(
        "--format",
        metavar="FORMAT",
        help=f"{FORMATS_HELP}; without it, the extension of -o FILE decides "
        "(.txt .json .npz .mat .m .mo .tex .cir), else text",
    )
    parser.add_argument(
        "--form",
        choices=("state-space", "descriptor"),
        default="state-space",
        help="state-space (A, B, C, D) or the sparse MNA descriptor (E, A, B, C, F, D)",
    )
    parser.add_argument(
        "-o",
        dest="path",
        metavar="FILE",
        help="write to FILE (- for standard output; needed for binary formats on a terminal)",
    )
    parser.add_argument(
        "--at",
        choices=("op", "ic"),
        default="op",
        help="a non-linear circuit's point of linearization: op, the DC operating point (default), or ic, "
        "the .ic/IC= state (the affine term f(x0, u0) and the Teixeira-Zak linear model are reported)",
    )
    add_symbolic_arguments(parser)
    add_step_arguments(parser)


def _affine_text(model) -> str:
    """The affine term, the point and the Teixeira-Zak matrix of a model linearized at the .ic state."""
    if getattr(model, "affine", None) is None:
        return ""
    lines = ["", "at the .ic state x0 (absolute):"]
    lines += [f"  {name} = {value:.10g}" for name, value in zip(model.states, model.state_at)]
    lines += ["affine term f(x0, u0) (x' = f(x0, u0) + A (x - x0) + B (u - u0)):"]
    lines += [f"  d{name}/dt = {value:.10g}" for name, value in zip(model.states, model.affine)]
    lines += ["Teixeira-Zak linear model x' = A_tz x + B u (exact at x0), A_tz ="]
    lines += ["  " + "  ".join(f"{v:16.10g}" for v in row) for row in model.teixeira_zak_A]
    return "\n".join(lines) + "\n"


def _format(args) -> str:
    """--format, else the format the extension of -o FILE stands for, else text."""
    from netc.console import UsageError

    if args.format is not None:
        if args.format not in _formats():
            raise UsageError(f"unknown --format {args.format!r}; choose from {', '.join(_formats())}")
        return args.format
    if args.path is None or args.path == "-":
        return "text"
    name = args.path.lower()
    extension = name[name.rfind(".") :] if "." in name.rpartition("/")[2] else ""
    if extension not in EXTENSIONS:
        raise UsageError(
            f"-o {args.path}: its extension does not say which format to write; give --format "
            f"({', '.join(_formats())}) or a name ending in {', '.join(EXTENSIONS)}"
        )
    return EXTENSIONS[extension]


def _write(data, args, fmt: str, out) -> None:
    """To -o FILE, else to standard output: never binary to a terminal."""
    from netc.console import UsageError

    if args.path and args.path != "-":
        mode = "wb" if isinstance(data, bytes) else "w"
        with open(args.path, mode) as stream:
            stream.write(data)
    elif isinstance(data, bytes):
        if sys.stdout.isatty():
            raise UsageError(f"--format {fmt} is binary: give -o FILE, or redirect standard output to a file")
        sys.stdout.buffer.write(data)
    else:
        out.write(data)


@stepped
def run(args, out) -> int:
    from netc.console import UsageError

    fmt = args.format = _format(args)  # the symbolic writer reads it from args
    import netc
    from netc.compiler.report import descriptor_text, model_text

    from ._common import report_warnings

    circuit = prepare(args, load_circuit(args))
    if args.symbolic is not None:
        return write_symbolic_model(args, circuit, out)
    if args.form == "descriptor":
        from netc.compiler.exporters import DESCRIPTOR_EXPORTERS, export_descriptor

        if args.input:
            raise UsageError("--input chooses the inputs of the state-space model, not of --form descriptor")
        descriptor = netc.descriptor(circuit, outputs=args.output)
        if fmt == "text":
            _write(descriptor_text(descriptor), args, fmt, out)
        elif fmt in DESCRIPTOR_EXPORTERS:
            _write(export_descriptor(descriptor, fmt), args, fmt, out)
        else:
            raise UsageError(f"--form descriptor is written as text, {', '.join(DESCRIPTOR_EXPORTERS)}")
        return 0
    subject = netc.compilation(circuit, at="ic") if args.at == "ic" else circuit
    model = netc.compile(subject, outputs=args.output, inputs=args.input)
    report_warnings(model.diagnostics)
    if fmt == "text":
        _write(model_text(model) + _affine_text(model), args, fmt, out)
    else:
        from netc.compiler.exporters import export

        _write(export(model, fmt), args, fmt, out)
    return 0
