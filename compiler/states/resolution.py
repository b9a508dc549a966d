"""What a state-space model's doubles can resolve: DC gains below the rounding floor of its entries.

An output that is zero at DC by the circuit's structure (a node reached
through capacitors only, behind capacitor loops) keeps that zero in the MNA
equations exactly, whatever the element values. In (A, B, C, D) over
capacitor voltages it survives only as a cancellation among A's entries, so
rounding each entry once moves the DC gain by up to

    eps (|C A^-1| |A| |A^-1 B| + |C A^-1| |B| + |C| |A^-1 B| + |D|),

which, with time constants spread over eight decades, can exceed the
output's response near the slowest natural frequency by far: the exactly
rounded model itself is that far off, and no reduction can do better. The
floor is a property of the states, not of their scaling: which capacitor of
each loop is eliminated decides it. In the uA741 (v(13) behind Cmu22) the
tree the contract fixes (the first in the netlist stays a state) reaches
node 8, at 2e-3 V per volt of input, through node 22, at 981 V, and the
floor is 3e-11 against a v(13) of 1.3e-10 at 1 Hz; the best of 400 random
trees has 1.1e-15. No rule of the tree alone was found to be better
everywhere: the smallest DC voltages first fixes the uA741 but eliminates a
coupling capacitor, which carries the whole input at DC, beside a gate's fF
ones (tests/linearized's Meyer common-source stage: its pole at -8.33 1/s
1.4e-4 of itself off); the largest capacitances first would keep that one
but leaves the uA741's v(13) 7.5e-4 off. So compile measures: it grows the
other tree only where this module's ``Resolution`` of the netlist-order model
says some DC gain has fewer than six digits, and keeps the model whose worst
gain has more (`netc.compiler.compile`). Where neither holds it, the
warning names each such output, the floor, what the MNA equations give, and
``netc ac``, which solves the circuit itself. A second warning names the
outputs whose DC gain is resolved, but to fewer than six digits (the floor
above a millionth of the gain): the uA741's v(3), 6.1e-6 +- 4.6e-11 from its
input, is off by 1.8e-6 of itself in the model where `netc ac` is exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from netc.compiler.mna.descriptor import Descriptor
from netc.netlist.diagnostics import Diagnostic, warning

from .derivatives import ShiftedModel

__all__ = ["dc_floor", "Resolution", "resolution", "resolution_warnings"]


def _refined_solve(M: np.ndarray, B: np.ndarray, *, steps: int = 2) -> np.ndarray:
    """M^-1 B with residuals in extended precision: the model's own value, not the solve's rounding
    (which, where the answer cancels, can exceed the floor by a hundred times)."""
    x = np.linalg.solve(M, B)
    wide = np.longdouble
    for _ in range(steps):
        residual = (np.asarray(B, dtype=wide) - np.asarray(M, dtype=wide) @ np.asarray(x, dtype=wide)).astype(float)
        x = x + np.linalg.solve(M, residual)
    return x


def dc_floor(A: np.ndarray, B: np.ndarray, C: np.ndarray, D: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The DC gain D - C A^-1 B of a model with a regular A, and the first-order bound on how far
    rounding each entry of (A, B, C, D) once moves it (both outputs x inputs)."""
    inverse = np.linalg.inv(A)
    left, right = np.abs(C @ inverse), np.abs(inverse @ B)
    gain = D - C @ _refined_solve(A, B)
    floor = left @ np.abs(A) @ right + left @ np.abs(B) + np.abs(C) @ right + np.abs(D)
    return gain, np.finfo(float).eps * floor


def _circuit_dc(descriptor: Descriptor) -> np.ndarray | None:
    """The DC gains of the MNA equations (outputs x inputs), None where they are singular at s = 0."""
    try:
        with np.errstate(all="ignore"):
            x = spla.splu(sp.csc_array(descriptor.A)).solve(-descriptor.B.toarray())
    except RuntimeError:
        return None
    gains = descriptor.C @ x + descriptor.D.toarray()
    return gains if np.all(np.isfinite(gains)) else None


def _one_percent_frequency(A, B, C, D, floor: np.ndarray, top: float, *, steps: int = 48) -> np.ndarray:
    """For each output x input, about the angular frequency [rad/s] below ``top`` under which the
    response falls below 100 times the DC rounding floor (log bisection; the floor varies little
    below the slowest mode)."""
    n = A.shape[0]
    low, high = np.full(floor.shape, np.log(top) - 40.0), np.full(floor.shape, np.log(top))
    for _ in range(steps):
        middle = (low + high) / 2
        for w in np.unique(middle):
            at = middle == w
            size = np.abs(C @ np.linalg.solve(1j * np.exp(w) * np.eye(n) - A, B) + D)
            below = at & (size < 100 * floor)
            low, high = np.where(below, middle, low), np.where(at & ~below, middle, high)
    return np.exp(high)


@dataclass(frozen=True, eq=False)
class Resolution:
    """How well a model's doubles hold its DC gains (outputs x inputs): the gain, its rounding floor
    (`dc_floor`), the response at the slowest natural frequency, and that frequency [rad/s]."""

    model: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    gain: np.ndarray
    floor: np.ndarray
    slow: np.ndarray
    slowest: float

    @property
    def relative(self) -> np.ndarray:
        """Each DC gain's floor beside the gain or, where that is smaller, the response at the slowest
        natural frequency: above a millionth, the gain has fewer than six digits (`resolution_warnings`)."""
        with np.errstate(all="ignore"):
            return np.where(
                np.isfinite(self.floor) & (self.floor > 0), self.floor / np.maximum(np.abs(self.gain), self.slow), 0.0
            )

    @property
    def worst(self) -> float:
        """The largest ``relative``: the digits of the DC gain the model holds worst."""
        return float(self.relative.max(initial=0.0))


