"""How far netc's numbers are from ngspice's, and the compiled model's own responses.

The error of a value x against ngspice's r is

    max(|x - r| - ATOL, 0) / max(|r|, FLOOR * peak)

relative, except where r is tiny beside the peak, where it is measured against
``FLOOR`` times the peak (a stop-band value 1e-9 of the pass band, or a node at
0 V beside 10 V ones, has no relative accuracy to speak of in either
simulator). In an AC sweep the peak is the signal's own over the sweep, but
never less than ``FLOOR`` times the largest peak of its kind (voltage or
current): a signal a million times smaller than its kin throughout, such as
a node only a source of AC 0 drives, is rounding in both simulators. At the
operating point, one value per signal, the peak is the largest value of the
signal's kind. Differences below ``ATOL`` (a femtovolt or a femtoampere, a
thousand times below SPICE's own ``abstol``) do not count: where no current
flows at DC anywhere in a deck, every current is rounding, and its kind has
no peak to measure it against.

An output whose DC gain the compiled model says it cannot resolve, or holds to
fewer than six digits (compile's "cannot resolve the DC gain of ..." and
"holds the DC gain of ..." warnings, which print the first-order bound of
its entries' rounding after ``+-``), is held to that printed bound:
the model's error at DC and in AC counts only beyond ``sum_j |u_j| bound_j``
(:func:`printed_dc_bounds`). Only what the warning prints counts, so a
model cannot agree by a bound its user was not told.

The model's responses are computed here, not by netc's solvers:
``C (jωI - A)^-1 B u + D u`` by an LU factorization (with partial pivoting;
sparse when A is) at each frequency, and the DC gain ``D u - C A^-1 B u``.
Not through a Schur or Hessenberg form of A, though they would be cheaper:
their unitary change of basis mixes the states, and an output that is a
small difference of large states (a node deep in a ladder's stop band) then
loses its relative accuracy, where the LU of the circuit's own coordinates
keeps it.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

__all__ = [
    "ATOL",
    "FLOOR",
    "MODEL_POINTS",
    "Worst",
    "op_error",
    "response_error",
    "model_response",
    "model_dc",
    "printed_dc_bounds",
    "sample",
]

#: fraction of the peak below which a value's error is measured against the peak
FLOOR = 1e-6

#: differences smaller than this [V or A] do not count
ATOL = 1e-15

#: at most this many frequencies of a sweep are used for the model (evenly spread over the sweep)
MODEL_POINTS = 200


@dataclass(frozen=True)
class Worst:
    """The largest error of a comparison, where it is, and how many values were compared."""

    error: float
    signal: str
    freq: float | None = None
    compared: int = 0

    def __str__(self) -> str:
        where = "" if self.freq is None else f" at {self.freq:.4g} Hz"
        return f"{self.error:.1e} ({self.signal}{where})"


def _kind(signal: str) -> str:
    return signal[0]


def _worst(errors: Mapping[str, np.ndarray], freqs: np.ndarray | None) -> Worst | None:
    if not errors:
        return None
    compared = sum(int(np.count_nonzero(np.isfinite(e))) for e in errors.values())
    signal = max(errors, key=lambda s: np.nanmax(errors[s], initial=-1.0))
    values = errors[signal]
    if not np.any(np.isfinite(values)):
        return Worst(0.0, signal, None, compared)
    index = int(np.nanargmax(values))
    return Worst(float(values[index]), signal, None if freqs is None else float(freqs[index]), compared)


def _error(got: np.ndarray, want: np.ndarray, peak: float, held: float = 0.0) -> np.ndarray:
    scale = np.maximum(np.abs(want), FLOOR * peak)
    difference = np.maximum(np.abs(got - want) - ATOL - held, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(scale > 0, difference / scale, np.where(difference == 0, 0.0, math.inf))


def op_error(
    got: Mapping[str, float], want: Mapping[str, float], held: Mapping[str, float] | None = None
) -> Worst | None:
    """The worst error over the signals both have (see the module's docstring), each beyond its ``held`` amount."""
    common, held = [s for s in want if s in got], held or {}
    peaks = {k: max((abs(want[s]) for s in want if _kind(s) == k), default=0.0) for k in "vi"}
    errors = {s: _error(np.array([got[s]]), np.array([want[s]]), peaks[_kind(s)], held.get(s, 0.0)) for s in common}
    return _worst(errors, None)


def response_error(
    got: Mapping[str, np.ndarray],
    want: Mapping[str, np.ndarray],
    freqs: np.ndarray,
    held: Mapping[str, float] | None = None,
) -> Worst | None:
    """The worst error over the signals both have and the frequencies where ``got`` is finite, each beyond its
    ``held`` amount."""
    common, held = [s for s in want if s in got], held or {}
    own = {s: float(np.max(np.abs(want[s]), initial=0.0)) for s in want}
    kind_peak = {k: max((own[s] for s in own if _kind(s) == k), default=0.0) for k in "vi"}
    errors = {}
    for s in common:
        peak = max(own[s], FLOOR * kind_peak[_kind(s)])
        values = np.asarray(got[s])
        errors[s] = np.where(np.isfinite(values), _error(values, want[s], peak, held.get(s, 0.0)), np.nan)
    return _worst(errors, freqs)


#: the warnings of compile that print DC gains with their rounding bounds
_WARNINGS = ("the state-space model cannot resolve the DC gain of", "the state-space model holds the DC gain of")

#: one output x input of compile's "cannot resolve the DC gain of" warning: ``v(13) from VIN1 (the model's G +- F``
_PRINTED_BOUND = re.compile(r"(?:DC gain of |; )(\S+) from (\S+) \(the model's \S+ \+- ([0-9.]+(?:e[+-]?[0-9]+)?)")


def printed_dc_bounds(model, u: np.ndarray) -> dict[str, float]:
    """For each output the model's "cannot resolve the DC gain" warning names, the bound it prints for the
    DC gain from each input, summed over the inputs' magnitudes ``|u_j|`` (only what is printed counts)."""
    position = {name.lower(): j for j, name in enumerate(model.inputs)}
    bounds: dict[str, float] = {}
    for diagnostic in model.diagnostics:
        if not diagnostic.message.startswith(_WARNINGS):
            continue
        for output, source, bound in _PRINTED_BOUND.findall(diagnostic.message):
            amount = abs(complex(u[position[source.lower()]])) * float(bound)
            bounds[output.lower()] = bounds.get(output.lower(), 0.0) + amount
    return bounds


def sample(count: int, points: int = MODEL_POINTS) -> np.ndarray:
    """Indices of at most ``points`` of ``count`` sweep points, first and last among them."""
    if count <= points:
        return np.arange(count)
    return np.unique(np.round(np.linspace(0, count - 1, points)).astype(int))


def _dense(matrix) -> np.ndarray:
    return matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix)


