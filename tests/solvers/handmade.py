"""Descriptors and state-space models assembled by hand, for solver tests that need no front end.

``Network`` stamps R, C, L, V, I, E (VCVS) and G (VCCS) into the MNA
descriptor the compiler builds (E x' = A x + B u, y = C x + F x' + D u, the
unknowns node voltages then branch currents), small enough to check by hand.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from netc.compiler.lti.model import StateSpace
from netc.compiler.mna.descriptor import Descriptor
from netc.netlist.elements import CurrentSource, VoltageSource

__all__ = ["Network", "rlc_ladder", "state_space"]


@dataclass
class Network:
    """A netlist being stamped; nodes are strings, ``"0"`` is ground."""

    nodes: list[str] = field(default_factory=list)
    branches: list[str] = field(default_factory=list)
    sources: list = field(default_factory=list)
    _g: list = field(default_factory=list)
    _c: list = field(default_factory=list)
    _b: list = field(default_factory=list)

    def node(self, name: str) -> int:
        if name == "0":
            return -1
        if name not in self.nodes:
            self.nodes.append(name)
        return self.nodes.index(name)

    def _branch(self, name: str) -> tuple[str, int]:
        self.branches.append(name)
        return ("branch", len(self.branches) - 1)

    def _pair(self, kind, a: str, b: str, value: float) -> None:
        i, j = self.node(a), self.node(b)
        for r, c, v in ((i, i, value), (j, j, value), (i, j, -value), (j, i, -value)):
            kind.append((r, c, v))

    def R(self, a: str, b: str, ohms: float) -> Network:
        self._pair(self._g, a, b, 1.0 / ohms)
        return self

    def C(self, a: str, b: str, farads: float) -> Network:
        self._pair(self._c, a, b, farads)
        return self

    def G(self, a: str, b: str, ca: str, cb: str, siemens: float) -> Network:
        i, j, k, m = (self.node(n) for n in (a, b, ca, cb))
        for r, c, v in ((i, k, siemens), (i, m, -siemens), (j, k, -siemens), (j, m, siemens)):
            self._g.append((r, c, v))
        return self

    def L(self, name: str, a: str, b: str, henries: float) -> Network:
        i, j = self.node(a), self.node(b)
        k = self._branch(name)
        self._g += [(i, k, 1.0), (j, k, -1.0), (k, i, 1.0), (k, j, -1.0)]
        self._c.append((k, k, -henries))
        return self

    def V(self, name: str, a: str, b: str, dc: float | None = None, *, ac: float = 0.0, waveform=None) -> Network:
        i, j = self.node(a), self.node(b)
        k = self._branch(name)
        self._g += [(i, k, 1.0), (j, k, -1.0), (k, i, 1.0), (k, j, -1.0)]
        self._b.append((k, len(self.sources), 1.0))
        self.sources.append(VoltageSource(name, a, b, dc=dc, ac_magnitude=ac, waveform=waveform))
        return self

    def I(self, name: str, a: str, b: str, dc: float | None = None, *, ac: float = 0.0, waveform=None) -> Network:  # noqa: E743 - the card letter
        i, j = self.node(a), self.node(b)
        column = len(self.sources)
        self._b += [(i, column, -1.0), (j, column, 1.0)]
        self.sources.append(CurrentSource(name, a, b, dc=dc, ac_magnitude=ac, waveform=waveform))
        return self

    def E(self, name: str, a: str, b: str, ca: str, cb: str, gain: float) -> Network:
        i, j, k_, m = (self.node(n) for n in (a, b, ca, cb))
        k = self._branch(name)
        self._g += [(i, k, 1.0), (j, k, -1.0), (k, i, 1.0), (k, j, -1.0), (k, k_, -gain), (k, m, gain)]
        return self

    def unknowns(self) -> tuple[str, ...]:
        return tuple(f"v({n})" for n in self.nodes) + tuple(f"i({b})" for b in self.branches)

    def _matrix(self, triplets, shape) -> sp.csr_array:
        n = len(self.nodes)
        rows, cols, vals = [], [], []
        for r, c, v in triplets:
            r = n + r[1] if isinstance(r, tuple) else r
            c = n + c[1] if isinstance(c, tuple) else c
            if r >= 0 and c >= 0:
                rows.append(r), cols.append(c), vals.append(v)
        return sp.csr_array(sp.coo_array((vals, (rows, cols)), shape=shape))

    def descriptor(self, outputs: list[str]) -> Descriptor:
        """The descriptor with outputs ``v(n)``, ``v(a,b)`` and ``i(X)`` for X an L, V or E."""
        names = self.unknowns()
        size, m = len(names), len(self.sources)
        G = self._matrix(self._g, (size, size))
        E = self._matrix(self._c, (size, size))
        B = self._matrix(self._b, (size, m))
        C = np.zeros((len(outputs), size))
        for row, signal in enumerate(outputs):
            inner = signal[2:-1].split(",")
            if signal.startswith("v"):
                for sign, node in zip((1.0, -1.0), inner):
                    if node != "0":
                        C[row, self.nodes.index(node)] += sign
            else:
                C[row, names.index(signal)] = 1.0
        # G x + E x' = B u, as the compiler stamps it; its descriptor has A = -G
        return Descriptor(
            E=E,
            A=sp.csr_array(-G),
            B=B,
            C=sp.csr_array(C),
            F=sp.csr_array((len(outputs), size)),
            D=sp.csr_array((len(outputs), m)),
            unknowns=names,
            inputs=tuple(s.name for s in self.sources),
            outputs=tuple(outputs),
            sources=tuple(self.sources),
        )


def rlc_ladder(
    sections: int,
    *,
    r: float = 0.1,
    l: float = 1e-6,  # noqa: E741 - inductance per section, as the card writes it
    c: float = 1e-9,
    rs: float = 50.0,
    rl: float = 50.0,
    waveform=None,
) -> Network:
    """V1 -- Rs -- (L, R in series, C to ground) x sections -- RL to ground; output node ``n{sections}``."""
    net = Network().V("V1", "in", "0", 0.0, ac=1.0, waveform=waveform).R("in", "n0", rs)
    for k in range(sections):
        net.L(f"L{k}", f"n{k}", f"m{k}", l).R(f"m{k}", f"n{k + 1}", r).C(f"n{k + 1}", "0", c)
    return net.R(f"n{sections}", "0", rl)


class DrivenModel(StateSpace):
    """A StateSpace with the sources that drive it: what the solvers read of a circuit's model, without a circuit."""

    circuit = descriptor = state_map = None

    def __init__(self, A, B, C, D, *, sources, states, outputs, x0=None, input_shift=None):
        inputs = [s.name for s in sources]
        super().__init__(A, B, C, D, states=states, inputs=inputs, outputs=outputs, x0=x0, input_shift=input_shift)
        self.sources = tuple(sources)


def state_space(A, B, C, D, *, x0=None, sources=None, input_shift=None) -> StateSpace:
    """A StateSpace with generic names (x1.., u1.., y1..) and DC sources of value 0 unless given."""
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    if sources is None:
        sources = tuple(VoltageSource(f"u{j + 1}", f"in{j + 1}", "0") for j in range(m))
    return DrivenModel(
        A,
        B,
        C,
        D,
        sources=sources,
        states=[f"x{i + 1}" for i in range(n)],
        outputs=[f"y{i + 1}" for i in range(p)],
        x0=x0,
        input_shift=input_shift,
    )
