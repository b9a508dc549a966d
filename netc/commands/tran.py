"""``netc tran FILE``: the transient response on the ``tstep`` grid, or a step or impulse response."""

from __future__ import annotations

from ._common import (
    add_format_argument,
    add_netlist_argument,
    add_output_argument,
    add_plot_argument,
    load_circuit,
    output_format,
    plot,
    write_json,
)
from ._phase import phase_portrait, read_pair, read_state, with_state
from ._steps import add_step_arguments, stepped
from ._symbolic import add_closed_form_arguments, closed_form_lines, closed_form_of, prepare

__all__ = ["SUMMARY", "EXAMPLES", "LINEARIZED_NOTE", "add_arguments", "run", "read_time", "beside", "phase_run"]

SUMMARY = "transient response (.tran), or the response to a unit step or impulse of one source"
EXAMPLES = [
    "netc tran samples/course_first_order_step_rc.cir",
    'netc tran samples/course_series_rlc_ic_vc.cir --output "v(3)" --tstep 10u --tstop 5m --uic',
    "netc tran samples/opamp_sallen_key_lowpass.cir --step V1 --format csv",
    "netc tran samples/s0_ex6_1a_cr_highpass.cir --impulse V1 --format json",
    "netc tran samples/course_second_order_step_rlc.cir --step V1 --metrics",
    "netc tran samples/nonlinear/rectifier_smoothing.cir --linearized --plot rectifier.png",
    "netc tran samples/nonlinear/pendulum_friction_swing.cir --phase 'v(theta),v(omega)' "
    "--ic 'v(theta)=1 v(omega)=0' --ic 'v(theta)=3 v(omega)=0' --plot pendulum.png",
]

#: what the "linearized" responses are (the text output's last line, the JSON's "linearized" "note")
LINEARIZED_NOTE = (
    "the small-signal model at the DC operating point, driven by the sources' deviations from their DC values, "
    "the operating point added back"
)


def add_arguments(parser) -> None:
    add_netlist_argument(parser)
    add_output_argument(parser)
    parser.add_argument(
        "--tstep", metavar="T", help="output step [s], SPICE suffixes allowed (default: the .tran line)"
    )
    parser.add_argument("--tstop", metavar="T", help="stop time [s] (default: the .tran line)")
    parser.add_argument(
        "--uic", action="store_true", default=None, help="start from IC=/.ic instead of the operating point"
    )
    kind = parser.add_mutually_exclusive_group()
    kind.add_argument("--step", metavar="SRC", help="unit step of source SRC from rest, the others off")
    kind.add_argument("--impulse", metavar="SRC", help="unit impulse of source SRC; its delta term is reported apart")
    parser.add_argument(
        "--metrics",
        action="store_true",
        help="with --step: rise time (10-90 %%), overshoot, peak time, 2 %% settling time and final value of each "
        "output, from the exact response (not the grid)",
    )
    parser.add_argument(
        "--linearized",
        action="store_true",
        help="non-linear circuits: also simulate the small-signal model at the DC operating point (the "
        "operating point added back), beside the circuit itself",
    )
    parser.add_argument(
        "--phase",
        metavar="X,Y",
        help="the trajectories of two signals in a phase plane, e.g. 'v(x),v(y)', one per --ic (else the "
        "deck's .ic), with the equilibrium (the operating point); --plot draws them",
    )
    parser.add_argument(
        "--ic",
        action="append",
        metavar="STATE",
        help="an initial state 'v(x)=1 v(y)=0' replacing the deck's .ic lines; repeat for more --phase trajectories",
    )
    add_format_argument(parser, choices=("text", "json", "csv"), plots=True)
    add_closed_form_arguments(parser)
    add_plot_argument(parser, "the responses against time")
    add_step_arguments(parser)


def read_time(option: str, text: str | None) -> float | None:
    """A time given on the command line (``1u``, ``2.5m``, ``1e-3``) [s]; UsageError when unreadable."""
    from netc.console import UsageError
    from netc.netlist.values import read_number

    if text is None:
        return None
    number = read_number(text)
    if number is None or not number.value > 0:
        raise UsageError(f"{option} {text!r}: give a positive time, e.g. 1u or 1e-6")
    return number.value


