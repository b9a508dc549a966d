"""The differential harness: netc's operating point against ngspice 39's, node by node and vector by vector.

`agree` runs both on one deck and asserts what DESIGN.md promises: node
voltages and branch currents within 1e-6 relative (1e-9 V, 1e-12 A absolute
near zero), device vectors within 1e-5 relative, against ngspice at tight
tolerances (``reltol=1e-9 vntol=1e-12 abstol=1e-15``). Where ngspice cannot
converge that tightly it is run at ``reltol=1e-6`` and the bounds widen
tenfold (ngspice's own answer is no closer then). `random_deck` draws a network of resistors, sources and
devices for hypothesis.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import reject
from hypothesis import strategies as st

import netc

from .reference import TIGHT, NgspiceFailed, operating_point

__all__ = ["agree", "ngspice_vector", "random_deck", "unsolved_by_ngspice", "MODELS"]

_MEDIUM = ".options reltol=1e-6 vntol=1e-9 abstol=1e-13"
#: a device vector's absolute floor by its name's first letter: currents, conductances, voltages, power; else 1e-18
_FLOORS = {"i": 1e-15, "g": 1e-15, "v": 1e-12, "p": 1e-14}


def ngspice_vector(key: str) -> str:
    """netc's device vector key as ngspice's rawfile names it (they are the same, lower case)."""
    return key.lower()


def agree(text: str, *, voltage: float = 1e-6, vector: float = 1e-5) -> dict:
    """Assert that netc's and ngspice's operating points of ``text`` agree; return netc's."""
    ours = netc.operating_point(netc.parse(text))
    vectors = [ngspice_vector(k) for k in ours if k.startswith("@")]
    try:
        theirs, widen, reltol = operating_point(text, vectors, options=TIGHT), 1.0, 1e-9
    except NgspiceFailed:
        theirs, widen, reltol = operating_point(text, vectors, options=_MEDIUM), 10.0, 1e-6
    # ngspice stops where each node voltage moves less than reltol of itself: a device's voltage, the difference
    # of two nodes (an internal drain and source beside RD and RS, -9 V each and equal by symmetry), is settled
    # to twice that of the largest (ngspice's vds -4.6e-12 V where netc's is exactly 0; random profile)
    settled = 2 * reltol * max((abs(v) for k, v in ours.items() if k.startswith("v(")), default=0.0)
    compared = 0
    for key, value in ours.items():
        reference = theirs.get(ngspice_vector(key))
        if reference is None or (key.endswith("[p]") and key[1] == "d" and not math.isfinite(reference)):
            continue  # ngspice 39's power of a diode without RS divides by its zero conductance
        if key.startswith("@"):
            # a device current near zero is settled to the tight run's abstol (1e-15 A), no closer, and a
            # conductance to 1e-15 S (a thousandth of gmin): a MOSFET with drain, source and bulk tied reads
            # id 0 in ngspice and 2.7e-18 A in netc, a JFET gm -1.8e-18 S against 0 (random profile); a device's
            # voltage to ngspice's vntol (1e-12 V: a MOSFET's vgs of -1.8e-15 V against 0, gate and source tied
            # through resistors), and a power to a current's floor at 10 V
            kind = key.split("[")[1][:1]
            floor = _FLOORS.get(kind, 1e-18) + (settled if kind == "v" else 0.0)
            bound = vector * widen * abs(reference) + floor
        elif key.startswith("v("):
            bound = widen * (voltage * abs(reference) + 1e-9)
        else:
            bound = widen * (voltage * abs(reference) + 1e-12)
        if not abs(value - reference) <= bound:
            if unsolved_by_ngspice(text, theirs):
                reject()  # ngspice's answer is not a solution of its own equations: nothing to compare with
            raise AssertionError(f"{key}: netc {value!r}, ngspice {reference!r}\n{text}")
        compared += 1
    assert compared >= sum(1 for k in ours if k.startswith("v(") and "#" not in k), f"too few signals compared\n{text}"
    return ours


