"""MNA stamps: one small pure function per element kind, dispatched by ``STAMPS`` on the kind's name.

Each function takes the elements of one kind (in netlist order) and the
``Unknowns`` index, and returns their ``Stamp``: COO triplets of the
textbook MNA matrices in ``G x + C x' = b u`` form (Ho, Ruehli & Brennan
1975). Rows and columns are unknown indices; ground (index -1) entries are
dropped when the triplets are assembled. ``netc.compiler.mna.assemble`` turns the
triplets into sparse matrices once, as ``E = C``, ``A = -G``, ``B = b``.

Sign conventions (DESIGN.md): KCL rows sum the currents *leaving* a node; a
branch current flows from the element's first node through it to its second;
an inductor's row is ``-(v+ - v-) + L di/dt (+ M di'/dt) = 0``, so the
inductance block of ``C`` is symmetric positive definite for |k| < 1.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from netc.netlist import elements as el
from netc.netlist.element_store import column

from .unknowns import Unknowns

__all__ = ["Stamp", "STAMPS", "stamp_all"]


@dataclass
class Stamp:
    """COO triplets for the G (conductance), C (dynamic) and b (input) matrices."""

    G: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list)
    C: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list)
    b: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list)

    def add(self, matrix: str, rows, cols, values) -> None:
        rows, cols = np.asarray(rows, dtype=np.int64), np.asarray(cols, dtype=np.int64)
        values = np.asarray(values, dtype=float)
        if values.shape != rows.shape:  # a scalar for all (np.full: broadcast_to costs ten times more on small stamps)
            values = np.full(rows.shape, values)
        getattr(self, matrix).append((rows, cols, values))

    def conductance(self, matrix: str, a, b, g) -> None:
        """The four entries of a conductance-like branch between nodes a and b."""
        self.add(matrix, a, a, g)
        self.add(matrix, b, b, g)
        self.add(matrix, a, b, -np.asarray(g))
        self.add(matrix, b, a, -np.asarray(g))

    def incidence(self, a, b, branch) -> None:
        """A branch current leaving node a and entering node b (the KCL columns)."""
        self.add("G", a, branch, 1.0)
        self.add("G", b, branch, -1.0)

    def voltage_row(self, branch, a, b, sign=1.0) -> None:
        """``sign * (v(a) - v(b))`` in the branch's own row."""
        self.add("G", branch, a, sign)
        self.add("G", branch, b, -np.asarray(sign))

    def extend(self, other: Stamp) -> None:
        self.G += other.G
        self.C += other.C
        self.b += other.b


def _values(elements: Sequence[el.Element], attribute: str) -> np.ndarray:
    return np.fromiter(column(elements, attribute), dtype=float, count=len(elements))


def resistors(elements: Sequence[el.Resistor], index: Unknowns) -> Stamp:
    """Conductance 1/R between n+ and n-."""
    stamp = Stamp()
    stamp.conductance(
        "G", index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), 1.0 / _values(elements, "resistance")
    )
    return stamp


def capacitors(elements: Sequence[el.Capacitor], index: Unknowns) -> Stamp:
    """Capacitance C between n+ and n- in the dynamic matrix."""
    stamp = Stamp()
    stamp.conductance(
        "C", index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), _values(elements, "capacitance")
    )
    return stamp


def inductors(elements: Sequence[el.Inductor], index: Unknowns) -> Stamp:
    """Branch current i(L); row ``-(v+ - v-) + L di/dt = 0``."""
    stamp = Stamp()
    a, b, k = index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), index.branches(elements)
    stamp.incidence(a, b, k)
    stamp.voltage_row(k, a, b, sign=-1.0)
    stamp.add("C", k, k, _values(elements, "inductance"))
    return stamp


def mutual_inductances(elements: Sequence[el.MutualInductance], index: Unknowns) -> Stamp:
    """M = k sqrt(|L1 L2|) between the two inductor rows, both ways (negative inductances
    keep a real coupling)."""
    stamp = Stamp()
    l1 = [index.circuit.element(e.inductor1) for e in elements]
    l2 = [index.circuit.element(e.inductor2) for e in elements]
    k1, k2 = index.branches(l1), index.branches(l2)
    m = _values(elements, "coupling") * np.sqrt(np.abs(_values(l1, "inductance") * _values(l2, "inductance")))
    stamp.add("C", k1, k2, m)
    stamp.add("C", k2, k1, m)
    return stamp


def voltage_sources(elements: Sequence[el.VoltageSource], index: Unknowns) -> Stamp:
    """Branch current i(V); row ``v+ - v- = u``, or ``v+ - v- - z0 i(V) = u`` for an RF port (behind z0)."""
    stamp = Stamp()
    a, b, k = index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), index.branches(elements)
    stamp.incidence(a, b, k)
    stamp.voltage_row(k, a, b)
    stamp.add("b", k, index.inputs_of(elements), 1.0)
    ports = np.fromiter((e.is_port for e in elements), dtype=bool, count=len(elements))
    if ports.any():
        stamp.add("G", k[ports], k[ports], -np.array([e.z0 for e, port in zip(elements, ports) if port]))
    return stamp


