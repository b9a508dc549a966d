"""Discretization of continuous models: zoh, foh, tustin, Euler, matched pole-zero, impulse invariance.

Methods, with the map from s to z each one stands for (T the sample time):

=================  ==============================================================
``zoh``            step invariance: u held over each sample, exact at the samples
``foh``            triangle hold: u linear between samples (non-causal hold made
                   causal by the change of state x - Gamma_2 u)
``tustin``         trapezoidal integration, s = (2/T)(z - 1)/(z + 1); with
                   ``prewarp`` w [rad/s], s = (w / tan(w T / 2))(z - 1)/(z + 1)
                   so that the response at w is exact (``bilinear`` is the same)
``forward_euler``  forward rectangles, s = (z - 1)/T
``backward_euler`` backward rectangles, s = (z - 1)/(T z)
``matched``        poles and finite zeros mapped by z = e^{sT}; each zero at
                   infinity mapped to z = -1 (so numerator and denominator have
                   the same degree); the gain matched at DC (see below)
``impulse``        impulse invariance with T scaling: g_d[k] = T g(kT) for k >= 1,
                   g_d[0] = T g(0+) + D (a D delta(t) term maps to D)
=================  ==============================================================

The matched gain makes G_d agree with G at low frequency: with r = (zeros
at s = 0) - (poles at s = 0), s^-r G(s) at s -> 0 equals ((z - 1)/T)^-r
G_d(z) at z -> 1 (for r = 0: G_d(1) = G(0)).

The lecture notes' (seed 002, sec. 2.5) worked example, the phase-lead
controller G(s) = 10(s + 0.5)/(s + 0.1) at T = 1 s, gives (the notes swap
the labels of the two Euler methods and have digit typos in two others):

- forward Euler:  u[k] = 0.9 u[k-1] + 10 e[k] - 5 e[k-1]
- backward Euler: u[k] = 0.909091 u[k-1] + 13.6364 e[k] - 9.09091 e[k-1]
- Tustin:         u[k] = 0.904762 u[k-1] + 11.9048 e[k] - 7.14286 e[k-1]
- matched:        u[k] = 0.904837 u[k-1] + 12.0928 e[k] - 7.33463 e[k-1]
- ZOH:            u[k] = 0.904837 u[k-1] + 10 e[k] - 5.24187 e[k-1]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from netc.netlist.diagnostics import CircuitError

from .discrete_tf import matched_state_space
from .sampling import METHODS, discretize_matrices, resolve_method

__all__ = ["DiscreteStateSpace", "METHODS", "discretize", "discretize_matrices", "resolve_method"]


@dataclass(frozen=True, eq=False)
class DiscreteStateSpace:
    """x[k+1] = Ad x[k] + Bd u[k],  y[k] = Cd x[k] + Dd u[k], sampled every ``ts`` seconds.

    Matrices are 2-D float arrays, shapes (n, n), (n, m), (p, n), (p, m).
    ``states`` name the states (the continuous model's when the method keeps
    them), ``inputs`` and ``outputs`` the signals; ``method`` is how it was made.
    """

    Ad: np.ndarray
    Bd: np.ndarray
    Cd: np.ndarray
    Dd: np.ndarray
    ts: float
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    method: str

    def to_json(self) -> dict:
        return {
            "ts": self.ts,
            "method": self.method,
            "states": list(self.states),
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
            "Ad": self.Ad.tolist(),
            "Bd": self.Bd.tolist(),
            "Cd": self.Cd.tolist(),
            "Dd": self.Dd.tolist(),
        }


def discretize(model, ts: float, method: str, *, prewarp: float | None = None) -> DiscreteStateSpace:
    """The discrete-time model of a continuous state-space model.

    Parameters
    ----------
    model : compiler.StateSpace
    ts : sample time T [s]
    method : one of ``METHODS`` (see the module docstring)
    prewarp : for ``tustin``, the frequency [rad/s] the map makes exact

    Returns
    -------
    DiscreteStateSpace
        With the model's state names; for ``matched`` (single input and
        output only) a controllable canonical realization of the matched
        transfer function, states ``xd1``, ``xd2``, ...

    Raises
    ------
    CircuitError
        For an unknown method, T <= 0, a prewarp outside (0, pi/T) or with
        another method, or ``matched`` on a model with several inputs or outputs.

    Examples
    --------
    The notes' example 2.3, y'' + 3y' + 2y = u at T = 1 s:

    >>> from netc.compiler.lti.model import StateSpace
    >>> m = StateSpace([[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]],
    ...                states=["x1", "x2"], inputs=["u"], outputs=["y"])
    >>> d = discretize(m, 1.0, "zoh")
    >>> print(d.Ad.round(4)); print(d.Bd.round(4))
    [[ 0.6004  0.2325]
     [-0.4651 -0.0972]]
    [[0.1998]
     [0.2325]]
    """
    A, B, C, D = model.dense()
    method = resolve_method(ts, method, prewarp)
    if method == "matched":
        if B.shape[1] != 1 or C.shape[0] != 1:
            raise CircuitError.at(
                None,
                f"the matched method maps one transfer function; the model has {B.shape[1]} inputs and {C.shape[0]} outputs",
                "choose one input and one output",
            )
        Ad, Bd, Cd, Dd = matched_state_space(A, B, C, D, ts)
        states = tuple(f"xd{i + 1}" for i in range(Ad.shape[0]))
    else:
        Ad, Bd, Cd, Dd = discretize_matrices(A, B, C, D, ts, method, prewarp=prewarp)
        states = tuple(model.states)
    return DiscreteStateSpace(
        np.asarray(Ad),
        np.asarray(Bd),
        np.asarray(Cd),
        np.asarray(Dd),
        float(ts),
        states,
        tuple(model.inputs),
        tuple(model.outputs),
        method,
    )
