"""``.step`` cards and ``--param`` on every command that takes them: the command once per step.

The netlist is read once (``netc.deck``); each step builds its circuit
again with the step's values (``Deck.at``) and runs the command on it, so a
step's result is the command's result on the edited netlist. JSON is
``{"steps": [{"params": {NAME: value}, ...the command's JSON...}]}``; text
gives each step's output under a line naming its values.
"""

from __future__ import annotations

import functools
import io
import json

from netc.console import UsageError

from ._common import load_circuit, load_deck, output_format, write_json

__all__ = ["add_step_arguments", "stepped", "run_steps", "PARAM_HELP"]

PARAM_HELP = (
    "step NAME (a .param, TEMP, a source's DC value or a resistor) over VALUES and run once per value: "
    "a list 1k,2k,5k, a range START:STOP:STEP (1k:10k:1k) or dec:START:STOP:POINTS (dec:1k:1meg:5, oct: "
    "likewise); SPICE numbers (1meg, not 1M: M is milli). Repeat for nested steps (the first varies "
    "fastest); it joins the netlist's .step cards and replaces one of the same name"
)


def add_step_arguments(parser) -> None:
    parser.add_argument("--param", action="append", metavar="NAME=VALUES", help=PARAM_HELP)
    parser.add_argument("--runs", type=int, metavar="N",
                        help="Monte Carlo: N runs, agauss/gauss/aunif/unif drawing anew in each "
                        "(without --runs they give their nominal value)")  # fmt: skip
    parser.add_argument("--seed", type=int, metavar="S",
                        help="the Monte Carlo seed: the same seed gives the same runs (default: a random one, reported)")  # fmt: skip
    parser.add_argument("--limit", action="append", metavar="NAME=LO:HI",
                        help="Monte Carlo yield: a run passes when .meas NAME (or, for op, the signal) lies in "
                        "[LO, HI]; either bound may be left out (NAME=:1m); repeat for more")  # fmt: skip


def _steps(args, deck) -> list:
    from netc.netlist.steps import read_param_option

    steps = {s.name.lower(): s for s in deck.base.steps}
    for text in getattr(args, "param", None) or []:
        try:
            option = read_param_option(text)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
        steps[option.name.lower()] = option
    for step in steps.values():
        problem = deck.step_problem(step.name)
        if problem is not None and step.span is None:
            raise UsageError(f"--param {step.name}: {problem}")
        if problem is not None:
            import netc

            raise netc.NetlistError.at(step.span, f".step: {problem}")
    return list(steps.values())


def stepped(run):
    """Decorate a command's ``run(args, out)`` to run once per step (`run_steps`); with `add_step_arguments`."""

    @functools.wraps(run)
    def wrapper(args, out) -> int:
        return run_steps(run, args, out)

    return wrapper


def run_steps(run, args, out) -> int:
    """``run(args, out)`` once, or once per step of the netlist's ``.step`` cards and ``--param`` options.

    Each run is followed by the netlist's ``.meas`` cards of the command's analysis (`_measured`).
    """
    from netc.netlist.steps import step_points

    if getattr(args, "_circuit", None) is not None:  # a step's run, inside run_steps
        return run(args, out)
    deck = _read(args)
    if not hasattr(deck, "records"):  # a plain run: the circuit as read, its records let go
        args._circuit = deck
        return _once(run, args, out, None, deck)
    args._deck = deck
    steps = _steps(args, deck)
    if getattr(args, "runs", None) is not None:
        return _run_monte_carlo(run, args, out, deck, steps)
    if not steps:
        args._circuit = deck.base
        return _once(run, args, out, deck, deck.base)
    if (getattr(args, "format", "text") or "text") not in ("text", "json"):
        raise UsageError(f"--format {args.format}: stepped runs are written as text or json")
    path = getattr(args, "plot", None)
    if path and args.command not in _OVERLAID:
        raise UsageError(f"--plot with steps overlays ac, tran and dc responses, not {args.command}'s")
    try:
        points = step_points(steps)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if path:
        args.plot = None
        shown, args.format = args.format, "json"
        _overlay(args, [_stepped(run, args, deck, points)], path, deck.base.title)
        args.format = shown
        if shown is None:  # --plot alone writes the plot and no table, as a run without steps does
            return 0
    return _stepped(run, args, deck, points, out)


