"""Netlists of the shapes model-order reduction is for, and closed forms to check them against."""

from __future__ import annotations

import numpy as np

__all__ = ["rc_ladder", "rc_mesh", "rlc_line", "ladder_response", "LOST_DIRECTION"]


def rc_ladder(sections: int, *, r: float = 1e3, c: float = 1e-9, source: str = "V1 n0 0 AC 1") -> str:
    """A source at n0, then R from n(k-1) to n(k) and C from n(k) to ground, k = 1..sections; output the far end."""
    cards = [source]
    for k in range(1, sections + 1):
        cards += [f"R{k} n{k - 1} n{k} {r:g}", f"C{k} n{k} 0 {c:g}"]
    return "\n".join([f"RC ladder of {sections} sections", *cards, f".save v(n{sections})", ".end", ""])


def ladder_response(sections: int, freqs: np.ndarray, *, r: float = 1e3, c: float = 1e-9) -> np.ndarray:
    """v(n_sections) / V1 of the open-ended ladder, from the product of its sections' chain (ABCD) matrices.

    One section is [[1, R], [0, 1]] @ [[1, 0], [sC, 1]]: a series R, then a
    shunt C. With the far end open, v_in = T[0, 0] v_out. The power is taken
    by repeated squaring, in complex arithmetic, one 2 x 2 product per bit.
    """
    s = 2j * np.pi * np.asarray(freqs, dtype=float)
    section = np.empty((s.size, 2, 2), dtype=complex)
    section[:, 0, 0] = 1 + s * r * c
    section[:, 0, 1] = r
    section[:, 1, 0] = s * c
    section[:, 1, 1] = 1
    chain = np.broadcast_to(np.eye(2, dtype=complex), section.shape).copy()
    power, k = section, sections
    while k:
        if k & 1:
            chain = chain @ power
        power, k = power @ power, k >> 1
    return 1.0 / chain[:, 0, 0]


def rc_mesh(rows: int, cols: int, *, r: float = 1e3, c: float = 1e-12, rs: float = 100.0) -> str:
    """A rows x cols grid of R between neighbours and C to ground, driven at one corner through rs, read at the other."""
    cards = ["V1 in 0 AC 1", f"Rs in n0_0 {rs:g}"]
    k = 0
    for i in range(rows):
        for j in range(cols):
            if j + 1 < cols:
                k += 1
                cards.append(f"R{k} n{i}_{j} n{i}_{j + 1} {r:g}")
            if i + 1 < rows:
                k += 1
                cards.append(f"R{k} n{i}_{j} n{i + 1}_{j} {r:g}")
            cards.append(f"C{i}_{j} n{i}_{j} 0 {c:g}")
    return "\n".join([f"RC mesh {rows}x{cols}", *cards, f".save v(n{rows - 1}_{cols - 1})", ".end", ""])


def rlc_line(sections: int, *, r: float = 0.1, l: float = 1e-6, c: float = 1e-9, load: float = 50.0) -> str:  # noqa: E741
    """A lossy LC line driven through 50 Ohm: L and R in series, C to ground, per section; a resistive load."""
    cards = ["V1 in 0 AC 1", "Rs in n0 50"]
    for k in range(sections):
        cards += [f"L{k} n{k} m{k} {l:g}", f"R{k} m{k} n{k + 1} {r:g}", f"C{k} n{k + 1} 0 {c:g}"]
    cards.append(f"Rload n{sections} 0 {load:g}")
    return "\n".join([f"RLC line of {sections} sections", *cards, f".save v(n{sections})", ".end", ""])


#: 4 states (coupled coils, E and G sources) with poles from -171 to -4.6e8 rad/s and Hankel singular values down to
#: 3.9e-11 of the largest from V1 to v(n3) (BUGS.md #17)
LOST_DIRECTION = """lost direction
R1 0 5 1440.0
R2 5 6 38000.0
R3 3 6 6890.0
R4 4 0 6810.0
R5 1 3 96400.0
R6 2 1 1530.0
V1 2 0 DC 0.0 AC 1.0
C1 3 1 9.08e-07
V2 4 2 DC -0.342
R7 6 1 37800.0
L1 6 2 8.03e-05
R8 0 5 4140.0
R9 6 n1 2760.0
V3 n1 0 DC -0.927
E1 n2 5 3 2 0.274
R10 0 n2 646.0
L2 1 4 0.00023
V4 5 4 DC -0.579
R11 1 n3 42300.0
L3 n3 4 9.48e-05
G1 3 2 4 0 -9.33e-05
K1 L2 L1 0.664
.end
"""
