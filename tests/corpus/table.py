"""The corpus check as text: one line per deck, and a summary of outcomes and worst errors."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from .check import COMPILED, EXPECTED, DeckReport, violations

__all__ = ["HEADER", "line", "details", "summary"]

_COMPARISONS = ("op", "ac", "model", "model dc")
_WIDTH = 44

HEADER = f"{'deck':{_WIDTH}} {'kind':15} {'netc':9} " + " ".join(f"{c:>8}" for c in _COMPARISONS) + "   time  verdict"


def _error(report: DeckReport, name: str) -> str:
    worst = report.errors.get(name)
    return f"{worst.error:8.1e}" if worst is not None else f"{'-':>8}"


def line(report: DeckReport) -> str:
    """``deck kind outcome op ac model dc time verdict``; the verdict is ``ok`` or the first violation."""
    problems = violations(report)
    verdict = (
        "ok" if not problems else f"FAIL: {problems[0]}" + (f" (+{len(problems) - 1})" if len(problems) > 1 else "")
    )
    if not problems and report.outcome != COMPILED and report.message:
        verdict = f"ok: {report.message}"
    errors = " ".join(_error(report, name) for name in _COMPARISONS)
    return f"{report.deck:{_WIDTH}} {report.kind:15} {report.outcome:9} {errors} {report.seconds:6.2f}s  {verdict}"


def details(report: DeckReport) -> list[str]:
    """Every violation, worst error, stage and note of one deck, indented."""
    lines = [f"    violation: {problem}" for problem in violations(report)]
    lines += [f"    {name} error: {worst}" for name, worst in report.errors.items()]
    lines += [
        f"    {name}: {stage.status}" + (f": {stage.message}" if stage.message else "")
        for name, stage in report.stages.items()
    ]
    lines += [f"    note: {note}" for note in report.notes]
    if report.devices:
        lines.append(f"    devices beyond R, L, C, K and sources: {', '.join(report.devices)}")
    if report.reference_failure or report.op_failure:
        lines.append(f"    ngspice: {report.reference_failure or report.op_failure}")
    return lines


def summary(reports: Sequence[DeckReport], *, worst: int = 5) -> list[str]:
    """Counts by kind and outcome, the decks that break the contract, the worst errors, the slowest decks."""
    lines = [f"{len(reports)} decks"]
    for kind, expected in EXPECTED.items():
        of_kind = [r for r in reports if r.kind == kind]
        if of_kind:
            outcomes = Counter(r.outcome for r in of_kind)
            good = sum(not violations(r) for r in of_kind)
            counts = ", ".join(f"{n} {outcome}" for outcome, n in sorted(outcomes.items()))
            lines.append(f"  {kind} ({len(of_kind)}, must {expected}): {counts}; {good} meet the contract")
    others = [r for r in reports if r.kind not in EXPECTED]
    if others:
        lines.append(f"  unknown kind ({len(others)}): {', '.join(r.deck for r in others)}")
    failing = [r for r in reports if violations(r)]
    lines.append(f"{len(failing)} decks break the contract" + (":" if failing else ""))
    lines += [f"  {r.deck}: {'; '.join(violations(r))}" for r in failing]
    for name in _COMPARISONS:
        ranked = sorted((r for r in reports if name in r.errors), key=lambda r: r.errors[name].error, reverse=True)
        if ranked:
            lines.append(f"worst {name} errors ({len(ranked)} decks compared):")
            lines += [f"  {r.errors[name]}  {r.deck}" for r in ranked[:worst]]
    slowest = sorted(reports, key=lambda r: r.seconds, reverse=True)[:worst]
    lines.append("slowest in netc (processor time): " + ", ".join(f"{r.deck} {r.seconds:.1f} s" for r in slowest))
    return lines
