"""What a hostile or broken netlist may lead to, and a runner that checks it, with a deadline.

The only outcomes allowed for any text: a result, or a ``netc.NetcError``
whose diagnostics explain it. A `NetlistError` (the text is wrong) must put
every error at a real place of the input: a file, a line that exists and a
column within it (or just past its end). A `CircuitError` (the circuit as a
whole has no model) must at least say something. Any other exception is a
bug and propagates; a run past its deadline raises `Hang`.
"""

from __future__ import annotations

import re
import signal
from contextlib import contextmanager
from dataclasses import dataclass, field

import netc
from netc.netlist.diagnostics import CircuitError, Diagnostic, NetcError, NetlistError

__all__ = ["Hang", "Outcome", "deadline", "run_pipeline", "check_diagnostics", "check_cli", "source_lines"]

#: ``FILE:LINE:COL: error: message``
_POSITIONED = re.compile(r"^.+:\d+:\d+: error: \S")
#: the stages after parsing, in order; each runs whatever the others did
STAGES = ("compile", "tf", "op", "ac")


class Hang(BaseException):
    """A run went past its deadline (a BaseException, so no ``except Exception`` in netc can swallow it)."""


@contextmanager
def deadline(seconds: float, what: str = "run"):
    """Raise `Hang` in the main thread if the block takes longer than ``seconds`` of wall time."""

    def expire(signum, frame):
        raise Hang(f"{what} still running after {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@dataclass
class Outcome:
    """What each stage gave: ``"ok"``, ``"netlist error"`` or ``"circuit error"``, with the diagnostics."""

    stages: dict[str, str] = field(default_factory=dict)
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def summary(self) -> str:
        """The furthest stage reached and how it ended, e.g. ``"tf: circuit error"``."""
        stage, result = list(self.stages.items())[-1]
        return f"{stage}: {result}"


def source_lines(text: str) -> list[str]:
    """The physical lines of ``text`` as the preprocessor numbers them."""
    if text.startswith("\ufeff"):
        text = text[1:]
    return text.replace("\r\n", "\n").replace("\r", "\n").split("\n")


def check_diagnostics(diagnostics, text: str, filename: str) -> None:
    """Assert that every diagnostic is positioned at a real place of ``text`` (when it is in ``filename``).

    Raises
    ------
    AssertionError
        Naming the diagnostic that has no position or points outside the text.
    """
    lines = source_lines(text)
    for diagnostic in diagnostics:
        span = diagnostic.span
        assert diagnostic.message.strip(), f"empty message: {diagnostic}"
        assert span is not None, f"unpositioned front-end diagnostic: {diagnostic.format()}"
        assert span.file and span.line >= 1 and span.column >= 1, f"bad position: {diagnostic.format()}"
        if span.file == filename:
            assert span.line <= len(lines), f"line past the end of the text: {diagnostic.format()}"
            assert span.column <= len(lines[span.line - 1]) + 1, (
                f"column past the end of its line: {diagnostic.format()}"
            )


def run_pipeline(text: str, *, filename: str = "fuzz.cir", analyses: bool = False, timeout: float = 10.0,
                 sandbox: str | None = None) -> Outcome:  # fmt: skip
    """Parse ``text``, then compile it and take its transfer functions (and, with ``analyses``, op and ac).

    Each stage runs whatever the one before it gave (a compile refused for
    one output does not stop ``tf``); the whole run has ``timeout`` seconds.

    Raises
    ------
    AssertionError
        When an error or warning breaks the rules of the module docstring.
    Hang
        When the run takes longer than ``timeout``.
    Exception
        Whatever netc raised that is not a ``NetcError``: a bug.
    """
    outcome = Outcome()
    with deadline(timeout, "the pipeline"):
        try:
            circuit = netc.parse(text, filename=filename, sandbox=sandbox)
        except NetlistError as exc:
            check_diagnostics(exc.errors, text, filename)
            outcome.stages["parse"] = "netlist error"
            outcome.diagnostics = list(exc.diagnostics)
            return outcome
        check_diagnostics(circuit.diagnostics, text, filename)
        outcome.stages["parse"] = "ok"
        outcome.diagnostics = list(circuit.diagnostics)
        calls = {
            "compile": lambda: netc.compile(circuit),
            "tf": lambda: netc.transfer_functions(circuit),
            "op": lambda: netc.operating_point(circuit),
            "ac": lambda: netc.ac(circuit, [1.0, 1e3, 1e6]),
        }
        for stage in STAGES if analyses else STAGES[:2]:
            try:
                calls[stage]()
                outcome.stages[stage] = "ok"
            except CircuitError as exc:
                assert exc.errors and all(d.message.strip() for d in exc.errors), (
                    f"{stage}: CircuitError without a message"
                )
                outcome.stages[stage] = "circuit error"
            except NetcError as exc:
                check_diagnostics(exc.errors, text, filename)
                outcome.stages[stage] = "netlist error"
    return outcome


def check_cli(status: int, stdout: str, stderr: str) -> str:
    """Assert that one ``netc`` run ended as DESIGN.md says; return ``"result"``, ``"positioned error"`` or ``"circuit error"``.

    Exit 0 with output, or exit 1 with nothing on standard output and an
    error on standard error: ``PATH:LINE:COL: error: ...`` (or, for a
    problem of the whole circuit, ``error: ...``). Never another status,
    never a traceback, never an internal error.
    """
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr
    assert status in (0, 1), f"exit status {status}: {stderr}"
    if status == 0:
        assert stdout, "exit 0 without output"
        return "result"
    assert stdout == "", f"output written for a rejected netlist: {stdout[:200]}"
    lines = stderr.splitlines()
    if any(_POSITIONED.match(line) for line in lines):
        return "positioned error"
    assert any(line.startswith("error: ") for line in lines), f"exit 1 without an error message: {stderr}"
    return "circuit error"
