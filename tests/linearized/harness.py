"""The differential harness of small-signal models: netc's against ngspice 39's ``.ac`` (and ``.pz``).

`compare_ac` runs one deck three ways at the same frequencies: ngspice's
``ac`` (its own linearization at its own operating point, found at tight
tolerances), ``netc.ac`` on the circuit, and the compiled model's
``C (jwI - A)^-1 B + D`` driven by the sources' AC values; it returns the
worst relative error of each netc answer, measured against the largest
ngspice response of the signal (a response that passes through zero is
judged at the scale of the sweep, not at its zero).
"""

from __future__ import annotations

import re
import warnings

import numpy as np

import netc
from tests.support.ngspice import run_ac

__all__ = ["TIGHT", "tight", "compare_ac", "model_response", "model_rounding", "ac_inputs"]

TIGHT = ".options reltol=1e-9 vntol=1e-12 abstol=1e-15"

#: the model's error is measured against at least this fraction of the largest output's peak
FAINT = 1e-5


#: the outputs a "cannot resolve the DC gain" warning names (``v(n5) from V0 (...)``)
_UNRESOLVED = re.compile(r"(?:DC gain of |; )(\S+) from ")


def ac_inputs(model) -> np.ndarray:
    """The phasor of each input of ``model``: its source's ``AC mag phase``."""
    return np.array([s.ac_magnitude * np.exp(1j * np.deg2rad(s.ac_phase)) for s in model.sources])


def model_response(model, freqs) -> dict[str, np.ndarray]:
    """``C (jwI - A)^-1 B u + D u`` of the model at ``freqs`` [Hz], u the AC phasors, by output.

    Each row of ``jwI - A`` and of ``B u`` is divided by the row's largest
    entry before the solve (the solution is the same). A state of a tiny
    capacitance has a row some 1e7 times the others; unscaled, partial
    pivoting picks that row's small off-diagonal entry over a slow state's
    diagonal, and the back substitution then takes the slow state as the
    difference of two numbers 1e11 times larger than it: a 1e-5 error in a
    model that is exact to 1e-15 (the random network of
    `test_vs_ngspice.test_random_networks_agree_with_ngspices_ac`'s example,
    checked in 40-digit arithmetic).
    """
    A, B, C, D = (np.asarray(m.toarray() if hasattr(m, "toarray") else m, dtype=float) for m in model.dense())
    u = ac_inputs(model)
    n = A.shape[0]
    rows = []
    for f in freqs:
        x = np.zeros(0)
        if n:
            matrix, right = 2j * np.pi * f * np.eye(n) - A, (B @ u).astype(complex)
            scale = np.max(np.abs(matrix), axis=1)
            scale[scale == 0.0] = 1.0  # a zero row (at f = 0): singular either way
            x = np.linalg.solve(matrix / scale[:, None], right / scale)
        rows.append(C @ x + D @ u)
    values = np.array(rows).reshape(len(freqs), len(model.outputs))
    return {signal: values[:, k] for k, signal in enumerate(model.outputs)}


def model_rounding(model, freqs) -> dict[str, np.ndarray]:
    """How far rounding each entry of A, B, C and D to double precision can move each output, by output and frequency.

    To first order, an entry A_ij off by u |A_ij| moves c^T (sI - A)^-1 B u by w_i A_ij x_j, with
    x = (sI - A)^-1 B u and w = (sI - A)^-T c, so the state-space form itself holds the response
    only to u (|w|^T |A| |x| + |w|^T |B| |u| + |c|^T |x| + |d|^T |u|). A model whose states have
    rates 1e16 1/s beside 4.5e3 1/s and take a faint output from their cancellation
    (`test_vs_ngspice.MODEL_DRIFT`) is held to no more than that.
    """
    A, B, C, D = (np.asarray(m.toarray() if hasattr(m, "toarray") else m, dtype=float) for m in model.dense())
    u, n, unit = ac_inputs(model), A.shape[0], 2.0**-53
    rows = []
    for f in freqs:
        row = np.abs(D) @ np.abs(u)
        if n:
            matrix = 2j * np.pi * f * np.eye(n) - A
            x, w = np.linalg.solve(matrix, B @ u), np.linalg.solve(matrix.T, C.T.astype(complex))
            row = row + np.abs(w).T @ (np.abs(A) @ np.abs(x) + np.abs(B) @ np.abs(u)) + np.abs(C) @ np.abs(x)
        rows.append(unit * row)
    values = np.array(rows).reshape(len(freqs), len(model.outputs))
    return {signal: values[:, k] for k, signal in enumerate(model.outputs)}


