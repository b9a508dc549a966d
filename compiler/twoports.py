"""Two-port parameters (z, y, h, g, abcd, s) of a circuit, each entry one exact SISO function from the MNA.

Port k is a pair of nodes (a_k, b_k): its voltage is V_k = v(a_k) - v(b_k)
and its current I_k flows into the circuit at a_k and out at b_k (DESIGN.md).

    z:    [V1, V2] = Z [I1, I2]          y: [I1, I2] = Y [V1, V2]
    h:    [V1, I2] = H [I1, V2]          g: [I1, V2] = G [V1, I2]
    abcd: [V1, I1] = T [V2, -I2]
    s:    b = S a,  a_k = (V_k + z0 I_k) / (2 sqrt z0),  b_k = (V_k - z0 I_k) / (2 sqrt z0)

An independent source connected straight across a port (its two nodes) is
the port's own excitation and is removed (``removed``); every other
independent source of the circuit is zeroed (V short, I open). For z,
y, h and g each port gets a test source of its independent variable's kind
(a current source for an I, a voltage source for a V) and entry (i, j) is
the transfer function from test source j to the dependent variable of port
i with the other test source zeroed: an open port for a current, a short for
a voltage, which is the parameter's definition. For abcd, port 2 gets a
voltage source V2 and port 1 a nullor's output (any V1, any I1) that holds
-I2 at a second input's value, so V1 and I1 follow from (V2, -I2) directly,
entry by entry. For s, each port is driven through z0 (an RF port) and
terminated by z0 when not driven: S_ij = 2 V_i / E_j - delta_ij, one
combination of the model's rows. No matrix of functions is ever inverted.

A set does not exist when the circuit with its test sources has no unique
solution: y of an ideal transformer (two voltage sources fix V1/V2 twice),
z of a series element (two current sources leave a cutset of current
sources), abcd of a two-port whose ports do not interact.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from netc.compiler.lti.transfer import TransferFunction
from netc.netlist import elements as el
from netc.netlist.circuit import Circuit
from netc.netlist.diagnostics import CircuitError

from .compilation import compile_circuit
from .functions import _circuit, _node, combined_function, probe_name, transfer_functions, voltage, zeroed
from .passivity import Passivity, frequency_passivity, structural_passivity

__all__ = ["PARAMETERS", "TwoPort", "two_port"]

#: the parameter sets, and the (port 1, port 2) independent variables of each immittance set
PARAMETERS = ("z", "y", "h", "g", "abcd", "s")
_INDEPENDENT = {"z": ("I", "I"), "y": ("V", "V"), "h": ("I", "V"), "g": ("V", "I")}
_MEANING = {
    "z": "[V1, V2] = Z [I1, I2]",
    "y": "[I1, I2] = Y [V1, V2]",
    "h": "[V1, I2] = H [I1, V2]",
    "g": "[I1, V2] = G [V1, I2]",
    "abcd": "[V1, I1] = T [V2, -I2]",
    "s": "b = S a",
}


@dataclass(frozen=True)
class TwoPort:
    """A two-port's parameters: ``matrix[i][j]`` is the entry (i+1, j+1), a ``TransferFunction``.

    Attributes
    ----------
    params : ``"z"``, ``"y"``, ``"h"``, ``"g"``, ``"abcd"`` or ``"s"``
    port1, port2 : the (first, second) node of each port
    matrix : 2 x 2 tuple of functions; each is named ``z11``... (``symbol``),
        its ``input`` the excitation and its ``output`` the response
    z0 : the reference resistance of s [ohm] (None for the other sets)
    reciprocal : whether the two-port is reciprocal (z12 = z21, y12 = y21,
        h12 = -h21, g12 = -g21, AD - BC = 1, s12 = s21), as rational functions
    passivity : whether it is passive, and how that was decided
    removed : the sources across a port, taken out as that port's own excitation
    """

    params: str
    port1: tuple[str, str]
    port2: tuple[str, str]
    matrix: tuple[tuple[TransferFunction, TransferFunction], tuple[TransferFunction, TransferFunction]]
    z0: float | None
    reciprocal: bool
    passivity: Passivity
    removed: tuple[str, ...] = ()

    @property
    def meaning(self) -> str:
        """The relation the matrix stands in, e.g. ``[V1, V2] = Z [I1, I2]``."""
        return _MEANING[self.params]

    def __getitem__(self, index: tuple[int, int]) -> TransferFunction:
        """``twoport[0, 1]`` is the entry in row 1, column 2 (z12)."""
        i, j = index
        return self.matrix[i][j]

    def to_json(self) -> dict:
        """``{"params", "matrix": [[F, F], [F, F]], ...}`` with F an impedance's JSON plus its ``"name"``."""
        rows = [[_entry_json(f) for f in row] for row in self.matrix]
        data = {"params": self.params, "matrix": rows, "port1": list(self.port1), "port2": list(self.port2)}
        data.update(meaning=self.meaning, reciprocal=self.reciprocal, **self.passivity.to_json())
        data["removed"] = list(self.removed)
        if self.z0 is not None:
            data["z0"] = self.z0
        return data


