"""Netlists for the benchmarks: RC and RLC ladders and cascades of Sallen-Key stages.

Every generator returns the netlist text (title, cards, the analysis lines
given, ``.end``) in the dialect netc and ngspice both read: only R, L, C,
V and E cards, so the same file runs in both.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["rc_ladder", "rlc_ladder", "sallen_key_cascade"]


def _netlist(title: str, cards: list[str], analyses: Sequence[str]) -> str:
    return "\n".join([title, *cards, *analyses, ".end", ""])


def rc_ladder(sections: int, *, r: float = 1e3, c: float = 1e-9, analyses: Sequence[str] = ()) -> str:
    """V1 at n0, then R from n(k-1) to n(k) and C from n(k) to ground, k = 1..sections; output v(n{sections}).

    V1 carries ``AC 1`` and a 1 V step with 1 us edges.
    """
    cards = ["V1 n0 0 DC 0 AC 1 PULSE(0 1 0 1u 1u 1 2)"]
    for k in range(1, sections + 1):
        cards += [f"R{k} n{k - 1} n{k} {r:g}", f"C{k} n{k} 0 {c:g}"]
    return _netlist(f"RC ladder, {sections} sections", cards, analyses)


def rlc_ladder(
    sections: int,
    *,
    r: float = 0.1,
    l: float = 1e-6,  # noqa: E741 - inductance per section, as the card writes it
    c: float = 1e-9,
    source_resistance: float = 50.0,
    load: float = 50.0,
    analyses: Sequence[str] = (),
) -> str:
    """A lossy LC transmission line: V1 -- Rs -- (L, R in series; C to ground) x sections -- load.

    Nodes: ``in``, then ``n0`` after Rs; section k runs L from n(k) to m(k), R from
    m(k) to n(k+1), C from n(k+1) to ground; the output is v(n{sections}). With the
    defaults the line impedance is sqrt(L/C) = 31.6 Ohm, the delay sqrt(LC) =
    31.6 ns per section and the cutoff 2/sqrt(LC) = 10 MHz. V1 carries ``AC 1``
    and a 1 V step with 1 us edges.
    """
    cards = ["V1 in 0 DC 0 AC 1 PULSE(0 1 0 1u 1u 1 2)", f"Rs in n0 {source_resistance:g}"]
    for k in range(sections):
        cards += [f"L{k} n{k} m{k} {l:g}", f"R{k} m{k} n{k + 1} {r:g}", f"C{k} n{k + 1} 0 {c:g}"]
    cards.append(f"Rload n{sections} 0 {load:g}")
    return _netlist(f"RLC ladder, {sections} sections", cards, analyses)


def sallen_key_cascade(
    stages: int,
    *,
    r: float = 10e3,
    c1: float = 20e-9,
    c2: float = 10e-9,
    gain: float = 1e5,
    pulse: str = "PULSE(0 1 0 10u 10u 20m 40m)",
    analyses: Sequence[str] = (),
) -> str:
    """Unity-gain Sallen-Key low-pass stages in cascade, each op-amp a VCVS of gain ``gain``.

    Stage k: R from the previous output to a(k), R from a(k) to b(k), C1 from
    a(k) to o(k), C2 from b(k) to ground, and E(k) o(k) 0 b(k) o(k) gain (a
    follower). Two states a stage; the defaults give a Butterworth pair at
    1.1 kHz. The output is v(o{stages - 1}); V1 at ``in`` carries the pulse.
    """
    cards = [f"V1 in 0 DC 0 AC 1 {pulse}"]
    previous = "in"
    for k in range(stages):
        cards += [
            f"Ra{k} {previous} a{k} {r:g}",
            f"Rb{k} a{k} b{k} {r:g}",
            f"C1_{k} a{k} o{k} {c1:g}",
            f"C2_{k} b{k} 0 {c2:g}",
            f"E{k} o{k} 0 b{k} o{k} {gain:g}",
        ]
        previous = f"o{k}"
    return _netlist(f"{stages} cascaded Sallen-Key low-pass stages", cards, analyses)
