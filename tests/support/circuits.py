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

if TYPE_CHECKING:
    from hypothesis.strategies import SearchStrategy

__all__ = [
    "KINDS",
    "DEGENERATE",
    "Part",
    "RandomCircuit",
    "generate",
    "random_circuit",
    "topological_order",
    "circuits",
]

KINDS = ("R", "C", "L", "K", "E", "F", "G", "H", "V", "I")
DEGENERATE = ("cap_loop", "cap_across_source", "series_inductors", "inductor_cutset")
_TITLE = "random linear circuit for netc tests"


@dataclass(frozen=True)
class Part:
    """One element of a generated circuit, with its card's fields.

    ``nodes`` is ``(n+, n-)`` (empty for K). ``value`` is the resistance [Ohm],
    capacitance [F], inductance [H], coupling k, DC value [V or A], voltage
    gain, transconductance [S], current gain or transresistance [Ohm].
    ``control`` holds the controlling nodes (E, G), the controlling V source
    (F, H) or the coupled inductors (K); ``ac`` is a source's AC magnitude and
    ``pulse`` its ``PULSE(v1 v2 td tr tf pw per)`` parameters.
    """

    name: str
    kind: str
    nodes: tuple[str, ...]
    value: float
    control: tuple[str, ...] = ()
    ac: float = 0.0
    pulse: tuple[float, ...] | None = None

    @property
    def card(self) -> str:
        """The element's netlist card."""
        fields = [self.name, *self.nodes]
        if self.kind == "K":
            return " ".join([*fields, *self.control, repr(self.value)])
        if self.kind in "VI":
            fields += ["DC", repr(self.value)] + (["AC", repr(self.ac)] if self.ac else [])
            pulse = self.pulse and "PULSE(" + " ".join(map(repr, self.pulse)) + ")"
            return " ".join(fields + ([pulse] if pulse else []))
        return " ".join([*fields, *self.control, repr(self.value)])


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


class _UnionFind:
    """Connected components of the nodes, one branch at a time."""

    def __init__(self) -> None:
        self._parent: dict[str, str] = {}

    def _find(self, node: str) -> str:
        root = self._parent.setdefault(node, node)
        while root != self._parent[root]:
            root = self._parent[root]
        self._parent[node] = root
        return root

    def union(self, a: str, b: str) -> bool:
        """Join two nodes; False when they were connected already (the branch closes a loop)."""
        root_a, root_b = self._find(a), self._find(b)
        self._parent[root_a] = root_b
        return root_a != root_b

    def connected(self, a: str, b: str) -> bool:
        return self._find(a) == self._find(b)


def _rank(edges: Sequence[tuple[str, str]], nodes: Sequence[str] = ()) -> int:
    """Rank of the incidence matrix of ``edges``: the branches of a spanning forest."""
    forest = _UnionFind()
    for node in nodes:
        forest.connected(node, node)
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


def _value_range(kind: str, extreme: bool) -> tuple[float, float]:
    """Log-uniform range of R [Ohm], C [F] and L [H]; ``extreme`` mixes pF with MOhm."""
    realistic = {"R": (1e2, 1e5), "C": (1e-9, 1e-6), "L": (1e-5, 1e-2)}
    wide = {"R": (1.0, 1e7), "C": (1e-12, 1e-5), "L": (1e-9, 1.0)}
    return (wide if extreme else realistic)[kind]


def _round(value: float) -> float:
    """Three significant digits, so that the card and the part hold the same number."""
    return float(f"{value:.3g}")