def _read(args):
    """The netlist as a deck when steps, runs or a dc sweep may build it again, else as a circuit.

    A file without ``.step`` cards, run without --param or --runs, is read as a
    circuit alone: a netlist of a million elements need not keep its records.
    (A netlist that fails to read is read again as a deck, whose ``.step param``
    cards may define what it uses.)
    """
    plain = not getattr(args, "param", None) and getattr(args, "runs", None) is None and args.command != "dc"
    if not plain or args.netlist == "-":
        return load_deck(args)
    import netc

    try:
        circuit = load_circuit(args)
    except netc.NetlistError:
        return load_deck(args)  # a .step param card may define what the netlist uses; else the same errors
    if not circuit.steps:
        return circuit
    return netc.deck(args.netlist, sandbox=getattr(args, "sandbox", None))  # its warnings are printed already


def _once(run, args, out, deck, circuit) -> int:
    buffer = io.StringIO()
    status = run(args, buffer)
    out.write(_measured(args, deck, circuit, buffer.getvalue()) if status == 0 else buffer.getvalue())
    return status


def _stepped(run, args, deck, points, out=None):
    """Each step's run: written to ``out`` as text or ``{"steps"}`` JSON, or (``out`` None) its JSON returned."""
    results = []
    for k, point in enumerate(points):
        args._circuit = deck.at(point)
        args._deck = deck.fixed(point)
        buffer = io.StringIO()
        status = run(args, buffer)
        if status != 0:
            return status
        written = _measured(args, args._deck, args._circuit, buffer.getvalue())
        if output_format(args) == "json":
            results.append({"params": dict(point), **json.loads(written)})
        else:
            out.write(f"{'' if k == 0 else chr(10)}step {k + 1}/{len(points)}: {_named(point)}\n{written}")
    if out is None:
        return results
    if output_format(args) == "json":
        write_json({"steps": results}, out)
    return 0


def _named(point) -> str:
    return ", ".join(f"{name}={value:.6g}" for name, value in point.items())


#: the commands whose --plot overlays the steps
_OVERLAID = ("ac", "tran", "dc")


def _overlay(args, runs, path, title) -> None:
    """One plot of every step's responses, each trace labelled by its signal and the step's values."""
    import numpy as np

    from netc import plots

    from ._common import plot

    (results,) = runs
    if isinstance(results, int):  # a step failed: its diagnostics are printed by the run itself
        return
    traces = {}
    for step in results:
        for signal, values in step["outputs"].items():
            label = f"{signal} [{_named(step['params'])}]"
            traces[label] = np.array(values["re"]) + 1j * np.array(values["im"]) if args.command == "ac" else values
    if args.command == "ac":
        plot(plots.bode, np.array(results[0]["freq"]), traces, path, title=title)
    elif args.command == "tran":
        plot(plots.time_plot, np.array(results[0]["time"]), traces, path, title=title)
    else:
        from netc.plots import sweep_plot

        sweep = results[0]["sweep"]
        plot(sweep_plot, np.array(sweep["values"]), traces, path, sweep["name"], title=title)


#: command -> the analysis its .meas cards name, and its title in ngspice's report
_MEASURED = {"tran": ("tran", "Transient Analysis"), "ac": ("ac", "AC Analysis"), "dc": ("dc", "DC Analysis")}


def _measured(args, deck, circuit, written: str) -> str:
    """The command's output with its ``.meas`` results: a ``"measurements"`` key in JSON, ngspice's lines in text."""
    command = getattr(args, "command", None)
    fmt = output_format(args) if hasattr(args, "format") else None
    if command not in _MEASURED or fmt not in ("text", "json"):
        return written
    analysis, title = _MEASURED[command]
    if not any(card.analysis == analysis for card in circuit.measures):
        return written
    if getattr(args, "step", None) or getattr(args, "impulse", None):  # a step or impulse response, not the .tran
        return written
    values = _measurements(args, deck, circuit, analysis)
    if fmt == "json":
        data = json.loads(written)
        data["measurements"] = values
        buffer = io.StringIO()
        write_json(data, buffer)
        return buffer.getvalue()
    lines = [f"{name:<20}=  {value:e}" if value == value else f"{name:<20}=  failed" for name, value in values.items()]
    return written + f"\n  Measurements for {title}\n\n" + "\n".join(lines) + "\n"


