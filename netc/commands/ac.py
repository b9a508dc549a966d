"""``netc ac FILE``: the AC response at the ``.ac`` sweep's frequencies (or ``--sweep``), and its metrics."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_output_argument,
    add_plot_argument,
    load_circuit,
    output_format,
    plot,
    warnings_printed,
    write_json,
)
from ._steps import add_step_arguments, stepped

__all__ = ["SUMMARY", "EXAMPLES", "add_arguments", "run", "read_sweep", "table", "shown_frequencies"]

SUMMARY = "AC sweep: every output's response (dB and degrees, or re/im) to the sources' AC phasors"
EXAMPLES = [
    'netc ac samples/course_first_order_step_rc.cir --sweep "dec 10 1 1e5"',
    'netc ac samples/opamp_sallen_key_lowpass.cir --output "v(out)" --format csv',
    'netc ac samples/opamp_mfb_bandpass.cir --sweep "lin 101 100 10k" --plot bode.png --asymptotes',
    "netc ac samples/opamp_mfb_bandpass.cir --metrics",
    "netc ac samples/s2_ex2_2_lag_controller.cir --metrics --loop",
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
    parser.add_argument(
        "--metrics",
        action="store_true",
        help="also the -3 dB band and bandwidth, peak, resonance and Q of each output's response, exactly "
        "(from its transfer function, not the sweep)",
    )
    parser.add_argument(
        "--loop",
        action="store_true",
        help="with --metrics, read each response as a loop gain L: gain and phase margins, their crossovers, "
        "and whether L/(1 + L) is stable",
    )
    add_format_argument(parser, choices=("text", "json", "csv"), plots=True)
    add_plot_argument(parser, "a Bode plot")
    parser.add_argument("--asymptotes", action="store_true", help="with --plot, draw the straight-line asymptotes")
    add_step_arguments(parser)


def read_sweep(text: str) -> tuple[str, int, float, float]:
    """``"dec 20 1 1meg"`` -> ("dec", 20, 1.0, 1e6), read as on an ``.ac`` card; UsageError otherwise."""
    import netc
    from netc.console import UsageError

    try:
        return netc.read_sweep(text)
    except netc.ArgumentError as exc:
        hint = f" ({exc.diagnostics[0].hint})" if exc.diagnostics[0].hint else ""
        raise UsageError(f"--sweep {exc.message}{hint}") from None


def shown_frequencies(freqs):
    """The frequencies as a person reads them: ``terms.number``'s ten significant digits, so a decade sweep's
    100.00000000000001 is 100 (JSON keeps the exact frequencies the responses were computed at)."""
    from netc.compiler.report import number

    return [float(number(f)) for f in freqs]


@stepped
def run(args, out) -> int:
    import numpy as np

    import netc
    from netc.compiler.report import numbers
    from netc.console import UsageError
    from netc.results import ac_json, linearized_json, linearized_text, metrics_json

    if args.loop and not args.metrics:
        raise UsageError("--loop reads the response as a loop gain for --metrics: give --metrics too")
    if args.asymptotes and not args.plot:
        raise UsageError("--asymptotes are drawn on the Bode plot: give --plot FILE too")
    circuit = load_circuit(args)
    sweep = read_sweep(args.sweep) if args.sweep else None
    with warnings_printed():
        freqs, responses = netc.ac(circuit, outputs=args.output, sweep=sweep)
    metrics = netc.frequency_metrics(circuit, args.output, loop=args.loop) if args.metrics else None
    if args.plot:
        from netc.plots import bode

        functions = netc.ac_response_functions(circuit, args.output) if args.asymptotes else ()
        asymptotes = {h.output: h for h in functions}
        plot(bode, freqs, responses, args.plot, title=circuit.title, asymptotes=asymptotes or None)
    fmt = output_format(args)
    if fmt == "json":
        data = linearized_json(ac_json(freqs, responses, arrays=True), circuit)
        if metrics is not None:
            data["metrics"] = metrics_json(metrics)
        write_json(data, out)
        return 0
    if fmt == "csv":
        from netc.compiler.exporters.responses import responses_csv

        shown = shown_frequencies(freqs)
        out.write(responses_csv(shown, {s: np.asarray(y, dtype=complex) for s, y in responses.items()}, "freq"))
        return 0
    if fmt == "text":
        columns = [numbers(freqs)]
        header = ["freq [Hz]"]
        for s, y in responses.items():
            if s[1:2] != "(":  # a vector form (vdb(out), vp(out)...): real, shown as it is
                header.append(s)
                columns.append(numbers(np.real(y)))
                continue
            y = np.asarray(y, dtype=complex)
            with np.errstate(divide="ignore"):
                magnitude = 20 * np.log10(np.abs(y))  # 0 reads -inf
            header += [f"|{s}| [dB]", f"arg {s} [deg]"]
            columns += [numbers(magnitude), numbers(np.degrees(np.unwrap(np.angle(y))))]
        out.write(linearized_text(circuit) + column_table(header, columns))
    if metrics is not None:
        from netc.compiler.report.course import frequency_metrics_text

        out.write("".join(frequency_metrics_text(m) for m in metrics.values()))
    return 0


def table(header, rows) -> str:
    """Right-aligned columns under their headers, given as rows of strings."""
    return column_table(header, [list(column) for column in zip(*rows)] if rows else [[] for _ in header])


def column_table(header, columns) -> str:
    """Right-aligned columns under their headers, given as columns of strings (one format call a row)."""
    widths = [max(len(h), max(map(len, column), default=0)) for h, column in zip(header, columns)]
    line = "  ".join(f"{{:>{w}}}" for w in widths).format
    return "\n".join([line(*header), *map(line, *columns)]) + "\n"
