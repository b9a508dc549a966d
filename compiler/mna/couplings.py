"""Passivity of coupled inductors: the inductance matrix of every set of K-coupled coils must be positive semi-definite.

The magnetic energy of coils carrying currents i is  i^T L i / 2, which no
passive set of coils can make negative. With positive self inductances L_j
and mutual ones M_jk = k_jk sqrt(L_j L_k), the matrix
D^-1/2 L D^-1/2 (D = diag L) has ones on its diagonal and the coupling
factors off it: L is positive semi-definite exactly when that matrix is, so
the test is free of units and of the spread of the inductances. For two
coils it is |k| <= 1, which the netlist checks already; three or more can
fail with every |k| < 1 (k12 = k13 = k23 = -0.9), and their model then has
a pole in the right half-plane that no passive circuit has. k = 1 exactly
is perfect coupling: singular, positive semi-definite, and accepted. A set
with a negative inductance (accepted, with a warning, as SPICE does) is
not passive by intent and is not checked.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.sparse.csgraph import connected_components

from netc.netlist import elements as el
from netc.netlist.diagnostics import Diagnostic, error

from .triplets import csr

__all__ = ["coupling_errors"]


def _groups(couplings: Sequence[el.MutualInductance], coil: dict[str, int]) -> list[list[int]]:
    """The K cards (by position in ``couplings``) of each set of coils joined by couplings."""
    a = np.array([coil[k.inductor1.lower()] for k in couplings])
    b = np.array([coil[k.inductor2.lower()] for k in couplings])
    labels = connected_components(csr(np.ones(a.size), a, b, (len(coil), len(coil))), directed=False)[1]
    groups: dict[int, list[int]] = {}
    for position, label in enumerate(labels[a].tolist()):
        groups.setdefault(label, []).append(position)
    return list(groups.values())


def _normalized(cards: Sequence[el.MutualInductance], coil: dict[str, int]) -> tuple[np.ndarray, list[int]]:
    """D^-1/2 L D^-1/2 of the coils of ``cards`` (ones on the diagonal, the summed coupling factors
    off it), and those coils in the order of the matrix."""
    members = sorted({coil[name.lower()] for k in cards for name in (k.inductor1, k.inductor2)})
    place = {c: i for i, c in enumerate(members)}
    matrix = np.eye(len(members))
    for k in cards:
        i, j = place[coil[k.inductor1.lower()]], place[coil[k.inductor2.lower()]]
        matrix[i, j] += k.coupling
        matrix[j, i] += k.coupling
    return matrix, members


def coupling_errors(
    inductors: Sequence[el.Inductor], couplings: Sequence[el.MutualInductance], *, rtol: float = 1e-13
) -> list[Diagnostic]:
    """One error, at its first K card, for each set of coupled coils whose inductance matrix is not
    positive semi-definite (an eigenvalue of the normalized matrix below ``-rtol`` times its size).

    Parameters
    ----------
    inductors : the circuit's inductors
    couplings : its K cards (references resolved: each names two of ``inductors``)
    rtol : eigenvalues down to this, relative, are rounding of a singular (perfect) coupling
    """
    if not couplings:
        return []
    coil = {e.name.lower(): i for i, e in enumerate(inductors)}
    inductance = np.array([e.inductance for e in inductors], dtype=float)
    problems = []
    for group in _groups(couplings, coil):
        cards = [couplings[i] for i in group]
        matrix, members = _normalized(cards, coil)
        if np.any(inductance[members] <= 0):
            continue
        smallest = float(np.linalg.eigvalsh(matrix)[0])
        if smallest >= -rtol * len(members):
            continue
        names = ", ".join(inductors[c].name for c in members)
        where = ", ".join(f"{k.name} at {k.span}" if k.span is not None else k.name for k in cards[1:])
        problems.append(
            error(
                cards[0].span,
                f"{', '.join(k.name for k in cards)}: no passive coils have these coupling factors: the "
                f"inductance matrix of {names} is not positive semi-definite (the smallest eigenvalue of its "
                f"normalized form is {smallest:.3g}), which can give even a resistive circuit a growing mode"
                + (f" (the other cards: {where})" if where else ""),
                "the coupling factors of three or more coils are not free: with k12 and k23 given, k13 "
                "must lie within k12 k23 +- sqrt((1 - k12^2) (1 - k23^2)); lower the size of one of them",
            )
        )
    return problems