def _entry_json(f: TransferFunction) -> dict:
    data = f.to_json()
    return {"name": f.symbol, "from": f.input, "to": f.output,
            **{k: data[k] for k in ("num", "den", "zeros", "poles", "gain")}}  # fmt: skip


def _named(f: TransferFunction, name: str, excitation: str, response: str, sign: float = 1.0) -> TransferFunction:
    return TransferFunction(f.zeros, f.poles, sign * f.gain, input=excitation, output=response, symbol=name,
                            modes=f.modes)  # fmt: skip


def _solved(params: str, what: str, compute):
    """``compute()``, with the circuit's refusal turned into "the parameters do not exist", saying why."""
    try:
        return compute()
    except CircuitError as exc:
        reason = exc.errors[0].message if exc.errors else str(exc)
        raise CircuitError.at(
            None,
            f"the {params} parameters of this two-port do not exist: with {what} the circuit has no unique "
            f"solution ({reason})",
            "ask for another set (--params z, y, h, g, abcd or s)",
        ) from None


def _immittance(circuit: Circuit, params: str, ports) -> list[list[TransferFunction]]:
    """z, y, h or g: a test source of each independent variable's kind, one function per entry."""
    probes, names, signals, responses, excitations, signs = [], [], [], [], [], []
    for k, ((a, b), kind) in enumerate(zip(ports, _INDEPENDENT[params]), start=1):
        name = probe_name(circuit, f"{kind}port{k}", names)
        names.append(name)
        if kind == "I":
            probes.append(el.CurrentSource(name, b, a, ac_magnitude=1.0))  # into the circuit at a
            signals.append(voltage(a, b))
            signs.append(1.0)
            excitations.append(f"I{k}")
            responses.append(f"V{k}")
        else:
            probes.append(el.VoltageSource(name, a, b, ac_magnitude=1.0))
            signals.append(f"i({name})")  # i(V) runs from a through the source: -I_k
            signs.append(-1.0)
            excitations.append(f"V{k}")
            responses.append(f"I{k}")
    what = " and ".join(
        f"{'a current source' if kind == 'I' else 'a voltage source'} at port {k}"
        for k, kind in enumerate(_INDEPENDENT[params], start=1)
    )
    functions = _solved(params, what, lambda: transfer_functions(zeroed(circuit, *probes), names, signals))
    return [
        [
            _named(
                functions.get(names[j], signals[i]), f"{params}{i + 1}{j + 1}", excitations[j], responses[i], signs[i]
            )  # fmt: skip
            for j in range(2)
        ]
        for i in range(2)
    ]


