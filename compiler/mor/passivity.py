"""Is a reduced model of an RLC circuit passive? A certificate, a positive-real test on the grid, stability."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .projection import DenseStateSpace
from .response import frequency_response

__all__ = ["Passivity", "passivity", "TOLERANCE"]

#: relative size of a violation that is roundoff, not a loss of passivity
TOLERANCE = 1e-9


@dataclass(frozen=True)
class Passivity:
    """What is known about the passivity of a reduced model.

    Attributes
    ----------
    structure : None for an RLC circuit, else why the circuit's own pencil is not passive
    abscissa : the largest real part of the reduced model's poles [rad/s]
    dissipation : for a model with its port map, the largest eigenvalue of
        [[A + A^T, B - Cp^T], [B^T - Cp, -(Dp + Dp^T)]] relative to its size (a
        value <= 0 certifies passivity with storage |x|^2 / 2, the
        Kalman-Yakubovich-Popov inequality with P = I), else None
    positive_real : the smallest eigenvalue of (Hp + Hp^H) / 2 over the grid,
        relative to the peak |Hp| (>= 0: positive real on the grid), else None
    passive : True, False, or None where passivity was not tested
    certified : True when the dissipation inequality proves it (not only the grid)
    statement : the finding in words
    """

    structure: str | None
    abscissa: float
    dissipation: float | None
    positive_real: float | None
    passive: bool | None
    certified: bool
    statement: str

    def to_json(self) -> dict:
        return {
            "passive": self.passive,
            "certified": self.certified,
            "rlc": self.structure is None,
            "statement": self.statement,
            "spectral_abscissa": self.abscissa,
            "dissipation": self.dissipation,
            "positive_real": self.positive_real,
        }


def _dissipation(model: DenseStateSpace) -> float:
    """The KYP matrix with P = I, inputs scaled so its blocks compare, largest eigenvalue over its norm."""
    A, B, Cp, Dp = model.A, model.B, model.port_C, model.port_D
    size = max(np.linalg.norm(A, 2), 1e-300)
    coupling = max(np.linalg.norm(B, 2), np.linalg.norm(Cp, 2), 1e-300)
    gamma = size / coupling
    M = np.block([[A + A.T, gamma * (B - Cp.T)], [gamma * (B.T - Cp), -(gamma**2) * (Dp + Dp.T)]])
    return float(np.linalg.eigvalsh(0.5 * (M + M.T)).max() / max(np.linalg.norm(M, 2), 1e-300))


def _positive_real(A, B, C, D, omega: np.ndarray) -> float:
    H = frequency_response(A, B, C, D, 1j * omega)
    hermitian = 0.5 * (H + np.conj(np.swapaxes(H, 1, 2)))
    lowest = np.linalg.eigvalsh(hermitian).min()
    return float(lowest / max(np.abs(H).max(), 1e-300))


def passivity(
    model: DenseStateSpace, *, structure: str | None, port_signs: np.ndarray | None, omega: np.ndarray, preserved: bool
) -> Passivity:
    """Check ``model`` (a reduced model of a circuit with ``structure``) on the grid ``omega`` [rad/s].

    ``preserved`` says the method keeps passivity by construction (PRIMA's
    congruence on an RLC pencil). The port map (``model.port_C``) is tested
    when the model has one; otherwise, when the outputs are the inputs' port
    outputs up to ``port_signs`` (see ``MnaSystem.port_signs``), the model's own
    transfer matrix is.
    """
    poles = np.linalg.eigvals(model.A) if model.order else np.zeros(0)
    abscissa = float(poles.real.max(initial=-np.inf)) if poles.size else float("-inf")
    if structure is not None:
        return Passivity(
            structure,
            abscissa,
            None,
            None,
            None,
            False,
            f"not tested: the circuit is not passive by structure ({structure})",
        )
    dissipation = positive_real = None
    if model.port_C is not None:
        dissipation = _dissipation(model) if model.order else 0.0
        positive_real = _positive_real(model.A, model.B, model.port_C, model.port_D, omega)
    elif port_signs is not None:
        S = port_signs[:, None]
        positive_real = _positive_real(model.A, model.B, S * model.C, S * model.D, omega)
    else:
        return Passivity(
            None,
            abscissa,
            None,
            None,
            None,
            False,
            "not tested: balanced truncation does not keep passivity, and the outputs are not the inputs' "
            "ports (the current of each voltage source, the voltage across each current source)",
        )
    certified = dissipation is not None and dissipation <= TOLERANCE
    stable = abscissa <= TOLERANCE * max(float(np.abs(poles).max(initial=0.0)), 1e-300)
    on_grid = positive_real >= -TOLERANCE and stable
    if certified:
        how = "preserved by the congruence on the RLC pencil, " if preserved else ""
        statement = (
            f"passive: {how}certified by the dissipation inequality with storage |x|^2/2 "
            f"(margin {dissipation:.1e}); positive real on the grid (min {positive_real:.1e})"
        )
    elif on_grid:
        statement = (
            f"passive on the grid: stable, and the port map is positive real there (min {positive_real:.1e}); "
            "no certificate"
        )
    elif not stable:
        statement = f"not passive: a pole has real part {abscissa:.3g} rad/s"
    else:
        statement = f"not passive: the Hermitian part of the port map reaches {positive_real:.1e} of its peak"
    return Passivity(None, abscissa, dissipation, positive_real, certified or on_grid, certified, statement)