def tight(text: str) -> str:
    """The deck with ngspice's tolerances tightened (before its ``.end``, where ngspice reads them)."""
    lines = [line for line in text.splitlines() if line.strip().lower() != ".end"]
    return "\n".join([*lines, TIGHT, ".end"]) + "\n"


def _worst(ours: np.ndarray, theirs: np.ndarray, floor: float = 0.0, held: np.ndarray | float = 0.0) -> float:
    """The largest |ours - theirs| beyond ``held`` (by frequency), relative to the largest |theirs| (at least ``floor``)."""
    scale = max(float(np.max(np.abs(theirs))), floor)
    excess = np.maximum(np.abs(ours - theirs) - held, 0.0)
    if scale == 0.0:
        return float(np.max(excess))
    return float(np.max(excess) / scale)


def compare_ac(text: str, outputs, freqs, *, unresolved_apart: bool = False) -> dict[str, float]:
    """The worst relative errors ``{"ac": e1, "model": e2}`` of netc against ngspice on ``text`` at ``freqs``.

    With ``unresolved_apart``, the outputs whose DC gain the compiled model says it cannot resolve
    (its "cannot resolve the DC gain of ..." warning) are judged apart, as ``"unresolved"``: the
    model's rounding is that warning's whole point, and `netc ac` keeps their zeros exactly. The
    model's error is relative to the output's own peak but never to less than ``FAINT`` of the
    largest output's: its C x takes a faint output from states of the others' size, whose
    rounding is then 1e-7 of it (a collector that reverse-biased junctions hold 1e-9 below the
    emitter: 3e-7 of its peak between the model's double-precision and 40-digit solves, the random
    profile's seed 682809834). `netc ac` solves the circuit itself and is held to each output's
    own peak. ``"model_beyond_rounding"`` is the model's error beyond what rounding its entries
    can move it (`model_rounding`), where the state-space form itself cannot hold more digits.
    """
    freqs = np.asarray(freqs, dtype=float)
    _, theirs = run_ac(tight(text), outputs, list(freqs))
    circuit = netc.parse(text)
    _, ours = netc.ac(circuit, freqs, outputs=outputs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        compiled = netc.compile(circuit, outputs=outputs)
        model, rounding = model_response(compiled, freqs), model_rounding(compiled, freqs)
    named = [_UNRESOLVED.findall(str(w.message)) for w in caught if "cannot resolve the DC gain" in str(w.message)]
    unresolved = {name for names in named for name in names} if unresolved_apart else set()
    largest = max(float(np.max(np.abs(theirs[s]))) for s in outputs)
    errors = {s: _worst(model[s], theirs[s], floor=FAINT * largest) for s in outputs}
    beyond = {s: _worst(model[s], theirs[s], floor=FAINT * largest, held=rounding[s]) for s in outputs}
    found = {
        "ac": max(_worst(ours[s], theirs[s]) for s in outputs),
        "model": max([errors[s] for s in outputs if s not in unresolved], default=0.0),
        "model_beyond_rounding": max([beyond[s] for s in outputs if s not in unresolved], default=0.0),
    }
    if unresolved_apart:
        found["unresolved"] = max([errors[s] for s in outputs if s in unresolved], default=0.0)
    return found


def ngspice_poles(text: str, source: tuple[str, str], output: tuple[str, str]) -> np.ndarray:
    """ngspice's ``pz`` poles of the transfer from the source's nodes to the output's (15 digits printed)."""
    import re
    import subprocess
    import tempfile
    from pathlib import Path

    lines = [line for line in tight(text).splitlines() if line.strip().lower() != ".end"]
    control = [".control", f"pz {source[0]} {source[1]} {output[0]} {output[1]} vol pol", "set numdgt=15",
               "print all", ".endc", ".end"]  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="netc-pz-") as tmp:
        deck = Path(tmp) / "pz.cir"
        deck.write_text("\n".join(lines + control) + "\n")
        found = subprocess.run(["ngspice", "-b", str(deck)], capture_output=True, text=True, timeout=60, cwd=tmp)
    pairs = re.findall(r"^pole\(\d+\)\s*=\s*(\S+),(\S+)$", found.stdout, re.M)
    return np.array([complex(float(re_), float(im)) for re_, im in pairs])