def current_sources(elements: Sequence[el.CurrentSource], index: Unknowns) -> Stamp:
    """u leaves n+ and enters n-: ``b[n+] = -1``, ``b[n-] = +1``."""
    stamp = Stamp()
    a, b, j = index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), index.inputs_of(elements)
    stamp.add("b", a, j, -1.0)
    stamp.add("b", b, j, 1.0)
    return stamp


def vcvs(elements: Sequence[el.VCVS], index: Unknowns) -> Stamp:
    """Branch current i(E); row ``v+ - v- - gain (vc+ - vc-) = 0``."""
    stamp = Stamp()
    k = index.branches(elements)
    stamp.incidence(index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), k)
    stamp.voltage_row(k, index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"))
    stamp.voltage_row(k, index.nodes(elements, "nc_pos"), index.nodes(elements, "nc_neg"), -_values(elements, "gain"))
    return stamp


def vccs(elements: Sequence[el.VCCS], index: Unknowns) -> Stamp:
    """Current gm (vc+ - vc-) leaving n+ and entering n-."""
    stamp = Stamp()
    a, b = index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg")
    c, d = index.nodes(elements, "nc_pos"), index.nodes(elements, "nc_neg")
    gm = _values(elements, "transconductance")
    stamp.add("G", a, c, gm)
    stamp.add("G", a, d, -gm)
    stamp.add("G", b, c, -gm)
    stamp.add("G", b, d, gm)
    return stamp


def cccs(elements: Sequence[el.CCCS], index: Unknowns) -> Stamp:
    """Current gain * i(control) leaving n+ and entering n-."""
    stamp = Stamp()
    control = index.branches([index.circuit.element(e.control) for e in elements])
    gain = _values(elements, "gain")
    stamp.add("G", index.nodes(elements, "n_pos"), control, gain)
    stamp.add("G", index.nodes(elements, "n_neg"), control, -gain)
    return stamp


def ccvs(elements: Sequence[el.CCVS], index: Unknowns) -> Stamp:
    """Branch current i(H); row ``v+ - v- - r i(control) = 0``."""
    stamp = Stamp()
    k = index.branches(elements)
    control = index.branches([index.circuit.element(e.control) for e in elements])
    stamp.incidence(index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"), k)
    stamp.voltage_row(k, index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg"))
    stamp.add("G", k, control, -_values(elements, "transresistance"))
    return stamp


def opamps(elements: Sequence[el.OpAmp], index: Unknowns) -> Stamp:
    """Output current i(E) as an unknown.

    Ideal (nullor): row ``vin+ - vin- = 0`` (the output takes any voltage and
    current). Finite gain A0: row ``vout+ - vout- - A0 (vin+ - vin-) = 0``.
    """
    stamp = Stamp()
    k = index.branches(elements)
    out_pos, out_neg = index.nodes(elements, "n_pos"), index.nodes(elements, "n_neg")
    in_pos, in_neg = index.nodes(elements, "in_pos"), index.nodes(elements, "in_neg")
    stamp.incidence(out_pos, out_neg, k)
    ideal = np.array([e.gain is None for e in elements], dtype=bool)
    gain = np.array([0.0 if e.gain is None else e.gain for e in elements])
    finite = ~ideal
    stamp.voltage_row(k[finite], out_pos[finite], out_neg[finite])
    stamp.voltage_row(k[finite], in_pos[finite], in_neg[finite], -gain[finite])
    stamp.voltage_row(k[ideal], in_pos[ideal], in_neg[ideal])
    return stamp


def transmission_lines(elements: Sequence, index: Unknowns) -> Stamp:
    """Refused: a line's delay e^{-sTD} has no finite (E, A, B) model.

    The analyses that keep the delay exact (op, ac, tran) assemble lines
    through ``netc.compiler.mna.delays``; a state-space model needs each
    delay replaced by a Pade approximant first (``pade=N``).
    """
    from netc.netlist.diagnostics import CircuitError, error

    raise CircuitError(*(error(e.span, f"{e.name}: a transmission line delays by e^(-s TD) (TD = {e.td:g} s), "
                               "which no finite state-space model holds",
                               "give --pade N (pade=N in the API) for Pade [N/N] states in place of each delay; "
                               "netc ac and netc tran keep the delay exact") for e in elements))  # fmt: skip


#: element kind (a name of ``netc.netlist.kinds.KINDS``) -> its stamp function
STAMPS: dict[str, Callable[[Sequence, Unknowns], Stamp]] = {
    "resistor": resistors,
    "capacitor": capacitors,
    "inductor": inductors,
    "mutual": mutual_inductances,
    "vsource": voltage_sources,
    "isource": current_sources,
    "vcvs": vcvs,
    "vccs": vccs,
    "cccs": cccs,
    "ccvs": ccvs,
    "opamp": opamps,
    "tline": transmission_lines,
}


def stamp_all(index: Unknowns, *, stamps: Mapping[str, Callable[[Sequence, Unknowns], Stamp]] = STAMPS) -> Stamp:
    """The stamps of the circuit's elements, grouped by kind and dispatched through ``stamps``."""
    total = Stamp()
    for cls in index.kinds:
        total.extend(stamps[cls.kind](index.of(cls), index))
    return total
