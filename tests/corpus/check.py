"""One deck checked against ngspice, and the contract every deck of the corpus must meet.

What is expected of a deck depends on its kind (:mod:`.reference`), in one
table, :data:`EXPECTED`: a linear deck compiles and agrees with ngspice at the
operating point, in AC and through its state-space model; a non-linear deck
either compiles (its small-signal model at the operating point) or is refused
with a positioned message (a device or a model netc does not have, no
operating point), and never crashes; an invalid deck is refused with a
positioned message. A non-linear deck's numbers are not compared here: its
model is in deviations from the operating point (no DC gain to hold against
ngspice's op), and ngspice's reference runs at its default reltol; the
operating points are compared at tight tolerances in tests/nonlinear, the
small-signal responses in tests/linearized.

What is compared, for a deck that netc loads:

- op: every node voltage and branch current ngspice keeps, against netc's
  operating point; where ngspice's DC equations are singular, netc must refuse
  its operating point too.
- ac: the same signals at ngspice's frequencies (the deck's ``.ac`` card, or
  :data:`~.reference.DEFAULT_SWEEP`), every source with an AC value driving.
- model: the compiled ``StateSpace``'s ``C (jωI - A)^-1 B u + D u`` against
  ngspice's AC (at up to :data:`~.agreement.MODEL_POINTS` of its frequencies),
  and its DC gain ``D u - C A^-1 B u`` against ngspice's operating point,
  except where a resistor has an AC resistance (``ac=``) of its own: the model
  is small-signal and uses it, as ngspice's AC does, while the operating
  point uses R, so that model is held against the AC only. An output whose DC
  gain compile's warning says the model cannot resolve is held to the bound
  that warning prints (:func:`~.agreement.printed_dc_bounds`), and the report
  says so in its notes.

A deck with no AC source (ngspice's AC is zero throughout and no netc source
has an AC value) has no AC to compare: only its op and its model's DC gain are.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import agreement
from .netc_run import CRASHED, OK, REFUSED, NetcRun, Stage, run_netc
from .reference import INVALID, LINEAR, NONLINEAR, Reference, run_reference

__all__ = [
    "AGREE",
    "REFUSE",
    "LINEARIZE",
    "EXPECTED",
    "TOLERANCES",
    "SECONDS",
    "COMPILED",
    "TIMED_OUT",
    "NOT_CHECKED",
    "DeckReport",
    "check_deck",
    "violations",
]

AGREE, REFUSE, LINEARIZE = "agree", "refuse", "linearize or refuse"

#: what netc must do with each kind of deck
EXPECTED = {LINEAR: AGREE, NONLINEAR: LINEARIZE, INVALID: REFUSE}

#: largest error (see :mod:`.agreement`) each comparison may show
TOLERANCES = {"op": 1e-9, "ac": 1e-6, "model": 1e-6, "model dc": 1e-6}

#: the longest netc may take on any deck [s]
SECONDS = 60.0

#: netc's outcomes besides REFUSED and CRASHED; NOT_CHECKED when the check itself failed
COMPILED, TIMED_OUT, NOT_CHECKED = "compiled", "timed out", "not checked"


@dataclass(frozen=True)
class DeckReport:
    """Everything the check found about one deck (small, so it travels between processes).

    ``reference_failure`` is ngspice's error when it could not read the deck,
    ``op_failure`` when it read it but found its DC equations singular.
    ``stages`` maps netc's stages (load, op, compile, ac) to how each ended;
    ``errors`` the comparisons made
    (``op``, ``ac``, ``model``, ``model dc``) to their worst error; ``missing``
    lists ngspice's signals that netc does not have.
    """

    deck: str
    kind: str
    outcome: str
    message: str = ""
    positioned: bool = False
    seconds: float = 0.0
    devices: tuple[str, ...] = ()
    reference_failure: str | None = None
    op_failure: str | None = None
    stages: dict[str, Stage] = field(default_factory=dict)
    errors: dict[str, agreement.Worst] = field(default_factory=dict)
    missing: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()


def check_deck(
    path: Path, *, ngspice_timeout: float, report: Callable[..., None] = lambda phase, kind=None: None
) -> DeckReport:
    """Run the deck at ``path`` through ngspice, then netc, and compare them.

    ``report(phase, kind)`` is called as each phase starts: ``ngspice``, then
    netc's stages (``netc load``, ``netc op``, ...), then ``compare``; ``kind``
    is the deck's kind once ngspice has read it.
    """
    report("ngspice")
    reference = run_reference(path, timeout=ngspice_timeout)
    signals = list(reference.op or reference.ac)
    run = run_netc(path, signals, reference.freqs, report=lambda stage: report(f"netc {stage}", reference.kind))
    report("compare", reference.kind)
    return _compare(path, reference, run)


def _outcome(run: NetcRun) -> tuple[str, str, bool]:
    """(outcome, message, positioned) of netc's run as a whole."""
    crashed = next((s for s in run.stages.values() if s.status == CRASHED), None)
    if crashed is not None:
        return CRASHED, crashed.message, False
    for name in ("load", "compile"):
        stage = run.stages.get(name)
        if stage is not None and stage.status == REFUSED:
            return REFUSED, stage.message, stage.positioned
    return COMPILED, "", False


