"""An independent mini netlist reader and MNA solver, used only to cross-check the samples.

This is deliberately *not* netc: it reads the small subset of SPICE the
samples use (R, C, L, K, V, I, E, G, H and netc's ``opamp`` E card, values with
SI suffixes and ``{a/b}`` braces, ``IC=``), builds the textbook MNA pencil
(G + s Cm) z = Bu u, and evaluates transfer functions, impedances, the DC
operating point and natural frequencies numerically.  It also writes the same
circuit as a plain ngspice deck (``opamp`` cards become E sources of gain 1e9,
or of the finite gain A0) for the ngspice cross-checks.

Not part of netc; needs numpy/scipy only.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

_SUFFIX = [
    ("meg", 1e6),
    ("mil", 25.4e-6),
    ("t", 1e12),
    ("g", 1e9),
    ("k", 1e3),
    ("m", 1e-3),
    ("u", 1e-6),
    ("n", 1e-9),
    ("p", 1e-12),
    ("f", 1e-15),
]


def value(text: str) -> float:
    text = text.strip()
    if text.startswith("{") and text.endswith("}"):
        expr = text[1:-1]
        if not re.fullmatch(r"[0-9eE+\-*/(). ]+", expr):
            raise ValueError(f"unsupported brace expression {text!r}")
        return float(eval(expr, {"__builtins__": {}}, {}))
    m = re.fullmatch(r"([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)([a-zA-Z]*)", text)
    if not m:
        raise ValueError(f"cannot read value {text!r}")
    number, suffix = float(m.group(1)), m.group(2).lower()
    for name, scale in _SUFFIX:
        if suffix.startswith(name):
            return number * scale
    return number


@dataclass
class Element:
    name: str
    kind: str  # R C L K V I E G H OPAMP
    nodes: tuple
    value: float | None = None
    ic: float | None = None
    dc: float = 0.0
    ac: float = 0.0
    ctrl: tuple = ()  # E/G: controlling nodes; H: controlling source; K: inductors
    line: str = ""


@dataclass
class Netlist:
    title: str
    elements: list
    cards: list = field(default_factory=list)  # dot cards, verbatim
    comments: list = field(default_factory=list)

    def get(self, name):
        for e in self.elements:
            if e.name.lower() == name.lower():
                return e
        raise KeyError(name)

    @property
    def sources(self):
        return [e for e in self.elements if e.kind in ("V", "I")]

    @property
    def nodes(self):
        seen = []
        for e in self.elements:
            if e.kind == "K":
                continue
            for n in list(e.nodes) + (list(e.ctrl) if e.kind in ("E", "G", "OPAMP") else []):
                n = n.lower()
                if n not in ("0", "gnd") and n not in seen:
                    seen.append(n)
        return seen


def _source_values(tokens):
    dc, ac = 0.0, 0.0
    text = " ".join(tokens)
    text = re.sub(r"\b(pulse|sin|exp|pwl)\s*\([^)]*\)", " ", text, flags=re.I)
    toks = text.split()
    i = 0
    while i < len(toks):
        t = toks[i].lower()
        if t == "dc":
            dc = value(toks[i + 1])
            i += 2
        elif t == "ac":
            ac = value(toks[i + 1])
            i += 2
            if i < len(toks) and re.match(r"^[0-9.+-]", toks[i]):
                i += 1  # AC phase
        else:
            dc = value(toks[i])
            i += 1
    return dc, ac


def parse(text: str) -> Netlist:
    lines = text.splitlines()
    title, elements, cards, comments = lines[0], [], [], []
    logical = []
    for raw in lines[1:]:
        if raw.startswith("+") and logical:
            logical[-1] += " " + raw[1:]
        else:
            logical.append(raw)
    for raw in logical:
        line = raw.strip()
        if not line:
            continue
        if line.startswith("*"):
            comments.append(line)
            continue
        line = re.split(r"\s;|\s\$\s|//", line)[0].strip()
        if line.startswith("."):
            cards.append(line)
            continue
        tok = line.split()
        name, kind = tok[0], tok[0][0].upper()
        if kind in "RCL":
            ic = None
            rest = []
            for t in tok[3:]:
                if t.lower().startswith("ic="):
                    ic = value(t[3:])
                else:
                    rest.append(t)
            elements.append(Element(name, kind, (tok[1], tok[2]), value(rest[0]), ic=ic, line=line))
        elif kind == "K":
            elements.append(Element(name, "K", (), value(tok[3]), ctrl=(tok[1], tok[2]), line=line))
        elif kind in "VI":
            dc, ac = _source_values(tok[3:])
            elements.append(Element(name, kind, (tok[1], tok[2]), dc=dc, ac=ac, line=line))
        elif kind == "E" and tok[3].lower() == "opamp":
            gain = value(tok[6]) if len(tok) > 6 else None
            elements.append(Element(name, "OPAMP", (tok[1], tok[2]), gain, ctrl=(tok[4], tok[5]), line=line))
        elif kind in "EG":
            elements.append(Element(name, kind, (tok[1], tok[2]), value(tok[5]), ctrl=(tok[3], tok[4]), line=line))
        elif kind == "H":
            elements.append(Element(name, "H", (tok[1], tok[2]), value(tok[4]), ctrl=(tok[3],), line=line))
        else:
            raise ValueError(f"mini parser: unsupported card {line!r}")
    return Netlist(title, elements, cards, comments)


class MNA:
    """(G + s Cm) z = Bu u + Bj j ; unknowns: node voltages then branch currents.

    ``extra`` are injections at state elements: ("C", name) a current source
    across the capacitor pushing into its n+ node; ("L", name) a voltage
    source in series with the inductor, aiding its current.
    """

    def __init__(self, net: Netlist, extra=(), zero_sources=False, port=None):
        self.net = net
        self.nodes = net.nodes
        self.idx = {n: i for i, n in enumerate(self.nodes)}
        branch_kinds = ("V", "L", "E", "H", "OPAMP")
        self.branches = [e.name.lower() for e in net.elements if e.kind in branch_kinds]
        nn, nb = len(self.nodes), len(self.branches)
        self.n = nn + nb
        self.bidx = {b: nn + k for k, b in enumerate(self.branches)}
        self.sources = [] if zero_sources else net.sources
        inputs = len(self.sources) + len(extra) + (1 if port else 0)
        G = np.zeros((self.n, self.n))
        Cm = np.zeros((self.n, self.n))
        B = np.zeros((self.n, inputs))
        self.G, self.Cm, self.B = G, Cm, B

        def ni(node):
            node = node.lower()
            return None if node in ("0", "gnd") else self.idx[node]

        def add(M, r, c, v):
            if r is not None and c is not None:
                M[r, c] += v

        def stamp_g(M, a, b, g):
            add(M, a, a, g)
            add(M, b, b, g)
            add(M, a, b, -g)
            add(M, b, a, -g)

        inductance = {e.name.lower(): e.value for e in net.elements if e.kind == "L"}
        col = {s.name.lower(): k for k, s in enumerate(self.sources)}
        for e in net.elements:
            k = e.kind
            if k == "R":
                stamp_g(G, ni(e.nodes[0]), ni(e.nodes[1]), 1.0 / e.value)
            elif k == "C":
                stamp_g(Cm, ni(e.nodes[0]), ni(e.nodes[1]), e.value)
            elif k in ("V", "L", "E", "H", "OPAMP"):
                r = self.bidx[e.name.lower()]
                a, b = ni(e.nodes[0]), ni(e.nodes[1])
                # KCL: branch current leaves node a, enters node b
                add(G, a, r, 1.0)
                add(G, b, r, -1.0)
                if k == "OPAMP" and e.value is None:
                    # nullor: the output current is free; the row says v(in+) = v(in-)
                    add(G, r, ni(e.ctrl[0]), 1.0)
                    add(G, r, ni(e.ctrl[1]), -1.0)
                    continue
                add(G, r, a, 1.0)
                add(G, r, b, -1.0)
                if k == "V":
                    if e.name.lower() in col:
                        B[r, col[e.name.lower()]] = 1.0
                elif k == "L":
                    Cm[r, r] -= e.value
                elif k in ("E", "OPAMP"):
                    add(G, r, ni(e.ctrl[0]), -e.value)
                    add(G, r, ni(e.ctrl[1]), e.value)
                elif k == "H":
                    G[r, self.bidx[e.ctrl[0].lower()]] -= e.value
            elif k == "I":
                if e.name.lower() in col:
                    a, b = ni(e.nodes[0]), ni(e.nodes[1])
                    c = col[e.name.lower()]
                    if a is not None:
                        B[a, c] -= 1.0
                    if b is not None:
                        B[b, c] += 1.0
            elif k == "G":
                a, b = ni(e.nodes[0]), ni(e.nodes[1])
                cp, cn = ni(e.ctrl[0]), ni(e.ctrl[1])
                add(G, a, cp, e.value)
                add(G, a, cn, -e.value)
                add(G, b, cp, -e.value)
                add(G, b, cn, e.value)
        for e in net.elements:
            if e.kind == "K":
                l1, l2 = (x.lower() for x in e.ctrl)
                M = e.value * math.sqrt(inductance[l1] * inductance[l2])
                r1, r2 = self.bidx[l1], self.bidx[l2]
                Cm[r1, r2] -= M
                Cm[r2, r1] -= M
        base = len(self.sources)
        for j, (kind, name) in enumerate(extra):
            e = net.get(name)
            c = base + j
            if kind == "C":
                a, b = ni(e.nodes[0]), ni(e.nodes[1])
                if a is not None:
                    B[a, c] += 1.0
                if b is not None:
                    B[b, c] -= 1.0
            else:
                # row: v(a) - v(b) - sL i = -j
                B[self.bidx[e.name.lower()], c] = -1.0
        if port:
            a, b = ni(port[0]), ni(port[1])
            c = inputs - 1
            if a is not None:
                B[a, c] += 1.0
            if b is not None:
                B[b, c] -= 1.0

    def solve(self, s):
        return np.linalg.solve(self.G + s * self.Cm, self.B.astype(complex))

    def signal(self, z, s, sig):
        """Row vector picking signal ``sig`` out of the solution columns z at s."""
        m = re.fullmatch(r"\s*([vi])\(\s*([^,)\s]+)\s*(?:,\s*([^)\s]+)\s*)?\)\s*", sig, re.I)
        kind, a, b = m.group(1).lower(), m.group(2), m.group(3)

        def v(node):
            node = node.lower()
            return 0.0 * z[0] if node in ("0", "gnd") else z[self.idx[node]]

        if kind == "v":
            return v(a) - (v(b) if b else 0.0)
        e = self.net.get(a)
        if e.kind == "R":
            return (v(e.nodes[0]) - v(e.nodes[1])) / e.value
        if e.kind == "C":
            return s * e.value * (v(e.nodes[0]) - v(e.nodes[1]))
        if e.kind == "I":
            out = 0.0 * z[0]
            k = [x.name.lower() for x in self.sources].index(e.name.lower())
            out[k] = 1.0
            return out
        if e.kind == "G":
            return e.value * (v(e.ctrl[0]) - v(e.ctrl[1]))
        return z[self.bidx[e.name.lower()]]

    def state(self, z, s, name):
        kind, el = name.split("_", 1)
        e = self.net.get(el)
        if kind == "v":
            return self.signal(z, s, f"v({e.nodes[0]},{e.nodes[1]})")
        return z[self.bidx[e.name.lower()]]


def transfer(net, src, sig, s):
    mna = MNA(net)
    k = [x.name.lower() for x in mna.sources].index(src.lower())
    z = mna.solve(s)
    return mna.signal(z, s, sig)[k]


def impedance(net, n1, n2, s):
    mna = MNA(net, zero_sources=True, port=(n1, n2))
    z = mna.solve(s)
    v = mna.signal(z, s, f"v({n1},{n2})")
    return v[-1]


def operating_point(net):
    mna = MNA(net)
    u = np.array([e.dc for e in mna.sources])
    z = np.linalg.solve(mna.G, mna.B @ u) if len(u) else np.zeros(mna.n)
    return mna, z[:, None] if z.ndim == 1 else z


def natural_frequencies(net):
    import scipy.linalg as sla

    mna = MNA(net, zero_sources=True)
    w = sla.eigvals(mna.G, -mna.Cm)
    return np.sort_complex(w[np.isfinite(w) & (np.abs(w) < 1e13)])


# --------------------------------------------------------------------------- ngspice


def ngspice_deck(net: Netlist, ac_source=None, control="", opamp_gain=1e9, rshunt=None, waveforms=None):
    out = [net.title]
    for e in net.elements:
        if e.kind == "OPAMP":
            g = e.value if e.value is not None else opamp_gain
            out.append(f"{e.name} {e.nodes[0]} {e.nodes[1]} {e.ctrl[0]} {e.ctrl[1]} {float(g):.17g}")
        elif e.kind in ("V", "I"):
            ac = 1.0 if (ac_source and e.name.lower() == ac_source.lower()) else 0.0
            wave = (waveforms or {}).get(e.name, "")
            out.append(f"{e.name} {e.nodes[0]} {e.nodes[1]} DC {float(e.dc):.17g} AC {float(ac):.17g} {wave}".rstrip())
        elif e.kind in "RCL":
            ic = f" IC={float(e.ic):.17g}" if e.ic is not None else ""
            out.append(f"{e.name} {e.nodes[0]} {e.nodes[1]} {float(e.value):.17g}{ic}")
        elif e.kind == "K":
            out.append(f"{e.name} {e.ctrl[0]} {e.ctrl[1]} {float(e.value):.17g}")
        elif e.kind in "EG":
            out.append(f"{e.name} {e.nodes[0]} {e.nodes[1]} {e.ctrl[0]} {e.ctrl[1]} {float(e.value):.17g}")
        elif e.kind == "H":
            out.append(f"{e.name} {e.nodes[0]} {e.nodes[1]} {e.ctrl[0]} {float(e.value):.17g}")
    if rshunt:
        out.append(f".options rshunt={float(rshunt):.17g}")
    out.append(".control")
    out.append("set wr_vecnames\nset wr_singlescale\noption numdgt=15")
    out.append(control)
    out.append(".endc\n.end\n")
    return "\n".join(out)


def run_ngspice(deck: str, workdir: str):
    import os
    import subprocess

    path = os.path.join(workdir, "deck.cir")
    with open(path, "w") as f:
        f.write(deck)
    res = subprocess.run(["ngspice", "-b", path], capture_output=True, text=True, timeout=120)
    return res


def read_wrdata(path, names):
    """Columns of a wr_singlescale wrdata file: scale, then per vector 1 (real) or 2 (complex) columns."""
    rows = np.loadtxt(path, skiprows=1, ndmin=2)
    ncol = rows.shape[1] - 1
    per = ncol // len(names)
    out = {"scale": rows[:, 0]}
    for k, n in enumerate(names):
        c = 1 + per * k
        out[n] = rows[:, c] + 1j * rows[:, c + 1] if per == 2 else rows[:, c]
    return out
