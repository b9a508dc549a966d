"""The discretization methods on matrices: their names, their checks, and (Ad, Bd, Cd, Dd) for all but ``matched``.

See ``netc.compiler.lti.discretize`` for what each method stands for; this
module is what both the state-space and the transfer-function
discretizations (``discrete_tf``) build on.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sl

from netc.netlist.diagnostics import CircuitError

__all__ = ["METHODS", "resolve_method", "discretize_matrices"]

#: the method names, and the aliases they accept
METHODS = ("zoh", "foh", "tustin", "bilinear", "forward_euler", "backward_euler", "matched", "impulse")


def resolve_method(ts: float, method: str, prewarp: float | None) -> str:
    """The canonical method name, after checking T and the prewarp frequency (CircuitError otherwise)."""
    method = method.lower()
    if method not in METHODS:
        raise CircuitError.at(None, f"unknown discretization method {method!r}", f"use one of {', '.join(METHODS)}")
    if not (ts > 0 and math.isfinite(ts)):
        raise CircuitError.at(None, f"the sample time must be positive, not {ts:g} s")
    method = "tustin" if method == "bilinear" else method
    if prewarp is not None:
        if method != "tustin":
            raise CircuitError.at(None, f"a prewarp frequency applies to tustin, not {method}")
        if not (0 < prewarp * ts < math.pi):
            raise CircuitError.at(
                None, f"the prewarp frequency must lie in (0, pi/T) = (0, {math.pi / ts:g}) rad/s, not {prewarp:g}"
            )
    return method


def discretize_matrices(A, B, C, D, ts: float, method: str, *, prewarp: float | None = None):
    """(Ad, Bd, Cd, Dd) of a continuous (A, B, C, D) for every method but ``matched`` (see the module docstring)."""
    method = resolve_method(ts, method, prewarp)
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    n, m = B.shape
    eye = np.eye(n)
    if method in ("zoh", "impulse"):
        block = np.zeros((n + m, n + m))
        block[:n, :n], block[:n, n:] = A * ts, B * ts
        big = sl.expm(block)
        phi, gamma = big[:n, :n], big[:n, n:]
        if method == "zoh":
            return phi, gamma, C, D
        return phi, phi @ B * ts, C, D + ts * (C @ B)
    if method == "foh":
        block = np.zeros((n + 2 * m, n + 2 * m))
        block[:n, :n], block[:n, n : n + m] = A * ts, B * ts
        block[n : n + m, n + m :] = np.eye(m)
        big = sl.expm(block)
        phi, g1, g2 = big[:n, :n], big[:n, n : n + m], big[:n, n + m :]
        # x[k+1] = phi x[k] + (g1 - g2) u[k] + g2 u[k+1]; the state x - g2 u makes it causal
        return phi, g1 - g2 + phi @ g2, C, D + C @ g2
    if method == "forward_euler":
        return eye + ts * A, ts * B, C, D
    if method == "backward_euler":
        inverse = np.linalg.inv(eye - ts * A)
        return inverse, inverse @ B * ts, C @ inverse, D + C @ inverse @ B * ts
    if method == "tustin":
        period = ts if prewarp is None else 2.0 * math.tan(prewarp * ts / 2.0) / prewarp
        inverse = np.linalg.inv(eye - A * (period / 2.0))
        Bd = inverse @ B * period
        return inverse @ (eye + A * (period / 2.0)), Bd, C @ inverse, D + C @ Bd / 2.0
    raise CircuitError.at(None, "the matched method maps a transfer function", "give one input and one output")
