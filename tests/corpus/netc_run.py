"""What netc does with a deck, stage by stage: load it, its operating point, its model, its AC response.

Each stage runs through netc's public API and ends ``ok``, ``refused`` (a
``NetcError``, whose first error is kept as netc prints it) or ``crashed``
(any other exception: the CLI would print ``internal error``; the innermost
frame inside netc is kept, to say where). A stage that cannot start because an
earlier one failed is not run. The stages ask for the signals ngspice gave, so
that every number has a reference.
"""

from __future__ import annotations

import re
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import netc

from .decks import ROOT

__all__ = ["OK", "REFUSED", "CRASHED", "Stage", "NetcRun", "run_netc"]

OK, REFUSED, CRASHED = "ok", "refused", "crashed"

#: netc's own folders, where a crash is located
_PACKAGES = tuple(str(ROOT / folder) for folder in ("netlist", "compiler", "solvers", "netc"))
_POSITIONED = re.compile(r"^(?P<file>.+):(?P<line>\d+):(?P<column>\d+): error: ")


@dataclass(frozen=True)
class Stage:
    """How one stage ended: ``status`` is OK, REFUSED or CRASHED; ``message`` says why it did not succeed."""

    status: str
    message: str = ""
    positioned: bool = False
    seconds: float = 0.0  #: the stage's processor time


@dataclass
class NetcRun:
    """netc's answers for one deck, each None when its stage did not succeed.

    ``op`` maps netc's every signal (lower case) to its value; ``model`` is the
    compiled ``StateSpace`` with ``model_notes`` saying which outputs it left
    out; ``freqs``/``ac`` the AC response at ngspice's frequencies.
    """

    path: Path
    stages: dict[str, Stage] = field(default_factory=dict)
    circuit: object = None
    op: dict[str, float] | None = None
    model: object = None
    model_notes: list[str] = field(default_factory=list)
    ac: dict[str, np.ndarray] | None = None

    @property
    def seconds(self) -> float:
        return sum(stage.seconds for stage in self.stages.values())


def run_netc(
    path: Path,
    signals: Sequence[str],
    freqs: np.ndarray,
    *,
    report: Callable[[str], None] = lambda stage: None,
) -> NetcRun:
    """Load the deck at ``path``; its op, model (``signals`` as outputs) and AC response at ``freqs`` [Hz].

    ``report(stage)`` is called as each stage starts (the parallel runner's clock).
    """
    run = NetcRun(path)
    report("load")
    run.circuit = _stage(run, "load", lambda: netc.load(path))
    if run.circuit is None:
        return run
    report("op")
    op = _stage(run, "op", lambda: netc.operating_point(run.circuit))
    run.op = None if op is None else {signal.lower(): value for signal, value in op.items()}
    known = _known_signals(run.circuit, run.op)
    wanted = [signal for signal in signals if signal in known]
    report("compile")
    run.model = _stage(run, "compile", lambda: _compile(run, wanted))
    if len(freqs):
        report("ac")
        ac = _stage(run, "ac", lambda: netc.ac(run.circuit, freqs, outputs=wanted)[1])
        run.ac = None if ac is None else {signal.lower(): values for signal, values in ac.items()}
    return run


def _known_signals(circuit, op: dict[str, float] | None) -> set[str]:
    """The signals netc knows: its op's, or (when the op failed) every node voltage and element current."""
    if op is not None:
        return set(op)
    from netc.compiler import all_signals

    return {str(signal).lower() for signal in all_signals(circuit)}


def _compile(run: NetcRun, outputs: list[str]):
    """The model with every output; with the node voltages only when netc refuses some current as an output.

    A current can need an input's derivative (a capacitor straight across a
    source), which (A, B, C, D) cannot express; netc refuses such an output by
    design, and the model is then checked on the voltages.
    """
    try:
        return netc.compile(run.circuit, outputs=outputs)
    except netc.NetcError as exc:
        voltages = [signal for signal in outputs if signal.startswith("v(")]
        if len(voltages) == len(outputs):
            raise
        model = netc.compile(run.circuit, outputs=voltages)
        run.model_notes.append(f"currents left out of the model: {_first_error(exc)[0]}")
        return model


def _stage(run: NetcRun, name: str, action: Callable[[], object]):
    """Run one stage, record how it ended, return its value (None unless it succeeded)."""
    start = time.process_time()
    try:
        value = action()
    except netc.NetcError as exc:
        message, positioned = _first_error(exc)
        run.stages[name] = Stage(REFUSED, message, positioned, time.process_time() - start)
        return None
    except Exception as exc:  # noqa: BLE001 - a crash is what this records
        run.stages[name] = Stage(CRASHED, _crash(exc), False, time.process_time() - start)
        return None
    run.stages[name] = Stage(OK, "", False, time.process_time() - start)
    return value


def _first_error(exc: netc.NetcError) -> tuple[str, bool]:
    """The first error as netc prints it (its first line), and whether it is ``FILE:LINE:COL: error:`` of a file."""
    errors = exc.errors or exc.diagnostics
    if not errors:
        return f"{type(exc).__name__} without a diagnostic", False
    text = errors[0].format().splitlines()[0]
    match = _POSITIONED.match(text)
    return text, match is not None and Path(match["file"]).is_file()


def _crash(exc: BaseException) -> str:
    """``Type: message (file:line in function)``, the frame being the innermost one in netc's own code."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename.startswith(_PACKAGES)]
    where = ""
    if frames:
        frame = frames[-1]
        where = f" ({Path(frame.filename).relative_to(ROOT)}:{frame.lineno} in {frame.name})"
    message = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {message}{where}"
