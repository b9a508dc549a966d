"""``netc tf FILE``: transfer functions H(s) for every (input, output) pair."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_output_argument,
    add_pade_argument,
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
    "netc tf samples/opamp_mfb_bandpass.cir --plot bode.svg --kind bode --asymptotes",
    "netc tf samples/s2_ex2_2_lag_controller.cir --plot nyquist.png --kind nyquist",
]

#: what --plot --kind draws, by netc.plots function
KINDS = {"pz": "pole_zero_map", "bode": "bode", "nyquist": "nyquist", "rootlocus": "root_locus"}


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_pade_argument(parser)
    parser.add_argument(
        "--input", action="append", metavar="SRC", help="an independent source (default: all); repeat for more"
    )
    add_output_argument(parser)
    add_format_argument(parser)
    add_plot_argument(parser, "a pole-zero map (or the plot --kind names)")
    parser.add_argument(
        "--kind",
        choices=tuple(KINDS),
        default="pz",
        help="with --plot: pz (poles and zeros, the default), bode (of each H), nyquist or rootlocus "
        "(each H read as a loop gain L: the poles of 1 + k L for k >= 0)",
    )
    parser.add_argument("--asymptotes", action="store_true", help="with --kind bode: the straight-line asymptotes too")
    add_symbolic_arguments(parser)
    parser.add_argument(
        "--sensitivity",
        action="store_true",
        help="also the sensitivity of every pole, zero and DC gain to every element value, ranked",
    )
    add_step_arguments(parser)


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import transfer_text
    from netc.console import UsageError
    from netc.results import linearized_json, linearized_text, tf_json

    if (args.kind != "pz" or args.asymptotes) and not args.plot:
        raise UsageError("--kind and --asymptotes choose what --plot draws: give --plot FILE too")
    if args.asymptotes and args.kind != "bode":
        raise UsageError("--asymptotes are drawn on a Bode plot: give --kind bode")
    circuit, inputs, outputs, card = netc.transfer_defaults(prepare(args, load_circuit(args)), args.input, args.output)
    functions = netc.transfer_functions(circuit, inputs=inputs, outputs=outputs)
    quantities = netc.dc_transfers(circuit, functions) if card else [None] * len(functions)  # .tf/.pz decks
    sensitivities = netc.pole_sensitivity(circuit, inputs, outputs) if args.sensitivity else [None] * len(functions)
    symbolic = None
    if args.symbolic is not None:
        symbolic = netc.symbolic_transfer_functions(circuit, inputs, outputs, symbols=symbols_of(args))
    report_warnings(functions.diagnostics)
    if args.plot:
        _plot(args, functions, circuit.title)
    if args.format == "json":
        data = linearized_json(tf_json(functions), circuit)
        for entry, h in zip(data["transfer_functions"], symbolic or ()):
            entry.update(transfer_extras(h))
        for entry, q in zip(data["transfer_functions"], quantities):
            entry.update(q.to_json() if q else {})
        for entry, sensitivity in zip(data["transfer_functions"], sensitivities):
            entry.update({"sensitivities": sensitivity.to_json()} if sensitivity else {})
        write_json(data, out)
    else:
        texts = [
            _delayed(transfer_text(h), getattr(h, "delay", 0.0)) + _dc_lines(q) + _sensitivity_lines(z)
            for h, q, z in zip(functions, quantities, sensitivities)
        ]
        out.write(linearized_text(circuit) + "\n".join(texts))
        out.write("".join("\n" + transfer_lines(h) for h in symbolic or ()))
    return 0


def _plot(args, functions, title: str) -> None:
    """Draw the --kind of plot of the functions; a Bode plot spans two decades beyond their poles and zeros."""
    import numpy as np

    import netc.plots

    if args.kind != "bode":
        plot(getattr(netc.plots, KINDS[args.kind]), functions, args.plot, title=title)
        return
    roots = np.abs(np.concatenate([np.concatenate([h.poles, h.zeros]) for h in functions]))
    roots = roots[roots > 0]
    low, high = (roots.min() / 100, roots.max() * 100) if roots.size else (0.01, 100.0)
    freqs = np.geomspace(low, high, 401) / (2 * np.pi)
    names = [f"{h.output}/{h.input}" if len(functions) > 1 else h.output for h in functions]
    responses = {name: h(2j * np.pi * freqs) for name, h in zip(names, functions)}
    asymptotes = dict(zip(names, functions)) if args.asymptotes else None
    plot(netc.plots.bode, freqs, responses, args.plot, title=title, asymptotes=asymptotes)


def _delayed(text: str, delay: float) -> str:
    """A function that is a rational G(s) times a pure delay, as the notes write it: H(s) = G(s) e^(-s T)."""
    if not delay:
        return text
    from netc.compiler.report import number

    head, fraction, rest = text.split("\n", 2)
    return f"{head}\n  = G(s) e^(-s T), a pure delay T = {number(delay)} s\nG(s) {fraction.lstrip()}\n{rest}"


def _dc_lines(quantities) -> str:
    """ngspice's ``.tf`` report (``transfer_function = ...``) under a function; empty without a ``.tf``/``.pz`` card."""
    if quantities is None:
        return ""
    from netc.compiler.report import number

    lines = [f"{name} = {'undefined' if v is None else number(v)}" for name, v in quantities.ngspice.items()]
    return "\n  DC (.tf): " + "\n            ".join(lines) + "\n"


def _sensitivity_lines(sensitivity, *, shown: int = 5) -> str:
    """The largest normalized sensitivities (value/root) d(root)/d(value) of each pole, zero and the DC gain."""
    if sensitivity is None:
        return ""
    from netc.compiler.report import number

    def shown_number(z) -> str:
        z = complex(z)
        return number(z.real) if z.imag == 0 else f"{number(z.real)}{'+' if z.imag > 0 else '-'}{number(abs(z.imag))}j"

    def ranked(normalized) -> str:
        items = [(name, z) for name, z in normalized.items() if z is not None and abs(z) > 0][:shown]
        return ", ".join(f"{name} {shown_number(z)}" for name, z in items) or "none"

    lines = ["  sensitivities, (x/p) dp/dx, largest first:"]
    lines += [f"    pole {shown_number(p.root)}: {ranked(p.normalized)}" for p in sensitivity.poles]
    lines += [f"    zero {shown_number(z.root)}: {ranked(z.normalized)}" for z in sensitivity.zeros]
    lines.append(f"    DC gain: {ranked(sensitivity.gain_normalized)}")
    return "\n".join(lines) + "\n"
