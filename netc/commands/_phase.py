"""``netc tran --phase X,Y [--ic STATE]...``: trajectories in a phase plane, one per initial state.

Each ``--ic "v(x)=1 v(y)=0"`` is one initial state: it replaces the deck's
``.ic`` lines for that run (with ngspice's meaning: under ``uic`` the
state itself, otherwise the nodes held while the operating point is solved,
then released). Without ``--ic`` the deck's own ``.ic`` lines give the one
trajectory. The equilibrium marked is the DC operating point, the point
``--linearized`` expands at.
"""

from __future__ import annotations

import dataclasses
import re

from netc.console import UsageError

__all__ = ["read_pair", "read_state", "with_state", "phase_portrait"]

_ASSIGNMENT = re.compile(r"\s*v\(\s*([^()\s,=]+)\s*\)\s*=\s*([^\s,]+)\s*,?", re.IGNORECASE)


def read_pair(text: str) -> tuple[str, str]:
    """``"v(x),v(y)"`` as two signals, split at the comma outside parentheses (``v(a,b),v(c)`` is two)."""
    depth, cut = 0, None
    for k, char in enumerate(text):
        depth += {"(": 1, ")": -1}.get(char, 0)
        if char == "," and depth == 0:
            if cut is not None:
                cut = -1
                break
            cut = k
    if cut is None or cut < 0 or not text[:cut].strip() or not text[cut + 1 :].strip():
        raise UsageError(f"--phase {text!r}: give two signals separated by a comma, e.g. --phase 'v(x),v(y)'")
    return text[:cut].strip(), text[cut + 1 :].strip()


def read_state(text: str) -> dict[str, float]:
    """``"v(x)=1 v(y)=-0.5"`` (spaces or commas between) as node -> voltage [V]; SPICE suffixes allowed."""
    from netc.netlist.values import read_number

    state, rest = {}, text.strip()
    while rest:
        match = _ASSIGNMENT.match(rest)
        number = read_number(match.group(2)) if match else None
        if match is None or number is None:
            raise UsageError(f"--ic {text!r}: give node voltages as v(NODE)=VALUE, e.g. --ic 'v(x)=1 v(y)=0'")
        state[match.group(1)] = number.value
        rest = rest[match.end() :].strip()
    if not state:
        raise UsageError("--ic '': give node voltages as v(NODE)=VALUE, e.g. --ic 'v(x)=1 v(y)=0'")
    return state


def with_state(circuit, state: dict[str, float]):
    """``circuit`` with its ``.ic`` lines replaced by ``state``; UsageError for a node it does not have."""
    from netc.netlist.circuit import InitialCondition

    nodes = {node.lower(): node for node in circuit.nodes}
    for node in state:
        if node.lower() not in nodes:
            known = ", ".join(circuit.nodes[:8])
            raise UsageError(f"--ic v({node}): the circuit has no node {node!r} (its nodes: {known})")
    initial = tuple(InitialCondition(nodes[node.lower()], volts) for node, volts in state.items())
    return dataclasses.replace(circuit, initial_conditions=initial)


def phase_portrait(circuit, pair: tuple[str, str], states: list[dict[str, float]], *, linearized: bool,
                   **grid) -> dict:  # fmt: skip
    """The trajectories of ``pair`` from each initial state, and the equilibrium, as the JSON's ``"phase"`` object.

    ``grid`` holds `netc.transient`'s tstep, tstop and uic; an empty
    ``states`` means the deck's own ``.ic`` lines.
    """
    import netc
    from netc.solvers.ntran.linearized import operating_outputs

    if not circuit.nonlinear:
        raise UsageError("--phase draws the trajectories of a non-linear circuit: this one has no devices or B sources")
    starts = [(state, with_state(circuit, state)) for state in states] or [
        ({ic.node: ic.voltage for ic in circuit.initial_conditions}, circuit)
    ]
    trajectories = []
    for state, started in starts:
        found = netc.transient(started, outputs=list(pair), linearized=linearized, **grid)
        time, responses = found[0], found[1]
        trajectory = {"ic": dict(state), "time": [float(t) for t in time],
                      "outputs": {s: responses[s].tolist() for s in responses}}  # fmt: skip
        if linearized:
            trajectory["linearized"] = {s: found[2][s].tolist() for s in found[2]}
        trajectories.append(trajectory)
    signals = list(trajectories[0]["outputs"])
    equilibrium = operating_outputs(netc.linearize(circuit), signals)
    return {"x": signals[0], "y": signals[1], "equilibrium": equilibrium, "trajectories": trajectories}