class _Builder:
    """Adds parts while keeping the union-finds that rule out forbidden loops."""

    def __init__(self, rng: np.random.Generator, n_nodes: int, kinds: Collection[str], extreme: bool) -> None:
        self.rng, self.kinds, self.extreme = rng, kinds, extreme
        self.main = ("0", *(str(i) for i in range(1, n_nodes + 1)))
        self.parts: list[Part] = []
        self.counts: Counter[str] = Counter()
        self.cv, self.vl = _UnionFind(), _UnionFind()
        low, high = _value_range("R", extreme)
        self.r_typ = float(np.sqrt(low * high))

    # -- primitives --
    def add(
        self,
        kind: str,
        nodes: tuple[str, ...],
        value: float,
        *,
        prefix: str = "",
        control: tuple[str, ...] = (),
        ac: float = 0.0,
    ) -> Part:
        self.counts[prefix or kind] += 1
        part = Part(f"{prefix or kind}{self.counts[prefix or kind]}", kind, nodes, value, control, ac)
        self.parts.append(part)
        if kind in "CVEH":
            self.cv.union(*nodes)
        if kind in "LVEH":
            self.vl.union(*nodes)
        return part

    def node(self) -> str:
        self.counts["node"] += 1
        return f"n{self.counts['node']}"

    def pair(self) -> tuple[str, str]:
        a, b = self.rng.choice(len(self.main), 2, replace=False)
        return self.main[a], self.main[b]

    def sample(self, kind: str) -> float:
        low, high = _value_range(kind, self.extreme)
        return _round(low * (high / low) ** self.rng.random())

    def signed(self, low: float, high: float) -> float:
        return _round(self.rng.choice((-1.0, 1.0)) * self.rng.uniform(low, high))

    def free_pair(self, *finds: _UnionFind) -> tuple[str, str]:
        """Two nodes no branch tracked by ``finds`` joins yet: a random pair, else one through a new R."""
        p, q = self.pair()
        if any(find.connected(p, q) for find in finds):
            inner = self.node()
            self.add("R", (p, inner), self.sample("R"))
            p = inner
        return p, q

    # -- skeleton --
    def resistor_tree(self) -> None:
        placed = ["0"]
        for index in self.rng.permutation(np.arange(1, len(self.main))):
            ends = [self.main[index], placed[self.rng.integers(len(placed))]]
            self.add("R", tuple(self.rng.permutation(ends).tolist()), self.sample("R"))
            placed.append(self.main[index])

    def input_source(self) -> Part:
        node = self.main[self.rng.integers(1, len(self.main))]
        if "V" in self.kinds:
            return self.add("V", (node, "0"), 0.0, ac=1.0)
        return self.add("I", ("0", node), 0.0, ac=1.0)

    # -- one element of each kind --
    def resistor(self) -> None:
        self.add("R", self.pair(), self.sample("R"))

    def capacitor(self) -> None:
        self.add("C", self.free_pair(self.cv), self.sample("C"))

    def inductor(self) -> None:
        self.add("L", self.free_pair(self.vl), self.sample("L"))

    def voltage_source(self) -> None:
        self.add("V", self.free_pair(self.cv, self.vl), self.signed(0.1, 1.0))

    def current_source(self) -> None:
        self.add("I", self.pair(), _round(self.signed(0.1, 1.0) / self.r_typ))

    def vcvs(self) -> None:
        p, q = self.pair()
        inner = self.node()
        self.add("E", (inner, q), self.signed(0.1, 0.9), control=self.pair())
        self.add("R", (p, inner), self.sample("R"))

    def ccvs(self) -> None:
        control = self.control_source()
        p, q = self.pair()
        inner = self.node()
        self.add("H", (inner, q), _round(self.signed(0.1, 0.9) * self.r_typ), control=(control,))
        self.add("R", (p, inner), self.sample("R"))

    def vccs(self) -> None:
        self.add("G", self.pair(), _round(self.signed(0.05, 0.5) / self.r_typ), control=self.pair())

    def cccs(self) -> None:
        control = self.control_source()
        self.add("F", self.pair(), self.signed(0.1, 0.9), control=(control,))

    def control_source(self) -> str:
        """An existing V source, or a new 0 V sense source in series with a new R, C or L."""
        sources = [p.name for p in self.parts if p.kind == "V"]
        if sources and self.rng.random() < 0.5:
            return str(self.rng.choice(sources))
        kind = str(self.rng.choice(["R", *(k for k in "CL" if k in self.kinds)]))
        p, q = self.pair()
        if (kind == "C" and self.cv.connected(p, q)) or (kind == "L" and self.vl.connected(p, q)):
            kind = "R"
        inner = self.node()
        sense = self.add("V", (p, inner), 0.0, prefix="VS")
        self.add(kind, (inner, q), self.sample(kind))
        return sense.name

    def couplings(self, perfect: bool) -> None:
        """K on random disjoint pairs of inductors (at least one pair)."""
        inductors = [p.name for p in self.parts if p.kind == "L"]
        shuffled = [inductors[i] for i in self.rng.permutation(len(inductors))]
        pairs = list(zip(shuffled[0::2], shuffled[1::2]))
        for index, pair in enumerate(pairs[: self.rng.integers(1, len(pairs) + 1)] if pairs else []):
            k = 1.0 if perfect and index == 0 else self.signed(0.1, 0.9)
            self.add("K", (), k, control=pair)

    # -- degenerate structures --
    def cap_loop(self) -> None:
        a, b, c = (self.main[i] for i in self.rng.choice(len(self.main), 3, replace=False))
        for ends in ((a, b), (b, c), (c, a)):
            self.add("C", ends, self.sample("C"))

    def series_inductors(self) -> None:
        p, q = self.free_pair(self.vl)
        inner = self.node()
        self.add("L", (p, inner), self.sample("L"))
        self.add("L", (inner, q), self.sample("L"))

    def inductor_cutset(self) -> None:
        """An inductor star (three inductors meeting at a node of their own) and I in series with L."""
        centre = self.node()
        for _ in range(3):
            q = self.main[self.rng.integers(len(self.main))]
            if self.vl.connected(centre, q):
                inner = self.node()
                self.add("R", (q, inner), self.sample("R"))
                q = inner
            self.add("L", (centre, q), self.sample("L"))
        p, q = self.pair()
        inner = self.node()
        self.add("I", (p, inner), _round(self.signed(0.1, 1.0) / self.r_typ))
        self.add("L", (inner, q), self.sample("L"))