def _chain(circuit: Circuit, ports) -> list[list[TransferFunction]]:
    """abcd: V2 imposed by a source, -I2 held by a nullor whose output feeds port 1 through an ammeter."""
    (a1, b1), (a2, b2) = ports
    taken: list[str] = []

    def fresh(base: str) -> str:
        taken.append(probe_name(circuit, base, taken))
        return taken[-1]

    def node(base: str) -> str:
        name, known = base, {n.lower() for n in circuit.nodes}
        while name.lower() in known:
            name += "_"
        return name

    sense, hold, feed = node("abcd#sense"), node("abcd#hold"), node("abcd#feed")
    v2, meter, copy, target, nullor = (fresh(n) for n in ("Vport2", "Vport1", "Hsense", "Vhold", "Enullor"))
    probes = (
        el.VoltageSource(v2, a2, b2, ac_magnitude=1.0),  # V2
        el.CCVS(copy, sense, "0", v2, 1.0),  # v(sense) = i(v2) = -I2
        el.VoltageSource(target, hold, "0", ac_magnitude=1.0),  # the value -I2 is held at
        el.OpAmp(nullor, feed, b1, sense, hold),  # v(sense) = v(hold); any voltage and current at port 1
        el.VoltageSource(meter, feed, a1),  # 0 V: i(meter) = I1
    )
    probed = zeroed(circuit, *probes)
    probed = dataclasses.replace(probed, nodes=probed.nodes + (sense, hold, feed))
    signals = [voltage(a1, b1), f"i({meter})"]
    functions = _solved(
        "abcd", "V2 and -I2 both imposed at port 2", lambda: transfer_functions(probed, [v2, target], signals)
    )
    excitations, responses = ("V2", "-I2"), ("V1", "I1")
    letters = (("A", "B"), ("C", "D"))
    return [
        [
            _named(functions.get((v2, target)[j], signals[i]), letters[i][j], excitations[j], responses[i])
            for j in range(2)
        ]
        for i in range(2)
    ]


def _scattering(circuit: Circuit, ports, z0: float) -> list[list[TransferFunction]]:
    """s: each port an RF port of reference z0 (driven, or terminated when its source is zeroed)."""
    names: list[str] = []
    for k in (1, 2):
        names.append(probe_name(circuit, f"Vport{k}", names))
    probes = [
        el.VoltageSource(name, a, b, ac_magnitude=1.0, port=float(k), z0=z0)
        for k, (name, (a, b)) in enumerate(zip(names, ports), start=1)
    ]
    held = compile_circuit(zeroed(circuit, *probes), [voltage(a, b) for a, b in ports])

    def entry(i: int, j: int) -> TransferFunction:
        u = np.zeros(len(held.inputs))
        u[held.pick("input", names[j])] = 1.0
        y = np.zeros(2)
        y[i] = 2.0  # b_i / a_j = 2 V_i / E_j - delta_ij: port j's source E_j = 2 sqrt(z0) a_j
        f = combined_function(held, u, y, offset=-1.0 if i == j else 0.0)
        return _named(f, f"s{i + 1}{j + 1}", f"a{j + 1}", f"b{i + 1}")

    return _solved("s", f"both ports terminated by z0 = {z0:g} ohm",
                   lambda: [[entry(i, j) for j in range(2)] for i in range(2)])  # fmt: skip


def _reciprocal(params: str, m) -> bool:
    """Whether the entries satisfy the reciprocity relation of ``params``, compared as rational functions.

    Two rational functions of degree at most n agree everywhere when they
    agree at more than 2n points; they are compared at that many points.
    """
    functions = [f for row in m for f in row]
    degree = sum(f.poles.size + f.zeros.size for f in functions) + 1
    roots = np.concatenate([np.concatenate([f.poles, f.zeros]) for f in functions])
    scale = max(np.abs(roots).max(initial=0.0), 1.0)
    points = scale * np.exp(np.linspace(-3.0, 3.0, 2 * degree + 1)) * np.exp(1j * 1.1)
    value = lambda f: f(points)  # noqa: E731
    if params == "abcd":
        left, right = value(m[0][0]) * value(m[1][1]) - value(m[0][1]) * value(m[1][0]), np.ones(points.size)
    else:
        sign = -1.0 if params in ("h", "g") else 1.0
        left, right = value(m[0][1]), sign * value(m[1][0])
    size = np.maximum(np.abs(left), np.abs(right))
    return bool(np.all(np.abs(left - right) <= 1e-7 * size + 1e-300))