def resolution(model: ShiftedModel, *, limit: int = 300) -> Resolution | None:
    """The ``Resolution`` of ``model``'s DC gains; None for models with more than ``limit`` states, no
    input or output, or a pole at 0 (their eigenvalues would cost more than the reduction; they have no
    DC gain to speak of)."""
    n = model.A.shape[0]
    if not 0 < n <= limit or model.B.shape[1] == 0 or model.C.shape[0] == 0:
        return None
    A = model.A.toarray() if sp.issparse(model.A) else np.asarray(model.A)
    B, C, D = (m.toarray() if sp.issparse(m) else np.asarray(m) for m in (model.B, model.C, model.D[0]))
    with np.errstate(all="ignore"):
        modes = np.abs(la.eigvals(A))
        if modes.min() <= 1e-12 * modes.max():  # a pole at s = 0
            return None
        try:
            gain, floor = dc_floor(A, B, C, D)
            s = modes.min() * np.exp(0.25j * np.pi)  # at the slowest natural frequency, off the axes
            slow = np.abs(C @ np.linalg.solve(s * np.eye(n) - A, B) + D)
        except np.linalg.LinAlgError:  # singular to working precision: the same as a pole at 0
            return None
    return Resolution((A, B, C, D), gain, floor, slow, float(modes.min()))


def resolution_warnings(
    descriptor: Descriptor, resolved: Resolution | None, *, significant: float = 1e-6
) -> tuple[Diagnostic, ...]:
    """The warnings naming the outputs whose DC gain the model holds no better than ``significant`` of its
    response, each with the bound printed after ``+-``: those it cannot resolve (the gain is below 100
    times the rounding floor, and that floor is above ``significant`` of the output's response at the
    slowest natural frequency, so that the model is off by 1 % somewhere within about four decades
    below it), and those it resolves to fewer digits (the floor is above ``significant`` of the gain and
    of that response); none where ``resolved`` is None (`resolution`)."""
    if resolved is None:
        return ()
    gain, floor, slow = resolved.gain, resolved.floor, resolved.slow
    with np.errstate(all="ignore"):
        uncertain = np.isfinite(floor) & (floor > significant * slow)
        weak = uncertain & (np.abs(gain) < 100 * floor)
        coarse = uncertain & ~weak & (floor > significant * np.abs(gain))
    circuit = _circuit_dc(descriptor)
    return _unresolved(descriptor, resolved.model, gain, floor, slow, weak, circuit, resolved.slowest) + _coarse(
        descriptor, gain, floor, coarse, circuit
    )


def _worst_pairs(floor: np.ndarray, scale: np.ndarray, chosen: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (output, input) indices of the ``chosen`` gains, the largest floor beside ``scale`` first."""
    worst = np.argsort(-(floor / np.maximum(scale, 1e-300))[chosen], kind="stable")
    return tuple(index[worst] for index in np.nonzero(chosen))


def _pair(descriptor: Descriptor, gain, floor, circuit, i: int, j: int) -> str:
    """``v(13) from VIN1 (the model's G +- F, the MNA equations' G0`` (the text the corpus check reads)."""
    exact = f", the MNA equations' {circuit[i, j]:.2g}" if circuit is not None else ""
    return (
        f"{descriptor.outputs[i]} from {descriptor.inputs[j]} (the model's {gain[i, j]:.2g} +- {floor[i, j]:.1g}{exact}"
    )


def _unresolved(descriptor, model, gain, floor, slow, weak, circuit, slowest: float) -> tuple[Diagnostic, ...]:
    """The warning naming the DC gains below 100 times their rounding floor (at most four, the worst first)."""
    if not weak.any():
        return ()
    rows, cols = _worst_pairs(floor, slow, weak)
    shown = np.zeros_like(weak)
    shown[rows[:4], cols[:4]] = True
    with np.errstate(all="ignore"):
        edge = _one_percent_frequency(*model, np.where(shown, floor, 0.0), slowest)
    pairs = [
        f"{_pair(descriptor, gain, floor, circuit, i, j)}; off by more than 1 % below about "
        f"{edge[i, j] / (2 * np.pi):.2g} Hz)"
        for i, j in zip(rows[:4], cols[:4])
    ]
    more = f"; and {rows.size - 4} more" if rows.size > 4 else ""
    return (
        warning(
            None,
            f"the state-space model cannot resolve the DC gain of {'; '.join(pairs)}{more}: rounding its entries once "
            "moves that gain by the amount after +-, and capacitor-voltage states in double precision hold "
            "an exact zero at s = 0 no better when time constants are many decades apart",
            "`netc ac` solves the circuit itself and keeps such zeros exactly; the other outputs are unaffected",
        ),
    )


def _coarse(descriptor, gain, floor, coarse, circuit) -> tuple[Diagnostic, ...]:
    """The warning naming the DC gains resolved to fewer than six digits (at most four, the worst first)."""
    if not coarse.any():
        return ()
    rows, cols = _worst_pairs(floor, np.abs(gain), coarse)
    pairs = [f"{_pair(descriptor, gain, floor, circuit, i, j)})" for i, j in zip(rows[:4], cols[:4])]
    more = f"; and {rows.size - 4} more" if rows.size > 4 else ""
    return (
        warning(
            None,
            f"the state-space model holds the DC gain of {'; '.join(pairs)}{more} to fewer than six digits: "
            "rounding its entries once moves that gain by the amount after +-, beyond a millionth of it",
            "`netc ac` solves the circuit itself to full precision; the other outputs are unaffected",
        ),
    )
