"""What every command shares: the netlist argument, ``--format``, loading and JSON output."""

from __future__ import annotations

import json
import math
import sys

from netc.console import UsageError, print_diagnostics

__all__ = [
    "add_netlist_argument",
    "add_format_argument",
    "add_output_argument",
    "add_plot_argument",
    "plot",
    "load_circuit",
    "load_deck",
    "write_json",
    "report_warnings",
]


def add_netlist_argument(parser) -> None:
    parser.add_argument("netlist", metavar="FILE", help="netlist path, or - for standard input")
    parser.add_argument(
        "--sandbox",
        metavar="DIR",
        help=".include and .lib may read only files inside DIR (refused at the include card otherwise)",
    )


def add_format_argument(parser, choices=("text", "json")) -> None:
    parser.add_argument(
        "--format",
        choices=choices,
        default="text",
        help="text for people (the default), json for programs",
    )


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


def plot(function, *args, title=None) -> None:
    """Draw with one of ``netc.plots``; a bad file name or a missing matplotlib is misuse (exit 2)."""
    try:
        function(*args, title=title)
    except ModuleNotFoundError as exc:
        raise UsageError(f"--plot needs matplotlib: pip install 'netc[plot]' ({exc})") from None
    except (ValueError, OSError) as exc:
        raise UsageError(f"--plot: {exc}") from None


def report_warnings(diagnostics) -> None:
    """Print warnings to standard error."""
    print_diagnostics([d for d in diagnostics if d.severity != "error"])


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
    return circuit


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


def _finite(value):
    """JSON has no NaN or infinity: write them as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    return value


def write_json(data, out) -> None:
    """Write ``data`` as indented, strict JSON followed by a newline."""
    json.dump(_finite(data), out, indent=2, allow_nan=False)
    out.write("\n")
