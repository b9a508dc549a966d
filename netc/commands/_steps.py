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

from ._common import load_deck, write_json

__all__ = ["add_step_arguments", "stepped", "run_steps", "PARAM_HELP"]

PARAM_HELP = (
    "step NAME (a .param, TEMP, a source's DC value or a resistor) over VALUES and run once per value: "
    "a list 1k,2k,5k, a range START:STOP:STEP (1k:10k:1k) or dec:START:STOP:POINTS (dec:1k:1meg:5, oct: "
    "likewise); SPICE numbers (1meg, not 1M: M is milli). Repeat for nested steps (the first varies "
    "fastest); it joins the netlist's .step cards and replaces one of the same name"
)


def add_step_arguments(parser) -> None:
    parser.add_argument("--param", action="append", metavar="NAME=VALUES", help=PARAM_HELP)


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
    """``run(args, out)`` once, or once per step of the netlist's ``.step`` cards and ``--param`` options."""
    from netc.netlist.steps import step_points

    if getattr(args, "_circuit", None) is not None:  # a step's run, inside run_steps
        return run(args, out)
    deck = load_deck(args)
    args._deck = deck
    steps = _steps(args, deck)
    if not steps:
        args._circuit = deck.base
        return run(args, out)
    if getattr(args, "format", "text") not in ("text", "json"):
        raise UsageError(f"--format {args.format}: stepped runs are written as text or json")
    if getattr(args, "plot", None):
        raise UsageError("--plot draws one run; give a single --param value, or drop --plot")
    try:
        points = step_points(steps)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    results = []
    for k, point in enumerate(points):
        args._circuit = deck.at(point)
        args._deck = deck.fixed(point)
        buffer = io.StringIO()
        status = run(args, buffer)
        if status != 0:
            return status
        if args.format == "json":
            results.append({"params": dict(point), **json.loads(buffer.getvalue())})
        else:
            named = ", ".join(f"{name}={value:.6g}" for name, value in point.items())
            out.write(f"{'' if k == 0 else chr(10)}step {k + 1}/{len(points)}: {named}\n{buffer.getvalue()}")
    if args.format == "json":
        write_json({"steps": results}, out)
    return 0
