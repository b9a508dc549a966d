"""Random linear circuits, well posed by construction, with their expected model order.

A circuit starts from a random spanning tree of resistors over its main nodes
``1..n_nodes`` and ground, so every node has a resistive DC path to ground and
no cutset can consist of current sources alone. An input source (``V1`` with
``AC 1``, or ``I1`` into a node when V is not among the kinds) comes next, then
at least one element of every requested kind in random order:

- C never closes a loop of capacitors and voltage-type branches (V, E, H),
  L never a loop of inductors and voltage-type branches (a DC short circuit);
  where a random pair of nodes would, the element goes in series with a new
  resistor instead. Extra V sources follow the same rules.
- E and H drive their node through a series resistor (Thevenin form), so they
  are never in a loop with capacitors; F and G sit between main nodes, which the
  resistor tree joins, so they are never in a cutset with inductors.
- F and H are controlled by an existing V source or by a new 0 V sense source
  ``VSk`` in series with a new R, C or L.
- K couples disjoint pairs of inductors with 0.1 <= |k| <= 0.9 (the first k = 1
  with ``perfect_coupling``); gains are moderate (|E|, |F| <= 0.9, |G| <= 0.5 /
  R_typ, |H| <= 0.9 R_typ) and only circuits whose poles are all in the open left
  half-plane are kept (``stable``).

Degenerate structures are added only when asked (``degenerate``):
``"cap_loop"`` a triangle of capacitors, ``"cap_across_source"`` a capacitor
straight across V1, ``"series_inductors"`` two inductors meeting at a node of
their own, ``"inductor_cutset"`` an inductor star and a current source in
series with an inductor.

References
----------
F. H. Branin, "The algebraic-topological basis for network analogies", 1966;
E. S. Kuh and R. A. Rohrer, "The state-variable approach to network analysis",
Proc. IEEE 53(7), 1965 (the order of complexity).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Collection, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from . import dense_mna
from ._builder import Part, UnionFind, build, round3, value_range

if TYPE_CHECKING:
    from hypothesis.strategies import SearchStrategy

__all__ = [
    "KINDS",
    "DEGENERATE",
    "Part",
    "RandomCircuit",
    "generate",
    "topological_order",
    "circuits",
]

KINDS = ("R", "C", "L", "K", "E", "F", "G", "H", "V", "I")
DEGENERATE = ("cap_loop", "cap_across_source", "series_inductors", "inductor_cutset")
_TITLE = "random linear circuit for netc tests"


@dataclass(frozen=True)
class RandomCircuit:
    """A generated netlist and what is known about it by construction.

    Attributes
    ----------
    text : str
        The netlist (title line, one card per part, ``.end``).
    parts : tuple of Part
        The elements in netlist order.
    nodes : tuple of str
        Non-ground nodes in order of appearance (main nodes ``1..n``, internal ``n1, n2, ...``).
    input : str
        The source carrying ``AC 1`` (and the PULSE, if any).
    n_capacitors, n_inductors : int
    expected_order : int or None
        #C + #L - independent C-V loops - independent L-I cutsets
        (:func:`topological_order`); None with ``perfect_coupling``, where k = 1
        lowers the order by an amount that depends on the values around it.
    poles : ndarray
        Natural frequencies [rad/s] from a dense MNA (:func:`tests.support.dense_mna.poles`).
    """

    text: str
    parts: tuple[Part, ...]
    nodes: tuple[str, ...]
    input: str
    n_capacitors: int
    n_inductors: int
    expected_order: int | None
    poles: np.ndarray

    @property
    def time_scale(self) -> float:
        """The slowest time constant, ``max(-1 / Re p)`` [s]; 1 ms for a circuit without poles."""
        return _time_scale(self.poles)

    @property
    def signals(self) -> list[str]:
        """Every node voltage, then the current of every two-terminal element."""
        return [f"v({n})" for n in self.nodes] + [f"i({p.name})" for p in self.parts if p.kind != "K"]


def _rank(edges: Sequence[tuple[str, ...]]) -> int:
    """Rank of the incidence matrix of ``edges``: the branches of a spanning forest."""
    forest = UnionFind()
    return sum(forest.union(a, b) for a, b in edges)


def topological_order(parts: Sequence[Part]) -> int:
    """#C + #L minus the independent loops of C and V-type branches and cutsets of L and I-type branches.

    V-type branches are V, E and H; I-type are I, F and G. The loops are the
    nullity of the C/V subgraph, ``|E_CV| - rank(E_CV)``; the cutsets are
    ``rank(all) - rank(all but L/I)``, each rank counted by union-find. The
    generated circuits have no loops of V-type branches alone and no cutsets
    of I-type branches alone, so every loop removes a capacitor and every
    cutset an inductor (Kuh & Rohrer 1965).
    """
    branches = [p for p in parts if p.kind != "K"]
    cv = [p.nodes for p in branches if p.kind in "CVEH"]
    rest = [p.nodes for p in branches if p.kind not in "LIFG"]
    loops = len(cv) - _rank(cv)
    cutsets = _rank([p.nodes for p in branches]) - _rank(rest)
    count = Counter(p.kind for p in branches)
    return count["C"] + count["L"] - loops - cutsets


def _time_scale(poles: np.ndarray) -> float:
    return float(np.max(-1.0 / poles.real)) if poles.size else 1e-3


def _check_options(n_nodes: int, kinds: Collection[str], degenerate: Collection[str]) -> None:
    unknown = set(kinds) - set(KINDS) or set(degenerate) - set(DEGENERATE)
    if unknown:
        raise ValueError(f"unknown {sorted(unknown)}: kinds are {KINDS}, degenerate structures {DEGENERATE}")
    if not {"V", "I"} & set(kinds):
        raise ValueError("kinds need V or I: the circuit needs an input source")
    if "K" in kinds and "L" not in kinds:
        raise ValueError("K needs L among the kinds")
    if "cap_across_source" in degenerate and "V" not in kinds:
        raise ValueError("cap_across_source needs V among the kinds")
    if n_nodes < (2 if "cap_loop" in degenerate else 1):
        raise ValueError(f"n_nodes = {n_nodes} is too small")


def _with_pulse(parts: list[Part], source: str, time_scale: float, r_typ: float) -> list[Part]:
    """The input source with a single pulse: rise at T/10, T/20 edges, 2T wide (T the time scale)."""
    high = 1.0 if source.startswith("V") else round3(1.0 / r_typ)
    times = [round3(time_scale * f) for f in (0.1, 0.05, 0.05, 2.0, 10.0)]
    return [replace(p, pulse=(0.0, high, *times)) if p.name == source else p for p in parts]


def generate(
    rng: np.random.Generator | int,
    *,
    n_nodes: int,
    kinds: Collection[str] = KINDS,
    degenerate: Collection[str] = (),
    perfect_coupling: bool = False,
    pulse: bool = False,
    extreme: bool = False,
    n_elements: int | None = None,
    stable: bool = True,
    attempts: int = 200,
) -> RandomCircuit:
    """A random well-posed circuit and its metadata (see the module docstring for the construction).

    Parameters
    ----------
    rng : numpy Generator or int
        Randomness (an int seeds a new Generator); the same seed gives the same circuit.
    n_nodes : int
        Main nodes besides ground (internal nodes are added as needed).
    kinds : collection of str
        Element kinds from :data:`KINDS`; each appears at least once.
    degenerate : collection of str
        Structures from :data:`DEGENERATE` to add.
    perfect_coupling : bool
        Make the first K a perfect coupling, k = 1.
    pulse : bool
        Give the input source a PULSE scaled to the circuit's time scale.
    extreme : bool
        Draw R from 1 Ohm to 10 MOhm, C from 1 pF to 10 uF, L from 1 nH to 1 H
        (instead of 100 Ohm-100 kOhm, 1 nF-1 uF, 10 uH-10 mH).
    n_elements : int, optional
        Elements added after the resistor tree and the input (default n_nodes to 2 n_nodes).
    stable : bool
        Keep drawing until every pole is in the open left half-plane.
    attempts : int
        Draws before giving up.

    Returns
    -------
    RandomCircuit

    Raises
    ------
    ValueError
        For options that cannot be met.
    RuntimeError
        When no draw in ``attempts`` is stable.

    Examples
    --------
    >>> circuit = generate(7, n_nodes=3, kinds=("R", "C", "V"))
    >>> circuit.text.splitlines()[0], circuit.expected_order == circuit.n_capacitors
    ('random linear circuit for netc tests', True)
    """
    rng = np.random.default_rng(rng)
    _check_options(n_nodes, kinds, degenerate)
    for _ in range(attempts):
        parts = build(rng, n_nodes, kinds, degenerate, perfect_coupling, extreme, n_elements)
        try:
            natural = dense_mna.poles(parts, refuse_singular=True)
        except np.linalg.LinAlgError:
            continue
        if not stable or np.all(natural.real < 0):
            return _circuit(parts, natural, perfect_coupling=perfect_coupling, pulse=pulse, extreme=extreme)
    raise RuntimeError(f"no stable circuit in {attempts} draws: use fewer controlled sources or nodes")


def _circuit(
    parts: list[Part], natural: np.ndarray, *, perfect_coupling: bool, pulse: bool, extreme: bool
) -> RandomCircuit:
    source = next(p.name for p in parts if p.ac)
    if pulse:
        low, high = value_range("R", extreme)
        parts = _with_pulse(parts, source, _time_scale(natural), float(np.sqrt(low * high)))
    count = Counter(p.kind for p in parts)
    return RandomCircuit(
        text="\n".join([_TITLE, *(p.card for p in parts), ".end", ""]),
        parts=tuple(parts),
        nodes=tuple(dict.fromkeys(n for p in parts for n in p.nodes if n != "0")),
        input=source,
        n_capacitors=count["C"],
        n_inductors=count["L"],
        expected_order=None if perfect_coupling else topological_order(parts),
        poles=natural,
    )


def circuits(
    *,
    min_nodes: int = 1,
    max_nodes: int = 6,
    kinds: Collection[str] = KINDS,
    degenerate: Collection[str] = (),
    perfect_coupling: bool = False,
    pulse: bool = False,
    extreme: bool = False,
) -> SearchStrategy[RandomCircuit]:
    """A hypothesis strategy of :func:`generate` circuits: it draws a seed and ``n_nodes``.

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(circuits(kinds=("R", "L", "I")))
    ... def test_order(circuit):
    ...     assert circuit.expected_order == circuit.n_inductors
    """
    from hypothesis import strategies as st

    @st.composite
    def draw(draw_: st.DrawFn) -> RandomCircuit:
        seed = draw_(st.integers(0, 2**32 - 1))
        return generate(
            seed,
            n_nodes=draw_(st.integers(min_nodes, max_nodes)),
            kinds=kinds,
            degenerate=degenerate,
            perfect_coupling=perfect_coupling,
            pulse=pulse,
            extreme=extreme,
        )

    return draw()