_PLACERS = {
    "R": _Builder.resistor,
    "C": _Builder.capacitor,
    "L": _Builder.inductor,
    "V": _Builder.voltage_source,
    "I": _Builder.current_source,
    "E": _Builder.vcvs,
    "F": _Builder.cccs,
    "G": _Builder.vccs,
    "H": _Builder.ccvs,
}


def _build(
    rng: np.random.Generator,
    n_nodes: int,
    kinds: Collection[str],
    degenerate: Collection[str],
    perfect_coupling: bool,
    extreme: bool,
    n_elements: int | None,
) -> list[Part]:
    builder = _Builder(rng, n_nodes, kinds, extreme)
    builder.resistor_tree()
    source = builder.input_source()
    if "cap_across_source" in degenerate:
        builder.add("C", source.nodes, builder.sample("C"))
    for name in ("cap_loop", "series_inductors", "inductor_cutset"):
        if name in degenerate:
            getattr(builder, name)()
    required = [k for k in kinds if k != "K"] + (["L"] if "K" in kinds else [])
    count = max(len(required), rng.integers(n_nodes, 2 * n_nodes + 1) if n_elements is None else n_elements)
    placeable = [k for k in kinds if k != "K"]
    draws = required + [str(k) for k in rng.choice(placeable, count - len(required))]
    for index in rng.permutation(len(draws)):
        _PLACERS[draws[index]](builder)
    if "K" in kinds:
        builder.couplings(perfect_coupling)
    return builder.parts


def _check_options(n_nodes: int, kinds: Collection[str], degenerate: Collection[str]) -> None:
    unknown = set(kinds) - set(KINDS) or set(degenerate) - set(DEGENERATE)
    if unknown:
        raise ValueError(f"unknown kinds or degenerate structures {sorted(unknown)}: use {KINDS} and {DEGENERATE}")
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
    high = 1.0 if source.startswith("V") else _round(1.0 / r_typ)
    times = [_round(time_scale * f) for f in (0.1, 0.05, 0.05, 2.0, 10.0)]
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
        parts = _build(rng, n_nodes, kinds, degenerate, perfect_coupling, extreme, n_elements)
        try:
            natural = dense_mna.poles(parts)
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
        low, high = _value_range("R", extreme)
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


def random_circuit(
    rng: np.random.Generator | int,
    *,
    n_nodes: int,
    kinds: Collection[str] = KINDS,
    degenerate: Collection[str] = (),
    perfect_coupling: bool = False,
    pulse: bool = False,
    extreme: bool = False,
) -> str:
    """The netlist text of :func:`generate` (same options); use :func:`generate` for the metadata."""
    return generate(
        rng,
        n_nodes=n_nodes,
        kinds=kinds,
        degenerate=degenerate,
        perfect_coupling=perfect_coupling,
        pulse=pulse,
        extreme=extreme,
    ).text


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
