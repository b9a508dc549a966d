"""What every command shares: the netlist argument, ``--format``, loading and JSON output."""

from __future__ import annotations

import contextlib
import sys
import warnings

from netc.console import UsageError, print_diagnostics

__all__ = [
    "add_netlist_argument",
    "add_format_argument",
    "add_output_argument",
    "add_plot_argument",
    "output_format",
    "plot",
    "load_circuit",
    "add_pade_argument",
    "load_deck",
    "write_json",
    "report_warnings",
    "warnings_printed",
]


def add_netlist_argument(parser) -> None:
    parser.add_argument("netlist", metavar="FILE", help="netlist path, or - for standard input")
    parser.add_argument(
        "--sandbox",
        metavar="DIR",
        help=".include and .lib may read only files inside DIR (refused at the include card otherwise)",
    )


def add_format_argument(parser, choices=("text", "json"), *, plots: bool = False) -> None:
    """``--format``; with ``plots``, its default is no table at all when ``--plot`` draws one (see `output_format`)."""
    parser.add_argument(
        "--format",
        choices=choices,
        default=None if plots else "text",
        help="text for people (the default), json for programs"
        + (", csv; with --plot nothing is printed unless --format is given" if plots else ""),
    )


def output_format(args) -> str | None:
    """The format to print in: the one asked for, else none beside a ``--plot``, else text."""
    if args.format is not None:
        return args.format
    return None if getattr(args, "plot", None) else "text"


def add_output_argument(parser) -> None:
    parser.add_argument(
        "--output",
        action="append",
        metavar="SIG",
        help="a signal: v(NODE), v(NODE1,NODE2) or i(ELEMENT); repeat for more "
        "(default: the netlist's .print/.probe/.save, else every node voltage)",
    )


def add_plot_argument(parser, what: str) -> None:
    parser.add_argument("--plot", metavar="FILE", help=f"also draw {what} into FILE (.png or .svg; needs matplotlib)")


def plot(function, *args, title=None, **options) -> None:
    """Draw with one of ``netc.plots`` and say on standard error which file it wrote.

    A bad file name or a missing matplotlib is misuse (exit 2).
    """
    try:
        function(*args, title=title, **options)
    except ModuleNotFoundError as exc:
        raise UsageError(f"--plot needs matplotlib: pip install 'netc[plot]' ({exc})") from None
    except (ValueError, OSError) as exc:
        raise UsageError(f"--plot: {exc}") from None
    print(f"netc: wrote {args[-1]}", file=sys.stderr)


def report_warnings(diagnostics) -> None:
    """Print warnings to standard error."""
    print_diagnostics([d for d in diagnostics if d.severity != "error"])


@contextlib.contextmanager
def warnings_printed():
    """Print, as diagnostics, the ``NetcWarning`` the API issues inside the block (for results that carry none)."""
    import netc

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", netc.NetcWarning)
        try:
            yield
        finally:
            issued = [w.message.diagnostic for w in caught if isinstance(w.message, netc.NetcWarning)]
            report_warnings(list(dict.fromkeys(issued)))


def load_circuit(args, **options):
    """Read the netlist named by ``args.netlist`` (``-`` for standard input); warnings go to stderr."""
    import netc

    if getattr(args, "_circuit", None) is not None:  # a step's circuit, built by netc.commands._steps
        return args._circuit
    options.setdefault("sandbox", getattr(args, "sandbox", None))
    if args.netlist == "-":
        circuit = netc.parse(sys.stdin.read(), filename="<stdin>", **options)
    else:
        circuit = netc.load(args.netlist, **options)
    report_warnings(circuit.diagnostics)
    if getattr(args, "pade", None) is not None:
        circuit = netc.api.with_pade(circuit, args.pade)
    return circuit


def add_pade_argument(parser) -> None:
    """``--pade N``: each transmission line's delay as Pade [N/N] states, for a finite model."""
    parser.add_argument(
        "--pade",
        type=int,
        metavar="N",
        help="replace each transmission line's delay e^(-s TD) by its Pade [N/N] approximant, "
        "2N states per line (v_T1.d1.1 ...), so that a finite model exists",
    )


def load_deck(args, **options):
    """Read the netlist of ``args.netlist`` once as a ``netc.deck``, to build again per sweep point; warnings go to stderr."""
    import netc

    if getattr(args, "_deck", None) is not None:  # read already, by netc.commands._steps
        return args._deck
    options.setdefault("sandbox", getattr(args, "sandbox", None))
    if args.netlist == "-":
        deck = netc.deck(text=sys.stdin.read(), filename="<stdin>", **options)
    else:
        deck = netc.deck(args.netlist, **options)
    report_warnings(deck.base.diagnostics)
    return deck


def write_json(data, out) -> None:
    """Write ``data`` as indented, strict JSON followed by a newline (``netc.compiler.exporters.json_text``)."""
    from netc.compiler.exporters.jsontext import write_json_text

    write_json_text(data, out.write)