def _measurements(args, deck, circuit, analysis: str) -> dict[str, float]:
    """``netc.measure`` with the command line's own ranges (--tstep/--tstop, --sweep, --sweep2).

    The command has run already, so its options read (SPICE numbers; bad ones were refused by it).
    """
    import netc

    if analysis == "tran":
        return netc.measure(circuit, "tran", tstep=_number(args.tstep), tstop=_number(args.tstop), uic=args.uic or None)
    if analysis == "ac":
        sweep = None
        if args.sweep:
            kind, points, fstart, fstop = args.sweep.split()
            sweep = (kind.lower(), int(_number(points)), _number(fstart), _number(fstop))
        return netc.measure(circuit, "ac", sweep=sweep)
    return netc.measure(deck, "dc", sweep=args.sweep, sweep2=args.sweep2)


def _number(text: str | None) -> float | None:
    from netc.netlist.values import read_number

    return None if text is None else read_number(text).value


def _run_monte_carlo(run, args, out, deck, steps) -> int:
    """``--runs N [--seed S]``: the command once per run; JSON ``{"runs", "seed", "statistics"}``."""
    import secrets

    if args.runs < 1:
        raise UsageError(f"--runs {args.runs}: give at least one run")
    if steps:
        raise UsageError("--runs with .step or --param: run the Monte Carlo at one point (drop the steps)")
    if output_format(args) not in ("text", "json"):
        raise UsageError(f"--format {args.format}: Monte Carlo runs are written as text or json")
    if getattr(args, "plot", None):
        raise UsageError("--plot draws one run; drop --plot with --runs")
    limits = [_limit(text) for text in args.limit or []]
    seed = args.seed if args.seed is not None else secrets.randbits(31)
    results = []
    for k in range(args.runs):
        args._circuit = deck.monte_carlo(k, seed)
        args._deck = _RunDeck(deck, k, seed)
        buffer = io.StringIO()
        status = run(args, buffer)
        if status != 0:
            return status
        written = _measured(args, args._deck, args._circuit, buffer.getvalue())
        if output_format(args) == "json":
            results.append(json.loads(written))
        else:
            out.write(f"{'' if k == 0 else chr(10)}run {k + 1}/{args.runs} (seed {seed})\n{written}")
    from netc.results import run_yield

    if output_format(args) == "json":
        from netc.results import run_statistics

        data = {"runs": results, "seed": seed, "statistics": run_statistics(results)}
        if limits:
            data["yield"] = run_yield(results, limits)
        write_json(data, out)
    elif limits:
        out.write(f"\nyield: {run_yield(results, limits):.6g} of {args.runs} runs within the limits\n")
    return 0


def _limit(text: str) -> tuple[str, float, float]:
    """``NAME=LO:HI`` of ``--limit`` -> (name, lo, hi), a missing bound infinite; UsageError otherwise."""
    import math

    name, equals, bounds = text.partition("=")
    low, colon, high = bounds.partition(":")
    try:
        if not (name.strip() and equals and colon):
            raise ValueError
        return name.strip(), _bound(low, -math.inf), _bound(high, math.inf)
    except (ValueError, AttributeError):
        raise UsageError(f"--limit {text!r}: write NAME=LO:HI, e.g. vout=0.9:1.1 or delay=:1u") from None


def _bound(text: str, default: float) -> float:
    return default if not text.strip() else _number(text.strip())


class _RunDeck:
    """A deck whose circuits are one Monte Carlo run's (the dc sweep inside a run builds them)."""

    def __init__(self, deck, run: int, seed: int):
        self.deck, self.run, self.seed = deck, run, seed
        self.base = deck.monte_carlo(run, seed)

    def circuit(self, params=None, *, temperature=None):
        extra = dict(params or {}) | ({} if temperature is None else {"temp": temperature})
        return self.deck.monte_carlo(self.run, self.seed, extra)
