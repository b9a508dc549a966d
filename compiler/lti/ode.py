"""The input-output differential equation Q(D) y = P(D) x of one output and one input, with y's initial values.

With D = d/dt, Q monic of degree r and the input zero before t = 0 (seed 000,
section 6.4; seed 001, property 5), the equation

    y^(r) + q_1 y^(r-1) + ... + q_r y = p_0 x^(k) + ... + p_k x

holds for t > 0 together with y(0-), y'(0-), ..., y^(r-1)(0-). Before t = 0
the input and its derivatives vanish, so the output is the free response of
the model state, y = C x~, and y^(j)(0-) = C A^j x(0-): the direct terms D
(and the derivative terms D1 u' of an improper output) contribute nothing,
and a shifted state x~ = z - G u equals the physical one z at 0-, which is
the ``IC=``/``.ic`` state x0.

Which Q: the transfer function H = P/Q in lowest terms when the initial
state excites nothing the output shows beyond H's poles; otherwise the
least common denominator of H and of the free response C (sI - A)^-1 x0,
which keeps (as a factor shared by P and Q) the hidden modes the initial
state excites and the output shows. Both are the characteristic polynomial
of the minimal realization of (A, [b x0], c). With no input at all, Q is the
characteristic polynomial of the observable part, the homogeneous equation
every free response of y obeys (seed 001, example 1.6). Every natural
frequency of the model not in Q is reported as cancelled, with why
(uncontrollable or unobservable) and which capacitors and inductors carry it.

Improper outputs (a capacitor's current fed by a voltage source, the
voltage of an inductor in series with a current source) have no (A, B, C, D)
model, but they do have a differential equation: P has a higher degree than
Q (i(C1) = C dV1/dt is ``Q = [1], P = [C, 0]``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from .controllability import HiddenMode
from .kalman import kalman
from .minimal import minimal_realization
from .model import StateSpace
from .roots import group_roots, polynomial_from_roots
from .siso import siso_transfer
from .transfer import TransferFunction

__all__ = ["DifferentialEquation", "differential_equation"]


def _pairs(roots: np.ndarray) -> list[list[float]]:
    return [[float(r.real) + 0.0, float(r.imag) + 0.0] for r in roots]


@dataclass(frozen=True, eq=False)
class DifferentialEquation:
    """Q(D) y = P(D) x for one output y and one input x, with y's values at 0- (module docstring).

    Attributes
    ----------
    q : Q's coefficients, descending powers of D, q[0] = 1
    p : P's coefficients, descending (``[0.0]`` when y does not depend on x or there is no input)
    y0 : y(0-), y'(0-), ..., y^(r-1)(0-), r = len(q) - 1
    input, output : the names of x and y (``input`` is "" when the model has no input)
    order : the number of states of the model the equation comes from
    full_q, full_p : the equation of the whole model, Q = det(D I - A), before any cancellation
    cancelled : natural frequencies of the model that are not in Q (``HiddenMode``)
    shared : (root, multiplicity) of factors common to P and Q that stay because
        the initial state excites them and the output shows them
    x0 : the model state at 0- the initial values come from, by state name
    title : the circuit's title
    diagnostics : warnings (inconsistent initial conditions)
    notes : remarks for the reader (the other sources, zero in this equation)
    """

    q: np.ndarray
    p: np.ndarray
    y0: np.ndarray
    input: str
    output: str
    order: int
    full_q: np.ndarray
    full_p: np.ndarray
    cancelled: tuple[HiddenMode, ...]
    shared: tuple[tuple[complex, int], ...]
    x0: dict
    title: str = ""
    diagnostics: tuple = ()
    notes: tuple[str, ...] = ()

    @property
    def degree(self) -> int:
        """r, the order of the differential equation."""
        return self.q.size - 1

    @property
    def improper(self) -> bool:
        """True when P has a higher degree than Q (the output needs derivatives of the input)."""
        return bool(np.trim_zeros(self.p, "f").size > self.q.size)

    def transfer_function(self) -> TransferFunction:
        """H(s) = P(s)/Q(s) in lowest terms."""
        zeros = np.roots(self.p) if np.trim_zeros(self.p, "f").size > 1 else np.zeros(0)
        lead = np.trim_zeros(self.p, "f")
        gain = float(lead[0]) if lead.size else 0.0
        return TransferFunction(zeros, np.roots(self.q), gain, input=self.input, output=self.output)

    def to_json(self) -> dict:
        """``{"q", "p", "initial": {"y0"}}`` plus the names, the full equation and what was cancelled."""
        return {
            "title": self.title,
            "input": self.input,
            "output": self.output,
            "q": self.q.tolist(),
            "p": self.p.tolist(),
            "initial": {"y0": self.y0.tolist(), "x0": dict(self.x0)},
            "order": self.degree,
            "states": self.order,
            "improper": self.improper,
            "full": {"q": self.full_q.tolist(), "p": self.full_p.tolist()},
            "cancelled": [m.to_json() for m in self.cancelled],
            "shared": [{"root": _pairs(np.array([r]))[0], "multiplicity": k} for r, k in self.shared],
        }


def _upper(groups):
    return [(complex(r.real, 0.0) if abs(r.imag) <= 1e-9 * max(abs(r), 1e-300) else r, k) for r, k in groups]


def _remove(roots: np.ndarray, removed: np.ndarray, scale: float) -> np.ndarray:
    """The multiset ``roots`` without the members nearest to each of ``removed``."""
    remaining = list(np.asarray(roots, dtype=complex))
    for r in np.asarray(removed, dtype=complex):
        if not remaining:
            break
        k = int(np.argmin([abs(r - x) for x in remaining]))
        if abs(r - remaining[k]) <= 1e-4 * max(abs(r), scale * 1e-8) + 1e-12 * scale:
            remaining.pop(k)
    return np.array(remaining, dtype=complex)


def _eigenvalues(M: np.ndarray) -> np.ndarray:
    if M.shape[0] == 0:
        return np.zeros(0, complex)
    values = la.eigvals(M)
    expanded = [v for v, k in _upper(group_roots(values)) for v in [v] * k]
    return np.array(expanded, dtype=complex)


def differential_equation(
    A,
    b,
    c,
    d: Sequence[float] = (0.0,),
    x0=None,
    *,
    input: str = "x",
    output: str = "y",
    states: Sequence[str] | None = None,
    scales=None,
    rtol: float = 1e-10,
    title: str = "",
) -> DifferentialEquation:
    """Q(D) y = P(D) x of  x' = A x + b u,  y = c x + d[0] u + d[1] u' + ...,  state x0 at 0-.

    Parameters
    ----------
    A : (n, n);  b : (n,), or None for a model without input;  c : (n,)
    d : direct terms of u, u', ... (more than one: an improper output)
    x0 : the state at 0- (zeros when omitted)
    input, output : the names of x and y
    states : the state names (``v_C1``...), to say which elements carry cancelled modes
    scales : sqrt(C) or sqrt(L) per state for energy-weighted locations (``kalman.energy_scales``)
    rtol : rank tolerance of the staircases

    Examples
    --------
    Seed 001, example 1.12: A = [[0, 1], [-1, -2]], b = [0, 1], c = [0, -2], d = 1
    give (p^2 + 2p + 1) y = (p^2 + 1) x.

    >>> e = differential_equation([[0, 1], [-1, -2]], [0, 1], [0, -2], [1])
    >>> np.round(e.q, 12).tolist(), np.round(e.p, 12).tolist()
    ([1.0, 2.0, 1.0], [1.0, 0.0, 1.0])
    """
    A = np.atleast_2d(np.asarray(A, dtype=float)).reshape(np.shape(A) if np.size(A) else (0, 0))
    n = A.shape[0]
    c = np.asarray(c, dtype=float).reshape(n)
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).reshape(n)
    names = list(states) if states is not None else [f"x{k + 1}" for k in range(n)]
    has_input = b is not None
    b = np.zeros(n) if b is None else np.asarray(b, dtype=float).reshape(n)
    d = [float(v) for v in d] or [0.0]
    if has_input:
        h = siso_transfer(A, b, c, [d[0]])
        num, poles = h.num, h.poles
        excite = np.column_stack([b, x0])
    else:
        num, poles = np.zeros(1), np.zeros(0, complex)
        excite = np.eye(n)
    derivatives = np.array(d[:0:-1] + [0.0]) if len(d) > 1 else np.zeros(1)  # d_K s^K + ... + d_1 s
    Am, _, _ = minimal_realization(A, excite, c[None, :], rtol=rtol)
    q_roots = _eigenvalues(Am)
    all_roots = _eigenvalues(A)
    scale = max(np.abs(all_roots).max(initial=0.0), 1.0 if not n else 1e-300)
    extra = _remove(q_roots, poles, scale)  # Q / den(H): the shared factors
    if extra.size + poles.size != q_roots.size:  # H has a pole Q lacks: trust H
        q_roots = np.concatenate([poles, extra])
    q = polynomial_from_roots(q_roots)
    full_extra = _remove(all_roots, poles, scale)
    full_q = polynomial_from_roots(all_roots)

    def numerator(shared: np.ndarray, denominator: np.ndarray) -> np.ndarray:
        """P = (Q / den H) num + Q (d_1 D + d_2 D^2 + ...), without leading zeros."""
        p = np.polyadd(np.polymul(polynomial_from_roots(shared), num), np.polymul(denominator, derivatives))
        bound = np.polyadd(
            np.polymul(np.real(np.poly(-np.abs(shared))), np.abs(num)),
            np.polymul(np.abs(denominator), np.abs(derivatives)),
        )
        p[np.abs(p) <= 1e-12 * bound] = 0.0  # rounding of the products, not a coefficient
        p = np.trim_zeros(p, "f")
        return p + 0.0 if p.size else np.zeros(1)

    p = numerator(extra, q)
    full_p = numerator(full_extra, full_q)
    y0, v = np.zeros(q.size - 1), x0.copy()
    for k in range(q.size - 1):
        y0[k] = c @ v
        v = A @ v
    model = StateSpace(A, b[:, None], c[None, :], [[d[0]]], states=names, inputs=[input or "x"], outputs=[output])
    decomposition = kalman(model, rtol=rtol, scales=scales)
    lost = _remove(all_roots, q_roots, scale)
    cancelled = tuple(
        m
        for m in decomposition.hidden
        if lost.size and np.min(np.abs(lost - m.value)) <= 1e-4 * max(abs(m.value), scale * 1e-8) + 1e-12 * scale
    )
    shared = tuple((r, k) for r, k in _upper(group_roots(extra)) if r.imag >= 0) if has_input else ()
    return DifferentialEquation(
        q=q,
        p=p,
        y0=y0 + 0.0,
        input=input if has_input else "",
        output=output,
        order=n,
        full_q=full_q,
        full_p=full_p,
        cancelled=cancelled,
        shared=shared,
        x0=dict(zip(names, x0.tolist())),
        title=title,
    )
