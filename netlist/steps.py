"""Parameter steps: LTspice's ``.step`` card and the command line's ``--param NAME=VALUES``.

``.step`` as LTspice reads it::

    .step [lin] param NAME START STOP STEP      .step NAME START STOP STEP
    .step dec|oct param NAME START STOP POINTS  (POINTS per decade or octave)
    .step param NAME list V1 V2 ...             .step temp list 0 27 85

After ``param``, NAME is a parameter (defined by the step when the netlist
has no ``.param`` of it); without, ``temp``, an independent source (its DC
value), a resistor (its resistance) or a parameter the netlist defines. Several cards nest, the first varying fastest, as LTspice
steps them. ``--param`` VALUES are ``1k,2k,5k`` (a list), ``1k:10k:1k``
(START:STOP:STEP) or ``dec:1k:1M:5`` (``oct:`` likewise), SPICE numbers all.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import NamedTuple

from .diagnostics import NetlistError, Span
from .preprocess import Card
from .sweeps import linear_values, log_values, sweep_count
from .values import read_number

__all__ = ["StepCard", "read_step_card", "read_param_option", "step_points", "MAX_STEPS"]

#: at most this many steps from one card or option (the product of nested ones is checked too)
MAX_STEPS = 100_000


class StepCard(NamedTuple):
    """One stepped quantity: its name as written, its values in order, and whether ``param`` named it a parameter."""

    name: str
    values: tuple[float, ...]
    span: Span | None
    param: bool = False


def _numbers(words: Sequence[str], span: Span | None, what: str) -> list[float]:
    numbers = [read_number(w) for w in words]
    for word, number in zip(words, numbers):
        if number is None:
            raise NetlistError.at(span, f"{what}: cannot read {word!r} as a number",
                                  "write SPICE numbers (1k, 2.2u); .step takes no expressions")  # fmt: skip
    return [n.value for n in numbers]


def _values(kind: str, numbers: list[float], span: Span | None, what: str) -> tuple[float, ...]:
    """The values of a ``lin``/``dec``/``oct`` range or a ``list``, checked."""
    if kind == "list":
        if not numbers:
            raise NetlistError.at(span, f"{what}: the list has no values")
        return tuple(numbers)
    if len(numbers) != 3:
        raise NetlistError.at(span, f"{what}: a {kind} range takes three numbers, not {len(numbers)}",
                              "START STOP STEP, or START STOP POINTS for dec and oct")  # fmt: skip
    start, stop, third = numbers
    if kind == "lin":
        count = sweep_count(start, stop, third)
        if count == 0:
            raise NetlistError.at(span, f"{what}: the step {third:g} does not lead from {start:g} to {stop:g}")
        values = () if count > MAX_STEPS else tuple(linear_values(start, stop, third))
    else:
        if start <= 0 or stop < start or third < 1 or third != int(third):
            raise NetlistError.at(span, f"{what}: a {kind} range needs 0 < START <= STOP and a whole number of points")
        values = () if third * 30 > MAX_STEPS else tuple(log_values(kind, third, start, stop))
    if not values or len(values) > MAX_STEPS:
        raise NetlistError.at(span, f"{what}: more than {MAX_STEPS} steps", "give a larger step or fewer points")
    return values


def read_step_card(card: Card) -> StepCard:
    """The `StepCard` of a ``.step`` card (see the module docstring).

    Raises
    ------
    NetlistError
        At the card, when it is not one of LTspice's forms.
    """
    span = Span(card.file, card.line, card.column)
    words = card.text.split()[1:]
    kind = "lin"
    if words and words[0].lower() in ("lin", "dec", "oct"):
        kind, words = words[0].lower(), words[1:]
    param = bool(words) and words[0].lower() == "param"
    if param:
        words = words[1:]
    if len(words) >= 2 and words[1].lower() == "list":
        name, kind, rest = words[0], "list", words[2:]
    elif words:
        name, rest = words[0], words[1:]
    else:
        raise NetlistError.at(span, ".step: what is stepped is missing", "write .step param NAME START STOP STEP")
    return StepCard(name, _values(kind, _numbers(rest, span, ".step"), span, f".step {name}"), span, param)


def read_param_option(text: str) -> StepCard:
    """``NAME=VALUES`` of ``--param`` (see the module docstring).

    Raises
    ------
    ValueError
        When ``text`` is not of that form (command-line misuse).
    """
    name, equals, values = text.partition("=")
    name = name.strip()
    if not equals or not name or not values.strip():
        raise ValueError(f"--param {text!r}: write NAME=VALUES, e.g. R1=1k,2k,5k or R=1k:10k:1k or R=dec:1k:1M:5")
    parts = [p.strip() for p in values.split(":")]
    kind = parts[0].lower() if parts[0].lower() in ("dec", "oct", "lin") else None
    try:
        if kind is None and len(parts) == 1:
            return StepCard(
                name, _values("list", _numbers(parts[0].split(","), None, "--param"), None, "--param"), None
            )
        numbers = _numbers(parts[1:] if kind else parts, None, f"--param {name}")
        return StepCard(name, _values(kind or "lin", numbers, None, f"--param {name}"), None)
    except NetlistError as exc:
        raise ValueError(exc.diagnostics[0].message) from None


def step_points(steps: Sequence[StepCard]) -> list[dict[str, float]]:
    """Every combination of the steps' values, the first step varying fastest: name -> value per point.

    Raises
    ------
    ValueError
        When the combinations number more than `MAX_STEPS`.

    Examples
    --------
    >>> a, b = StepCard("a", (1.0, 2.0), None), StepCard("b", (10.0, 20.0), None)
    >>> step_points([a, b])
    [{'a': 1.0, 'b': 10.0}, {'a': 2.0, 'b': 10.0}, {'a': 1.0, 'b': 20.0}, {'a': 2.0, 'b': 20.0}]
    """
    total = 1
    for step in steps:
        total *= len(step.values)
    if total > MAX_STEPS:
        raise ValueError(f"the steps make {total} combinations, more than {MAX_STEPS}")
    names = [s.name for s in steps]
    points = []
    for combination in itertools.product(*(s.values for s in reversed(steps))):
        values = dict(zip(reversed(names), combination))
        points.append({name: values[name] for name in names})
    return points
