"""The parts of a random circuit, placed one by one so that no forbidden loop can form.

:mod:`tests.support.circuits` describes the construction and is the public face;
this module holds the element records and the placement rules.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np

__all__ = ["Part", "UnionFind", "value_range", "round3", "build"]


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


class UnionFind:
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


def value_range(kind: str, extreme: bool) -> tuple[float, float]:
    """Log-uniform range of R [Ohm], C [F] and L [H]; ``extreme`` mixes pF with MOhm."""
    realistic = {"R": (1e2, 1e5), "C": (1e-9, 1e-6), "L": (1e-5, 1e-2)}
    wide = {"R": (1.0, 1e7), "C": (1e-12, 1e-5), "L": (1e-9, 1.0)}
    return (wide if extreme else realistic)[kind]


def round3(value: float) -> float:
    """Three significant digits, so that the card and the part hold the same number."""
    return float(f"{value:.3g}")


class _Builder:
    """Adds parts while keeping the union-finds that rule out forbidden loops."""

    def __init__(self, rng: np.random.Generator, n_nodes: int, kinds: Collection[str], extreme: bool) -> None:
        self.rng, self.kinds, self.extreme = rng, kinds, extreme
        self.main = ("0", *(str(i) for i in range(1, n_nodes + 1)))
        self.parts: list[Part] = []
        self.counts: Counter[str] = Counter()
        self.cv, self.vl = UnionFind(), UnionFind()
        low, high = value_range("R", extreme)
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
        low, high = value_range(kind, self.extreme)
        return round3(low * (high / low) ** self.rng.random())

    def signed(self, low: float, high: float) -> float:
        return round3(self.rng.choice((-1.0, 1.0)) * self.rng.uniform(low, high))

    def free_pair(self, *finds: UnionFind) -> tuple[str, str]:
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
        self.add("I", self.pair(), round3(self.signed(0.1, 1.0) / self.r_typ))

    def vcvs(self) -> None:
        p, q = self.pair()
        inner = self.node()
        self.add("E", (inner, q), self.signed(0.1, 0.9), control=self.pair())
        self.add("R", (p, inner), self.sample("R"))

    def ccvs(self) -> None:
        control = self.control_source()
        p, q = self.pair()
        inner = self.node()
        self.add("H", (inner, q), round3(self.signed(0.1, 0.9) * self.r_typ), control=(control,))
        self.add("R", (p, inner), self.sample("R"))

    def vccs(self) -> None:
        self.add("G", self.pair(), round3(self.signed(0.05, 0.5) / self.r_typ), control=self.pair())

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
        self.add("I", (p, inner), round3(self.signed(0.1, 1.0) / self.r_typ))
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


def build(
    rng: np.random.Generator,
    n_nodes: int,
    kinds: Collection[str],
    degenerate: Collection[str],
    perfect_coupling: bool,
    extreme: bool,
    n_elements: int | None,
) -> list[Part]:
    """The parts of one random circuit, in netlist order (see :func:`tests.support.circuits.generate`)."""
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
