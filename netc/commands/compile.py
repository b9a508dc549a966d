"""``netc compile FILE``: the state-space model (A, B, C, D), for people or for other tools."""

from __future__ import annotations

import sys

from ._common import add_netlist_argument, add_output_argument, load_circuit
from ._steps import add_step_arguments, stepped
from ._symbolic import add_symbolic_arguments, prepare, write_symbolic_model

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run"]

SUMMARY = "compile a netlist into its state-space model x' = A x + B u, y = C x + D u"
EXAMPLES = [
    "netc compile samples/course_series_rlc_ic_vc.cir",
    'netc compile samples/opamp_sallen_key_lowpass.cir --output "v(out)" --format json',
    "netc compile samples/s0_ex6_3c_rc_cr_ladder.cir --format latex",
    "netc compile big_ladder.cir --form descriptor --format json > descriptor.json",
]


#: what --help lists (kept light: the registry itself imports numpy); a test checks it matches
FORMATS_HELP = "text (the default, for people), json, npz, mat, matlab, modelica, latex, spice"


def _formats() -> list[str]:
    from netc.compiler.exporters import EXPORTERS

    return ["text", *EXPORTERS]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_output_argument(parser)
    parser.add_argument(
        "--format",
        default="text",
        metavar="FORMAT",
        help=FORMATS_HELP,
    )
    parser.add_argument(
        "--form",
        choices=("state-space", "descriptor"),
        default="state-space",
        help="state-space (A, B, C, D) or the sparse MNA descriptor (E, A, B, C, F, D)",
    )
    parser.add_argument("-o", dest="path", metavar="FILE", help="write to FILE (needed for binary formats)")
    add_symbolic_arguments(parser)
    add_step_arguments(parser)


def _write(data, args, out) -> None:
    from netc.console import UsageError

    if args.path:
        mode = "wb" if isinstance(data, bytes) else "w"
        with open(args.path, mode) as stream:
            stream.write(data)
    elif isinstance(data, bytes):
        if sys.stdout.isatty():
            raise UsageError(f"--format {args.format} is binary: give -o FILE")
        sys.stdout.buffer.write(data)
    else:
        out.write(data)


@stepped
def run(args, out) -> int:
    from netc.console import UsageError

    if args.format not in _formats():
        raise UsageError(f"unknown --format {args.format!r}; choose from {', '.join(_formats())}")
    import netc
    from netc.compiler.report import descriptor_text, model_text

    from ._common import report_warnings

    circuit = prepare(args, load_circuit(args))
    if args.symbolic is not None:
        return write_symbolic_model(args, circuit, out)
    if args.form == "descriptor":
        from netc.compiler.exporters import DESCRIPTOR_EXPORTERS, export_descriptor

        descriptor = netc.descriptor(circuit, outputs=args.output)
        if args.format == "text":
            out.write(descriptor_text(descriptor))
        elif args.format in DESCRIPTOR_EXPORTERS:
            _write(export_descriptor(descriptor, args.format), args, out)
        else:
            raise UsageError(f"--form descriptor is written as text, {', '.join(DESCRIPTOR_EXPORTERS)}")
        return 0
    model = netc.compile(circuit, outputs=args.output)
    report_warnings(model.diagnostics)
    if args.format == "text":
        _write(model_text(model), args, out)
    else:
        from netc.compiler.exporters import export

        _write(export(model, args.format), args, out)
    return 0