def _compare(path: Path, reference: Reference, run: NetcRun) -> DeckReport:
    outcome, message, positioned = _outcome(run)
    notes, errors = list(run.model_notes), {}
    if reference.ac_failure and reference.failure is None:
        notes.append(f"ngspice's AC failed: {reference.ac_failure}")
    if run.op is not None and reference.op:
        errors["op"] = agreement.op_error(run.op, reference.op)
    driven = _has_ac_source(run.circuit) or any(np.any(v != 0) for v in reference.ac.values())
    if run.circuit is not None and reference.ac and not driven:
        notes.append("no AC source: op and the model's DC gain compared, not AC")
    if run.ac is not None and driven:
        errors["ac"] = agreement.response_error(run.ac, reference.ac, reference.freqs)
    if run.model is not None:
        errors.update(_model_errors(run, reference, driven, notes))
    netc_signals = run.op if run.op is not None else (run.ac or {})
    missing = tuple(s for s in (reference.op or reference.ac) if run.circuit is not None and s not in netc_signals)
    return DeckReport(
        deck=path.name,
        kind=reference.kind,
        outcome=outcome,
        message=message,
        positioned=positioned,
        seconds=run.seconds,
        devices=tuple(reference.other_devices),
        reference_failure=reference.failure,
        op_failure=reference.op_failure if reference.failure is None else None,
        stages=dict(run.stages),
        errors={name: worst for name, worst in errors.items() if worst is not None},
        missing=missing,
        notes=tuple(notes),
    )


def _has_ac_source(circuit) -> bool:
    return circuit is not None and any(getattr(e, "ac_magnitude", 0.0) for e in circuit.elements)


def _model_errors(run: NetcRun, reference: Reference, driven: bool, notes: list[str]) -> dict:
    """The model's AC error (when driven) and DC-gain error (when ngspice has an op)."""
    model, errors = run.model, {}
    if driven and reference.ac:
        phasors = np.array([s.ac_magnitude * np.exp(1j * np.radians(s.ac_phase)) for s in model.sources])
        chosen = agreement.sample(len(reference.freqs))
        freqs = reference.freqs[chosen]
        response = agreement.model_response(model, phasors, freqs)
        want = {s: v[chosen] for s, v in reference.ac.items()}
        held = agreement.printed_dc_bounds(model, phasors)
        errors["model"] = agreement.response_error(response, want, freqs, held)
        notes.extend(_held_notes(held, "AC"))
        if len(chosen) < len(reference.freqs):
            notes.append(f"model checked at {len(chosen)} of the {len(reference.freqs)} frequencies")
    if any(getattr(e, "ac_resistance", None) is not None for e in run.circuit.elements):
        notes.append("a resistor has ac=: the small-signal model is held against the AC, not the operating point")
    elif reference.op and reference.op_failure is None:
        u = _dc_inputs(run)
        try:
            dc = agreement.model_dc(model, u)
        except np.linalg.LinAlgError:
            notes.append("the model's A is singular: no DC gain to compare")
        else:
            held = agreement.printed_dc_bounds(model, u)
            errors["model dc"] = agreement.op_error(dc, reference.op, held)
            notes.extend(_held_notes(held, "DC"))
    return errors


def _held_notes(held: dict[str, float], what: str) -> list[str]:
    """What the report says of the outputs held to the DC bound compile's warning prints."""
    if not held:
        return []
    shown = ", ".join(f"{signal} +- {amount:.1g}" for signal, amount in held.items())
    return [f"model ({what}) held to the DC rounding bound its warning prints: {shown}"]


def _dc_inputs(run: NetcRun) -> np.ndarray:
    """netc's source values at the operating point, in the model's input order."""
    import netc
    from netc.solvers.dc import dc_inputs

    descriptor = run.model.descriptor or netc.descriptor(run.circuit)
    values = dict(zip((name.lower() for name in descriptor.inputs), dc_inputs(descriptor)))
    return np.array([values[name.lower()] for name in run.model.inputs])


def violations(report: DeckReport) -> list[str]:
    """How the deck breaks the contract: [] when netc did what :data:`EXPECTED` asks, fast enough."""
    found = []
    if report.outcome == NOT_CHECKED:
        return [f"the check itself failed: {report.message}"]
    if report.outcome in (CRASHED, TIMED_OUT):
        found.append(f"netc {report.outcome}: {report.message}")
    elif report.seconds > SECONDS:
        found.append(f"netc took {report.seconds:.0f} s (at most {SECONDS:.0f} s)")
    expected = EXPECTED.get(report.kind)
    if expected is None:  # ngspice's verdict never came: nothing more to hold the deck to
        return found
    if expected == LINEARIZE:
        if report.outcome == REFUSED and not report.positioned:
            found.append(f"refused without a FILE:LINE:COL position: {report.message}")
        return found
    if expected == REFUSE:
        if report.outcome == COMPILED:
            found.append(f"netc compiled a deck it should refuse ({report.kind}: {', '.join(report.devices) or '-'})")
        elif report.outcome == REFUSED and not report.positioned:
            found.append(f"refused without a FILE:LINE:COL position: {report.message}")
        return found
    if report.outcome == REFUSED:
        found.append(f"netc refused a {report.kind} deck: {report.message}")
    op, ac = report.stages.get("op"), report.stages.get("ac")
    if op is not None and report.op_failure is not None:
        if op.status == OK:
            found.append(f"netc has an operating point where ngspice has none ({report.op_failure})")
        elif op.status == REFUSED and not op.positioned:
            found.append(f"op refused without a FILE:LINE:COL position: {op.message}")
    elif op is not None and op.status == REFUSED:
        found.append(f"netc refused the operating point: {op.message}")
    if ac is not None and ac.status == REFUSED:
        found.append(f"netc refused the AC analysis: {ac.message}")
    for name, worst in report.errors.items():
        if worst.error > TOLERANCES[name]:
            found.append(f"{name} error {worst} exceeds {TOLERANCES[name]:.0e}")
    if report.missing:
        found.append(f"netc has no {', '.join(report.missing[:5])}" + (" ..." if len(report.missing) > 5 else ""))
    return found