def model_response(model, u: np.ndarray, freqs: np.ndarray) -> dict[str, np.ndarray]:
    """``C (jωI - A)^-1 B u + D u`` of each output at ``freqs`` [Hz]; NaN at a frequency that is a pole."""
    b = np.asarray(model.B @ u).ravel()
    d = np.asarray(model.D @ u).ravel()
    n, p = len(model.states), len(model.outputs)
    y = np.empty((p, len(freqs)), dtype=complex)
    if n == 0:
        y[:] = d[:, None]
    elif sp.issparse(model.A):
        identity, A, C = sp.identity(n, format="csc"), sp.csc_array(model.A), sp.csr_array(model.C)
        for k, f in enumerate(freqs):
            try:
                x = spla.splu((2j * np.pi * f) * identity - A).solve(b.astype(complex))
                y[:, k] = C @ x + d
            except RuntimeError:  # exactly singular: f is a pole
                y[:, k] = np.nan
    else:
        A, C = _dense(model.A), _dense(model.C)
        with warnings.catch_warnings():  # rcond is tiny where rows differ in scale, which pivoting does not mind
            warnings.simplefilter("ignore", la.LinAlgWarning)
            for k, f in enumerate(freqs):
                try:
                    y[:, k] = C @ la.solve((2j * np.pi * f) * np.eye(n) - A, b) + d
                except la.LinAlgError:  # exactly singular: f is a pole
                    y[:, k] = np.nan
    return {output.lower(): y[i] for i, output in enumerate(model.outputs)}


def model_dc(model, u: np.ndarray) -> dict[str, float]:
    """The DC response ``D u - C A^-1 B u`` of each output.

    Raises
    ------
    numpy.linalg.LinAlgError
        When A is singular (a pole at s = 0: no DC gain).
    """
    b = np.asarray(model.B @ u).ravel()
    d = np.asarray(model.D @ u).ravel()
    if len(model.states) == 0:
        y = d
    elif sp.issparse(model.A):
        try:
            x = spla.splu(sp.csc_array(model.A)).solve(b)
        except RuntimeError as exc:
            raise np.linalg.LinAlgError(str(exc)) from exc
        y = d - sp.csr_array(model.C) @ x
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", la.LinAlgWarning)
            y = d - _dense(model.C) @ la.solve(_dense(model.A), b)
    return {output.lower(): float(y[i]) for i, output in enumerate(model.outputs)}
