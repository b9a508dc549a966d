"""Linearizing away from an equilibrium: the affine term of the Taylor expansion and the Teixeira-Zak linear model.

At a state x0 that is not an equilibrium (``netc compile --at ic``: the
state ``.ic``/``IC=`` give), the first-order Taylor expansion of
``x' = f(x, u)`` is affine::

    x' = f(x0, u0) + A (x - x0) + B (u - u0)

with ``A = df/dx`` and ``B = df/du`` at (x0, u0). The small-signal circuit
carries the constant ``f(x0, u0)`` as *drift* current sources, one per node
whose currents do not balance at x0 (``I#drift.<node>``: the current its
capacitors take there), so the compiled model's B columns of those sources
give it exactly; `split_drift` takes them out of the model's inputs.

The Teixeira-Zak formula (lecture notes 002, section 1.2.1; M. C. M. Teixeira
and S. H. Zak, IEEE Trans. Fuzzy Systems, 1999) replaces the affine model of
``x' = F(x) + G(x) u`` by a linear one ``x' = A_tz x + B u``, exact at x0
(``F(x0) = A_tz x0``) and as close to the Jacobian as that allows: row by
row, the nearest ``a_i`` to ``grad F_i(x0)`` with ``a_i . x0 = F_i(x0)``,

    a_i = grad F_i(x0) + (F_i(x0) - x0 . grad F_i(x0)) / |x0|^2  x0    (x0 != 0)

in absolute coordinates (x, not its deviation), B = G(x0), and
``F(x0) = f(x0, u0) - B u0``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["DRIFT", "split_drift", "teixeira_zak", "absolute_state"]

#: the name prefix of the drift current sources of a small-signal circuit at a non-equilibrium state
DRIFT = "I#drift."


def split_drift(model) -> tuple[object, np.ndarray]:
    """The model without its drift inputs, and ``f(x0, u0)``: what those inputs contribute to x' at their values."""
    drift = [j for j, name in enumerate(model.inputs) if name.startswith(DRIFT)]
    if not drift:
        return model, np.zeros(len(model.states))
    B = np.asarray(model.B.toarray() if hasattr(model.B, "toarray") else model.B)
    values = np.array([model.sources[j].dc for j in drift])
    affine = B[:, drift] @ values
    kept = [name for j, name in enumerate(model.inputs) if j not in drift]
    return model.select(inputs=kept), affine


def absolute_state(model, point: dict) -> np.ndarray:
    """The model's states at ``point`` (signal -> value of the non-linear circuit), in absolute terms."""
    unknowns = model.descriptor.unknowns
    x = np.array([float(point.get(name, 0.0)) for name in unknowns])
    return np.asarray(model.state_map @ x, dtype=float)


def teixeira_zak(A: np.ndarray, B: np.ndarray, affine: np.ndarray, x0: np.ndarray, u0: np.ndarray) -> np.ndarray:
    """The Teixeira-Zak matrix A_tz at x0 (see the module docstring), from the Taylor model's A, B and f(x0, u0).

    Examples
    --------
    The notes' pendulum x' = (x2, -sin x1) at x0 = (pi/2, 0): F(x0) = (0, -1), the Jacobian
    [[0, 1], [0, 0]] (cos(pi/2) = 0); the second row becomes (F2/x1, 0) = (-2/pi, 0):

    >>> import numpy as np
    >>> A_tz = teixeira_zak(np.array([[0.0, 1], [0, 0]]), np.zeros((2, 0)), np.array([0.0, -1]),
    ...                     np.array([np.pi / 2, 0]), np.zeros(0))
    >>> np.round(A_tz, 6).tolist()
    [[0.0, 1.0], [-0.63662, 0.0]]
    """
    norm = float(x0 @ x0)
    if norm == 0.0:  # at the origin F(0) = A 0 for any A: the Jacobian itself
        return np.array(A, dtype=float)
    F = affine - (B @ u0 if B.size else 0.0)
    correction = (F - A @ x0) / norm
    return A + np.outer(correction, x0)
