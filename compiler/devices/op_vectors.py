"""Every ``.op`` device vector ngspice 39 gives, for the instances of one kind at an operating point.

A kind's kernel writes the vectors a Newton iteration or the small-signal
model reads (``Evaluation.vectors``, listed in each kind's docstring). The
rest only the operating point's report needs; they are derived here, once,
from the final evaluation (its currents, charges and conductances), the
instances' parameters and the voltages of their nodes, so an iteration
costs what it did. `op_vectors` gives both together, each of shape (N,),
with ngspice's names, meaning and signs (n-type terms where ngspice's are).

Left out, for every kind: the card's own parameters that ngspice echoes
(``area``, ``m``, ``w``, ``l``, ``temp``, ``off``, ``ic``...), the node
numbers, the sensitivities, and the currents of the charges (``cqbe``,
``cqgs``, ``capcur``...), which are a transient's: at an operating point
they are 0, and ngspice 39 prints instead what its small-signal load left
in their places (a BJT's ``cqbe`` is ``cpi``, a diode's ``capcur`` is ``cd``).
Each kind's function below names what else it leaves out and why.
"""

from __future__ import annotations

import numpy as np

from . import bjt, diode, jfet, mos1
from .evaluation import Evaluation

__all__ = ["op_vectors"]


def op_vectors(kind: str, parameters, evaluation: Evaluation, controls: np.ndarray, nodes: np.ndarray) -> dict:
    """Vector name -> (N,) values of the instances of ``kind`` (``"diode"``, ``"bjt"``, ``"mosfet"``, ``"jfet"``).

    ``evaluation`` is the kind's ``evaluate`` at the control voltages
    ``controls`` (N, K), and ``nodes`` (N, R) the voltage of each node role of
    the kind's ``TOPOLOGY.nodes`` (internal nodes included, ground at 0).
    The kernel's vectors come first, in their order.
    """
    at = lambda module, role: nodes[:, module.TOPOLOGY.nodes.index(role)]
    return _KINDS[kind](parameters, evaluation, controls, at)


def _diode(d: diode.Diodes, evaluation: Evaluation, controls: np.ndarray, at) -> dict:
    """``id``, ``gd``, ``cd``; ``vd``, the junction's voltage (RS's drop excluded); ``charge``, the depletion charge
    plus TT times ``id``; ``p``, ngspice's power: ``id vd`` plus RS's ``id^2 RS``.

    Without RS ngspice 39 divides by its zero conductance and prints an
    infinite ``p``; netc gives the power, ``id vd``.
    """
    current, vd, g = evaluation.vectors["id"], controls[:, 0], d.series_conductance
    resistive = np.divide(current * current, g, out=np.zeros(len(vd)), where=g != 0)
    return {**evaluation.vectors, "vd": vd, "charge": evaluation.charge[:, 0], "p": current * vd + resistive}


def _bjt(q: bjt.Bjts, evaluation: Evaluation, controls: np.ndarray, at) -> dict:
    """The kernel's vectors; ``gdsub``, the substrate diode's conductance (GMIN included); ``p``, ngspice's power:
    ``|cc (v(c) - v(e))| + |cb (v(b) - v(e))| + |cdsub vsub|`` at the terminals' voltages, M included.

    Left out: ``is``, which at an operating point ngspice 39 computes as the
    substrate capacitance (left in its current's place, see the module
    docstring) plus the substrate diode's current, not a current; ``geqcb``,
    ``gcsub``, ``geqbx``, the transient's companion conductances of the
    charges (0 at an operating point); ``ft``.
    """
    lateral = q.lateral
    current, conductance = evaluation.current, evaluation.conductance
    sub = np.where(lateral, bjt.BS, bjt.CS)  # the substrate junction's control; its current's row is sub - 1
    rows = np.arange(len(lateral))
    emitter = at(bjt, "e")
    power = np.abs(current[:, 0] * (at(bjt, "c") - emitter)) + np.abs(current[:, 1] * (at(bjt, "b") - emitter))
    power += np.abs(current[rows, sub - 1] * controls[rows, sub])
    return {**evaluation.vectors, "gdsub": conductance[rows, sub - 1, sub], "p": power}


def _mosfet(d: mos1.Mos1s, evaluation: Evaluation, controls: np.ndarray, at) -> dict:
    """The kernel's vectors; ``ig`` (0 at DC); ``vbd``; the charges ``qgs``, ``qgd``, ``qgb`` (Meyer's: the
    capacitance, overlap included, times its voltage), ``qbd``, ``qbs``; the instance's ``rd``, ``rs`` (0 without
    the internal node), ``drainconductance``, ``sourceconductance``, zero-bias junction capacitances ``cbd0``,
    ``cbdsw0``, ``cbs0``, ``cbssw0`` (M included), ``drainvcrit``, ``sourcevcrit``; and ``p``, ngspice's power:
    ``id v(d) + ib v(b) + is v(s)``, n-type currents at the terminals' voltages (so a PMOS's is negative)."""
    t = d.polarity
    vectors, charge = evaluation.vectors, evaluation.charge
    resistance = lambda g: np.divide(1.0, g, out=np.zeros(len(t)), where=g != 0)
    conductances = (np.broadcast_to(g, t.shape).astype(float) for g in (d.drain_conductance, d.source_conductance))
    drain, source = conductances
    return {
        **vectors,
        "ig": np.zeros(len(t)),
        "vbd": vectors["vbs"] - vectors["vds"],
        **{name: t * charge[:, k] for k, name in enumerate(("qgs", "qgd", "qgb", "qbd", "qbs"))},
        "rd": resistance(drain),
        "rs": resistance(source),
        "drainconductance": drain,
        "sourceconductance": source,
        "cbd0": d.drain_junction[0],
        "cbdsw0": d.drain_junction[1],
        "cbs0": d.source_junction[0],
        "cbssw0": d.source_junction[1],
        "drainvcrit": d.drain_vcrit,
        "sourcevcrit": d.source_vcrit,
        "p": vectors["id"] * at(mos1, "d") + vectors["ib"] * at(mos1, "b") + vectors["is"] * at(mos1, "s"),
    }


def _jfet(j: jfet.Jfets, evaluation: Evaluation, controls: np.ndarray, at) -> dict:
    """The kernel's vectors; ``is`` = -(``id`` + ``ig``); ``p``, ngspice's power: ``id v(d) + ig v(g) + is v(s)``,
    n-type currents at the terminals' voltages.

    Left out: ``qgs`` and ``qgd``, where at an operating point ngspice 39
    leaves the gate capacitances, not the charges (ngspice 39's JFET has no
    ``cgs`` or ``cgd`` vector: its capacitances are only there).
    """
    vectors = evaluation.vectors
    source = -(vectors["id"] + vectors["ig"])
    power = vectors["id"] * at(jfet, "d") + vectors["ig"] * at(jfet, "g") + source * at(jfet, "s")
    return {**vectors, "is": source, "p": power}


_KINDS = {"diode": _diode, "bjt": _bjt, "mosfet": _mosfet, "jfet": _jfet}