def two_port(
    subject, port1: tuple[str, str], port2: tuple[str, str], params: str = "z", *, z0: float = 50.0
) -> TwoPort:
    """The ``params`` parameters of the two-port between ``port1`` and ``port2`` (see the module docstring).

    Parameters
    ----------
    subject : a circuit (or its compilation)
    port1, port2 : (first node, second node) of each port; the port current enters at the first
    params : one of ``PARAMETERS``
    z0 : the reference resistance of s [ohm], real and positive

    Raises
    ------
    CircuitError
        When the set does not exist (it says why), a node is missing, a port is
        one node, or the two ports are the same.

    Examples
    --------
    A T network, R1 = 1 and R2 = 2 in the arms and R3 = 3 to ground: z11 = R1 + R3, z12 = z21 = R3.

    >>> import netc
    >>> ckt = netc.parse("tee\\nR1 1 2 1\\nR2 2 3 2\\nR3 2 0 3\\n")
    >>> z = two_port(ckt, ("1", "0"), ("3", "0"))
    >>> [[round(f.gain, 12) for f in row] for row in z.matrix], z.reciprocal, z.passivity.passive
    ([[4.0, 3.0], [3.0, 5.0]], True, True)
    """
    params = params.lower()
    if params not in PARAMETERS:
        raise CircuitError.at(None, f"unknown two-port parameters {params!r}", f"choose from {', '.join(PARAMETERS)}")
    if not z0 > 0 or not np.isfinite(z0):
        raise CircuitError.at(None, f"the reference resistance z0 must be positive, not {z0:g}")
    circuit = _circuit(subject)
    ports = tuple(tuple(_node(circuit, n) for n in port) for port in (port1, port2))
    for k, (a, b) in enumerate(ports, start=1):
        if a == b:
            raise CircuitError.at(None, f"port {k} ({a}, {b}) is one node: give two different nodes")
    if {frozenset(ports[0])} == {frozenset(ports[1])}:
        raise CircuitError.at(None, "the two ports are the same pair of nodes", "give port 2 other nodes")
    circuit, removed = _without_port_sources(circuit, ports)
    if params in _INDEPENDENT:
        matrix = _immittance(circuit, params, ports)
    elif params == "abcd":
        matrix = _chain(circuit, ports)
    else:
        matrix = _scattering(circuit, ports, z0)
    matrix = tuple(tuple(row) for row in matrix)
    verdict = structural_passivity(circuit) or _frequency_passivity(circuit, params, ports, matrix)
    return TwoPort(params, ports[0], ports[1], matrix, z0 if params == "s" else None, _reciprocal(params, matrix),
                   verdict, removed)  # fmt: skip


def _without_port_sources(circuit: Circuit, ports) -> tuple[Circuit, tuple[str, ...]]:
    """The circuit without the independent sources straight across a port, and their names."""
    across = {frozenset(port) for port in ports}
    removed = tuple(
        e.name
        for e in circuit.elements
        if isinstance(e, (el.VoltageSource, el.CurrentSource)) and frozenset(e.nodes) in across
    )
    if not removed:
        return circuit, ()
    kept = tuple(e for e in circuit.elements if e.name not in removed)
    return dataclasses.replace(circuit, elements=kept), removed


def _frequency_passivity(circuit: Circuit, params: str, ports, matrix) -> Passivity:
    """The frequency test on this set, or (for abcd, which is no immittance) on the first of z, y, h, g that exists."""
    if params != "abcd":
        return frequency_passivity(matrix, params)
    for other in ("z", "y", "h", "g"):
        try:
            return frequency_passivity(_immittance(circuit, other, ports), other)
        except CircuitError:
            continue
    return Passivity(None, "none", "no immittance set (z, y, h, g) of this two-port exists to test")