def unsolved_by_ngspice(text: str, theirs: dict[str, float] | None = None) -> bool:
    """Whether ngspice's operating point of ``text`` is no solution of ngspice's own equations, by ngspice's
    own evidence, so that a fault of netc's device models cannot pass for one of ngspice's.

    Two faults of ngspice 39 are recognised (the random profile, seeds 1731134184, 2032058267, 3 and
    1331203470):

    - a MOSFET whose ``@m[vds]`` is not the voltage between its drain and source (``limvds`` does not
      count as unconverged: with drain, source and bulk on one node ngspice's vds is 2 V and its
      ``@m0[id]`` 2e-12 A);
    - nodes whose imbalance at ngspice's answer is, each to 1e-6, a bulk junction current ngspice
      reports for a MOSFET there (``@m[ibd]`` at its drain and bulk, ``@m[ibs]`` at its source and
      bulk), a current its node equations left out (an NMOS off with VTO = 5 V, its bulk-drain
      junction 0.5 V forward: v(n2) = 0.7000000029 V as if there were none, ``@m0[ibd]`` 2.5e-6 A).

    The imbalance is the circuit's equations (`netc.compiler.nonlinear.build_system`) at ngspice's
    unknowns, the devices' internal nodes (which ngspice does not write) solved for with its
    terminals held; a node counts as imbalanced beyond 1e-6 of the currents meeting there plus
    1e-12 A, and every such node must be explained. ``theirs`` is ngspice's operating point with the
    MOSFETs' ``vds``, ``ibd`` and ``ibs`` (run here when not given).
    """
    from netc.compiler.nonlinear import build_system

    circuit = netc.parse(text)
    fets = [e for e in circuit.elements if getattr(e, "kind", "") == "mosfet" and "." not in e.name]
    wanted = [f"@{e.name.lower()}[{v}]" for e in fets for v in ("vds", "ibd", "ibs")]
    if not fets:
        return False
    if theirs is None or any(name not in theirs for name in wanted):
        try:
            theirs = operating_point(text, wanted, options=TIGHT)
        except NgspiceFailed:
            return False
    system = build_system(circuit)
    names = [name.lower() for name in system.unknowns]
    inner = np.array(["#" in name for name in names])
    if any(name not in theirs for name, hidden in zip(names, inner) if not hidden):
        return False
    x = np.array([0.0 if hidden else theirs[name] for name, hidden in zip(names, inner)])
    if inner.any():  # the internal nodes where ngspice's terminals put them: Newton on their rows alone
        from netc.solvers.newton import operating_unknowns

        x[inner] = operating_unknowns(system)[inner]
        for _ in range(50):
            residual, data = system.residual_and_jacobian(x)
            jacobian = system.pattern.matrix(data)
            jacobian = jacobian.toarray() if hasattr(jacobian, "toarray") else np.asarray(jacobian)
            step = np.linalg.solve(jacobian[np.ix_(inner, inner)], -residual[inner])
            x[inner] += step
            if np.max(np.abs(step)) <= 1e-15 * (1 + np.max(np.abs(x[inner]))):
                break
    if _stale_vds(circuit, names, x, theirs):
        return True
    found = system.balance(x)
    reported = {}  # node -> the bulk junction currents ngspice reports there
    for fet in fets:
        ibd, ibs = theirs[f"@{fet.name.lower()}[ibd]"], theirs[f"@{fet.name.lower()}[ibs]"]
        for node, currents in ((fet.drain, (ibd,)), (fet.source, (ibs,)), (fet.bulk, (ibd, ibs, ibd + ibs))):
            reported.setdefault(f"v({node.lower()})", []).extend(currents)
    bad = [k for k in np.flatnonzero(~inner) if abs(found.residual[k]) > 1e-6 * found.scale[k] + 1e-12]
    explained = lambda k: any(abs(abs(found.residual[k]) - abs(j)) <= 1e-6 * abs(j) + 1e-15
                              for j in reported.get(names[k], ()))  # fmt: skip
    return bool(bad) and all(explained(k) for k in bad)


def _stale_vds(circuit, names: list[str], x: np.ndarray, theirs: dict[str, float]) -> list[str]:
    """The MOSFETs whose ``@m[vds]`` in ngspice's answer is not the voltage between their drain and source."""
    at = dict(zip(names, x.tolist()))

    def voltage(node: str) -> float:
        return 0.0 if node.lower() in ("0", "gnd") else at[f"v({node.lower()})"]

    stale = []
    for fet in (e for e in circuit.elements if getattr(e, "kind", "") == "mosfet"):
        key = f"@{fet.name.lower()}[vds]"
        if key not in theirs:
            continue
        drain = f"{fet.name}#d" if f"v({fet.name.lower()}#d)" in at else fet.drain
        source = f"{fet.name}#s" if f"v({fet.name.lower()}#s)" in at else fet.source
        across = voltage(drain) - voltage(source)
        if abs(abs(theirs[key]) - abs(across)) > 1e-6 * (1 + abs(across)):
            stale.append(fet.name)
    return stale