@stepped
def run(args, out) -> int:
    import netc
    from netc.compiler.report import number, numbers
    from netc.console import UsageError
    from netc.results import metrics_json, tran_json

    from .ac import column_table

    if args.metrics and not args.step:
        raise UsageError("--metrics are those of a unit step response: give --step SRC too")
    nonlinear = [name for name, given in (("--linearized", args.linearized), ("--phase", args.phase),
                                          ("--ic", args.ic)) if given]  # fmt: skip
    if nonlinear and (args.step or args.impulse):
        raise UsageError(f"{nonlinear[0]} runs the deck's own sources: it cannot go with --step or --impulse")
    if args.ic and len(args.ic) > 1 and not args.phase:
        raise UsageError("several --ic are the starts of phase-plane trajectories: give --phase X,Y too")
    circuit = prepare(args, load_circuit(args))
    tstep, tstop = read_time("--tstep", args.tstep), read_time("--tstop", args.tstop)
    if args.phase:
        return phase_run(args, circuit, out, tstep=tstep, tstop=tstop)
    if args.ic:
        circuit = with_state(circuit, read_state(args.ic[0]))
    delta = linearized = None
    if args.step:
        time, responses = netc.step_response(circuit, args.step, tstep=tstep, tstop=tstop, outputs=args.output)
    elif args.impulse:
        time, responses, delta = netc.impulse_response(
            circuit, args.impulse, tstep=tstep, tstop=tstop, outputs=args.output
        )
    elif args.linearized:
        time, responses, linearized = netc.transient(circuit, tstep=tstep, tstop=tstop, uic=args.uic,
                                                     outputs=args.output, linearized=True)  # fmt: skip
    else:
        time, responses = netc.transient(circuit, tstep=tstep, tstop=tstop, uic=args.uic, outputs=args.output)
    metrics = netc.step_metrics(circuit, args.step, outputs=args.output) if args.metrics else None
    if args.plot:
        from netc.plots import time_plot

        plot(time_plot, time, responses, args.plot, title=circuit.title, linearized=linearized)
    closed = closed_form_of(args, circuit) if args.closed_form else None
    fmt = output_format(args)
    if fmt == "json":
        data = tran_json(time, responses, delta, arrays=True)
        if linearized is not None:
            data["linearized"] = {"note": LINEARIZED_NOTE, "outputs": {s: y.tolist() for s, y in linearized.items()}}
        if closed is not None:
            data["closed_form"] = closed.to_json()
        if metrics is not None:
            data["metrics"] = metrics_json(metrics)
        write_json(data, out)
        return 0
    if fmt == "csv":
        from netc.compiler.exporters.responses import responses_csv

        out.write(responses_csv(time, beside(responses, linearized), "time"))
        return 0
    if fmt == "text":
        columns = beside(responses, linearized)
        units = {s: "V" if s.lower().startswith("v(") else "A" for s in columns}
        header = ["time [s]"] + [f"{s} [{units[s]}]" for s in columns]
        out.write(column_table(header, [numbers(time)] + [numbers(y) for y in columns.values()]))
        if linearized is not None:
            out.write(f"linearized: {LINEARIZED_NOTE}\n")
    if metrics is not None:
        from netc.compiler.report.course import step_metrics_text

        out.write("".join(step_metrics_text(m) for m in metrics.values()))
    if fmt != "text":
        return 0
    if closed is not None:
        out.write(closed_form_lines(closed))
    if delta:
        terms = [f"{number(w)} delta(t) in {s}" for s, w in delta.items() if w != 0]
        if terms:
            out.write("plus " + ", ".join(terms) + "\n")
    return 0


def beside(responses: dict, linearized: dict | None) -> dict:
    """The responses, each followed by its linearized one (``SIG linearized``) when there are any."""
    if linearized is None:
        return responses
    return {name: y for s in responses for name, y in ((s, responses[s]), (f"{s} linearized", linearized[s]))}


def phase_run(args, circuit, out, *, tstep, tstop) -> int:
    """``--phase X,Y``: the trajectories from each ``--ic`` (else the deck's), as text, JSON or a plot."""
    from netc.compiler.report import number
    from netc.console import UsageError

    from ._common import output_format, plot, write_json
    from .ac import table

    fmt = output_format(args)
    if fmt == "csv":
        raise UsageError("--phase writes text or json (a table per trajectory), not csv")
    states = [read_state(text) for text in args.ic or []]
    phase = phase_portrait(circuit, read_pair(args.phase), states, linearized=args.linearized, tstep=tstep,
                           tstop=tstop, uic=args.uic)  # fmt: skip
    if args.plot:
        from netc.plots import phase_plot

        plot(phase_plot, phase, args.plot, title=circuit.title)
    if fmt == "json":
        write_json({"phase": phase}, out)
    elif fmt == "text":
        x, y = phase["x"], phase["y"]
        at = phase["equilibrium"]
        out.write(f"equilibrium (the DC operating point): {x} = {number(at[x])}, {y} = {number(at[y])}\n")
        for trajectory in phase["trajectories"]:
            columns = beside(trajectory["outputs"], trajectory.get("linearized"))
            start = " ".join(f"v({n})={number(v)}" for n, v in trajectory["ic"].items()) or "the deck's start"
            out.write(f"\nfrom {start}\n")
            rows = [[number(t)] + [number(c[k]) for c in columns.values()] for k, t in enumerate(trajectory["time"])]
            out.write(table(["time [s]"] + [f"{s} [V]" if s.startswith("v(") else f"{s} [A]" for s in columns], rows))
    return 0
