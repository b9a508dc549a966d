"""``netc ac FILE``: the AC response at the ``.ac`` sweep's frequencies (or ``--sweep``)."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_output_argument,
    add_plot_argument,
    load_circuit,
    plot,
    write_json,
)
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run", "read_sweep", "table"]

SUMMARY = "AC sweep: every output's response (dB and degrees, or re/im) to the sources' AC phasors"
EXAMPLES = [
    'netc ac samples/course_first_order_step_rc.cir --sweep "dec 10 1 1e5"',
    'netc ac samples/opamp_sallen_key_lowpass.cir --output "v(out)" --format csv',
    'netc ac samples/opamp_mfb_bandpass.cir --sweep "lin 101 100 10k" --plot bode.png',
]


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_output_argument(parser)
    parser.add_argument(
        "--sweep",
        metavar='"KIND POINTS FSTART FSTOP"',
        help="dec|oct|lin, points (per decade, per octave or in all), start and stop [Hz], "
        'e.g. "dec 20 1 1e6" (default: the netlist\'s .ac line)',
    )
    add_format_argument(parser, choices=("text", "json", "csv"))
    add_plot_argument(parser, "a Bode plot")
    add_step_arguments(parser)


def read_sweep(text: str) -> tuple[str, int, float, float]:
    """``"dec 20 1 1meg"`` -> ("dec", 20, 1.0, 1e6); SPICE scale factors allowed. UsageError otherwise."""
    from netc.console import UsageError
    from netc.netlist.values import read_number

    words = text.split()
    if len(words) != 4 or words[0].lower() not in ("dec", "oct", "lin"):
        raise UsageError(f'--sweep {text!r}: write "dec|oct|lin POINTS FSTART FSTOP", e.g. "dec 20 1 1e6"')
    numbers = [read_number(w) for w in words[1:]]
    if any(n is None for n in numbers) or numbers[0].value != int(numbers[0].value):
        raise UsageError(f"--sweep {text!r}: POINTS must be a whole number and FSTART, FSTOP numbers")
    return words[0].lower(), int(numbers[0].value), numbers[1].value, numbers[2].value


@stepped
def run(args, out) -> int:
    import numpy as np

    import netc
    from netc.compiler.report import number
    from netc.results import ac_json

    circuit = load_circuit(args)
    sweep = read_sweep(args.sweep) if args.sweep else None
    freqs, responses = netc.ac(circuit, outputs=args.output, sweep=sweep)
    if args.plot:
        from netc.plots import bode

        plot(bode, freqs, responses, args.plot, title=circuit.title)
    if args.format == "json":
        write_json(ac_json(freqs, responses), out)
        return 0
    if args.format == "csv":
        from netc.compiler.exporters.responses import responses_csv

        out.write(responses_csv(freqs, {s: np.asarray(y, dtype=complex) for s, y in responses.items()}, "freq"))
        return 0
    formed = {s for s in responses if s[1:2] != "("}  # vector forms (vdb(out), vp(out)...): real, shown as they are
    labels = {s: (s,) if s in formed else (f"|{s}| [dB]", f"arg {s} [deg]") for s in responses}
    header = ["freq [Hz]"] + [label for s in responses for label in labels[s]]
    rows = []
    for k, f in enumerate(freqs):
        row = [number(f)]
        for s, y in responses.items():
            if s in formed:
                row.append(number(y[k].real))
                continue
            magnitude = abs(y[k])
            row.append(number(20 * np.log10(magnitude)) if magnitude > 0 else "-inf")
            row.append(number(np.degrees(np.angle(y[k]))))
        rows.append(row)
    out.write(table(header, rows))
    return 0


def table(header, rows) -> str:
    """Right-aligned columns under their headers."""
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(header, widths))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in rows]
    return "\n".join(lines) + "\n"
