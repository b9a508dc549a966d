"""Netlists of large linear circuits of several shapes, for the side-by-side benchmarks.

Every generator returns the netlist text (title, cards, the analysis lines
given, ``.end``) in the dialect netc and ngspice both read (R, L, C, V, E, G,
F and H cards only), and names its output signal in ``OUTPUT`` form:
``busy_line`` (an RLC line matched at both ends), ``rc_mesh`` (a square grid
of resistors with a capacitor at every node), ``random_network`` (a sparse
random RLC network with controlled sources). The Sallen-Key cascade is in
``bench.ladders``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

__all__ = ["busy_line", "rc_mesh", "random_network", "line_delay"]


def _netlist(title: str, cards: list[str], analyses: Sequence[str]) -> str:
    return "\n".join([title, *cards, *analyses, ".end", ""])


def line_delay(sections: int, *, l: float = 1e-6, c: float = 1e-9) -> float:  # noqa: E741
    """The delay of ``busy_line``'s line [s]: sections sqrt(L C)."""
    return sections * (l * c) ** 0.5


def busy_line(
    sections: int,
    *,
    source: str,
    r: float = 0.05,
    l: float = 1e-6,  # noqa: E741 - inductance per section, as the card writes it
    c: float = 1e-9,
    analyses: Sequence[str] = (),
) -> str:
    """A lossy LC line matched at both ends (source and load sqrt(L/C)); output v(n{sections}).

    Section k: L from n(k) to m(k), R from m(k) to n(k+1), C from n(k+1) to ground.
    ``source`` is V1's value text (``DC 0 AC 1 PULSE(...)``).
    """
    z0 = (l / c) ** 0.5
    cards = [f"V1 in 0 {source}", f"Rs in n0 {z0:.6g}"]
    for k in range(sections):
        cards += [f"L{k} n{k} m{k} {l:g}", f"R{k} m{k} n{k + 1} {r:g}", f"C{k} n{k + 1} 0 {c:g}"]
    cards.append(f"Rload n{sections} 0 {z0:.6g}")
    return _netlist(f"matched RLC line, {sections} sections", cards, analyses)


def rc_mesh(side: int, *, source: str, r: float = 1e3, c: float = 1e-12, analyses: Sequence[str] = ()) -> str:
    """A side x side grid of resistors r with c from every node to ground, driven at one corner through r.

    Nodes ``x{i}_{j}``; the output is v(x{side-1}_{side-1}), the far corner.
    """
    cards = [f"V1 in 0 {source}", f"Rin in x0_0 {r:g}"]
    for i in range(side):
        for j in range(side):
            node = f"x{i}_{j}"
            cards.append(f"C{i}_{j} {node} 0 {c:g}")
            if j + 1 < side:
                cards.append(f"Rh{i}_{j} {node} x{i}_{j + 1} {r:g}")
            if i + 1 < side:
                cards.append(f"Rv{i}_{j} {node} x{i + 1}_{j} {r:g}")
    return _netlist(f"RC mesh {side} x {side}", cards, analyses)


def random_network(nodes: int, *, source: str, seed: int = 1, analyses: Sequence[str] = ()) -> str:
    """A sparse random RLC network on ``nodes`` nodes with VCCS, VCVS and CCCS; output v(k{nodes-1}).

    A path of resistors joins the nodes k0, k1, ... in turn, and every node has
    a capacitor and a resistor to ground; three more elements a node join k(a)
    to a random k(b) at most 30 further on (resistors, inductors in series with
    a resistor, controlled sources). Values are random within a decade or so;
    the losses are large enough, and the controlled sources weak enough, that
    the network is stable.
    """
    rng = np.random.default_rng(seed)
    cards = [f"V1 in 0 {source}", "Rin in k0 50"]
    for k in range(nodes):
        cards.append(f"C{k} k{k} 0 {rng.uniform(0.5, 2.0) * 1e-12:.4g}")
        cards.append(f"Rg{k} k{k} 0 {rng.uniform(1, 10) * 1e3:.4g}")
        if k:
            cards.append(f"Rp{k} k{k - 1} k{k} {rng.uniform(10, 100):.4g}")
    for j in range(3 * nodes):
        a = int(rng.integers(0, nodes - 1))
        b = min(nodes - 1, a + 1 + int(rng.integers(0, 30)))
        kind = rng.random()
        if kind < 0.45:
            cards.append(f"R{j} k{a} k{b} {rng.uniform(20, 500):.4g}")
        elif kind < 0.8:
            cards += [f"L{j} k{a} q{j} {rng.uniform(0.1, 5) * 1e-9:.4g}", f"Rq{j} q{j} k{b} {rng.uniform(5, 50):.4g}"]
        elif kind < 0.9:
            cards.append(f"G{j} k{b} 0 k{a} 0 {rng.uniform(-1, 1) * 1e-4:.4g}")
        elif kind < 0.95:
            cards += [
                f"E{j} e{j} 0 k{a} 0 {rng.uniform(-0.5, 0.5):.4g}",
                f"Re{j} e{j} k{b} {rng.uniform(1, 10) * 1e3:.4g}",
            ]
        else:
            cards += [f"Vs{j} k{a} s{j} 0", f"Rs{j} s{j} k{b} {rng.uniform(50, 500):.4g}",
                      f"F{j} k{b} 0 Vs{j} {rng.uniform(-0.05, 0.05):.4g}"]  # fmt: skip
    return _netlist(f"random RLC network, {nodes} nodes", cards, analyses)