#: model cards the random decks draw from: every kind, both polarities, series resistances and capacitances
MODELS = {
    "D": [".model {n} D(IS={is_} RS={rs} N={n_})"],
    "NPN": [".model {n} NPN(IS={is_} BF={bf} VAF={vaf} RB={rb} RC={rs} RE={re} CJE=1p CJC=0.5p)"],
    "PNP": [".model {n} PNP(IS={is_} BF={bf} VAF={vaf} RB={rb} RC={rs} RE={re})"],
    "NMOS": [".model {n} NMOS(LEVEL=1 VTO={vto} KP={kp} LAMBDA={lam} GAMMA={gamma} RD={rs} RS={rs} TOX=10n)"],
    "PMOS": [".model {n} PMOS(LEVEL=1 VTO=-{vto} KP={kp} LAMBDA={lam} GAMMA={gamma} TOX=10n)"],
    "NJF": [".model {n} NJF(VTO=-{vto} BETA={beta} LAMBDA={lam} RD={rs} RS={rs})"],
    "PJF": [".model {n} PJF(VTO={vto} BETA={beta} LAMBDA={lam})"],
}
_LETTER = {"D": "D", "NPN": "Q", "PNP": "Q", "NMOS": "M", "PMOS": "M", "NJF": "J", "PJF": "J"}
_TERMINALS = {"D": 2, "Q": 3, "M": 4, "J": 3}


@st.composite
def random_deck(draw) -> str:
    """A random network: every node has a resistor to ground, some resistors between nodes, one or two
    grounded voltage sources behind resistors, and one to four devices of random kinds on random nodes."""
    count = draw(st.integers(2, 5))
    nodes = [f"n{k}" for k in range(1, count + 1)]
    cards = []
    for k, node in enumerate(nodes):
        cards.append(f"RG{k} {node} 0 {draw(st.sampled_from(['1k', '4.7k', '22k', '100k']))}")
    for k in range(draw(st.integers(0, 3))):
        a, b = draw(st.permutations(nodes))[:2]
        cards.append(f"RX{k} {a} {b} {draw(st.sampled_from(['220', '1k', '10k']))}")
    for k in range(draw(st.integers(1, 2))):
        value = draw(st.sampled_from([-9, -5, -2, -0.7, 0.6, 1.5, 3, 5, 12]))
        cards += [
            f"V{k} s{k} 0 {value}",
            f"RS{k} s{k} {draw(st.sampled_from(nodes))} {draw(st.sampled_from(['100', '1k', '10k']))}",
        ]
    models = {}
    for k in range(draw(st.integers(1, 4))):
        model_type = draw(st.sampled_from(sorted(MODELS)))
        letter = _LETTER[model_type]
        terminals = [draw(st.sampled_from([*nodes, "0"])) for _ in range(_TERMINALS[letter])]
        if len(set(terminals)) == 1:
            terminals[0] = nodes[0] if terminals[0] == "0" else "0"
        name = f"m{model_type.lower()}{len(models)}"
        models[name] = draw(st.sampled_from(MODELS[model_type])).format(
            n=name,
            is_=draw(st.sampled_from(["1e-16", "1e-14", "5e-12"])),
            rs=draw(st.sampled_from(["0", "1", "20"])),
            n_=draw(st.sampled_from(["1", "1.5"])),
            bf=draw(st.sampled_from(["20", "100", "300"])),
            vaf=draw(st.sampled_from(["20", "100"])),
            rb=draw(st.sampled_from(["0", "50", "200"])),
            re=draw(st.sampled_from(["0", "2"])),
            vto=draw(st.sampled_from(["0.5", "1", "2"])),
            kp=draw(st.sampled_from(["20u", "100u", "1m"])),
            lam=draw(st.sampled_from(["0", "0.02"])),
            gamma=draw(st.sampled_from(["0", "0.5"])),
            beta=draw(st.sampled_from(["1e-4", "1e-3"])),
        )
        geometry = " w=10u l=1u" if letter == "M" else ""
        cards.append(f"{letter}{k} {' '.join(terminals)} {name}{geometry}")
    return "random network\n" + "\n".join(cards + list(models.values())) + "\n"
