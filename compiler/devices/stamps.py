"""Each kind's small-signal stamp in the terms ngspice loads it: `Transconductance` terms from the ``.op`` vectors.

A kind's ``Evaluation.small_signal`` is its current Jacobian in the
topology's controls, which for a transistor are not the terms its model
is written in. A JFET's channel is ``gm v_gs + gds v_ds``, while its
controls are v_gs and v_gd: in them its row reads ``(gm + gds, -gds)``, and
the matrix entry at the gate, their sum, loses gm to rounding when gds is
many decades larger (gm of 1e-15 S beside a gds of 2e-3 S, at v_ds near
zero, is then off by 2e-19 S). ngspice loads gm, gds (and gmbs, go, gmu)
themselves (``jfetload.c``, ``mos1load.c``, ``bjtload.c``), so that every
entry is a sum of the terms and nothing cancels that the model does not.
The stamps here are those terms, read from the device vectors (M included;
the same for either polarity, as ngspice's are), which are the quantities
``@j1[gm]``, ``@m1[gds]`` report.
"""

from __future__ import annotations

from collections.abc import Callable

from . import bjt, diode, jfet, mos1
from .evaluation import Branch, Evaluation, Transconductance, jacobian_terms

__all__ = ["TERMS", "small_signal_terms"]


def _diode(evaluation: Evaluation) -> tuple[Transconductance, ...]:
    """The junction's conductance across itself: the Jacobian is already the stamp."""
    return jacobian_terms(diode.TOPOLOGY, evaluation.small_signal)


def _jfet(evaluation: Evaluation) -> tuple[Transconductance, ...]:
    """gm controlled by v(g, #s) and gds across the channel in either mode (``jfetload.c``: both are the
    partials at fixed v_ds and at fixed v_gs, source and drain exchanged or not), and the gate diodes."""
    vectors = evaluation.vectors
    channel, gate_source, gate_drain = jfet.TOPOLOGY.currents
    return (
        Transconductance(channel, gate_source, vectors["gm"]),
        Transconductance(channel, channel, vectors["gds"]),
        Transconductance(gate_source, gate_source, vectors["ggs"]),
        Transconductance(gate_drain, gate_drain, vectors["ggd"]),
    )


def _mos1(evaluation: Evaluation) -> tuple[Transconductance, ...]:
    """gm and gmbs controlled from the source side, or from the drain side where the channel runs reversed
    (ngspice's mode -1, v_ds < 0), gds across the channel, and the bulk diodes (``mos1load.c``).

    Reversed, the current from #d to #s is ``-gm v_gd - gmbs v_bd + gds
    v_ds``; in the controls (v_gs, v_ds, v_bs) its row is ``(-gm, gm + gds +
    gmbs, -gmbs)``, whose sum at #s loses gds beside a large gm.
    """
    vectors = evaluation.vectors
    forward = vectors["vds"] >= 0
    gm, gmbs = vectors["gm"], vectors["gmbs"]
    channel, bulk_drain, bulk_source = mos1.TOPOLOGY.currents
    gate_source, _, _ = mos1.TOPOLOGY.controls
    gate_drain = Branch("gd", "g", "#d")
    return (
        Transconductance(channel, gate_source, gm * forward),
        Transconductance(channel, bulk_source, gmbs * forward),
        Transconductance(channel, gate_drain, -gm * ~forward),
        Transconductance(channel, bulk_drain, -gmbs * ~forward),
        Transconductance(channel, channel, vectors["gds"]),
        Transconductance(bulk_drain, bulk_drain, vectors["gbd"]),
        Transconductance(bulk_source, bulk_source, vectors["gbs"]),
    )


def _bjt(evaluation: Evaluation) -> tuple[Transconductance, ...]:
    """The collector current ``gm v_be + go v_ce - gmu v_bc``, the base current ``gpi v_be + gmu v_bc`` and the base
    resistance's gx (``bjtacld.c``): not the substrate diode's conductance (GMIN at least), which ngspice's
    ``.ac`` leaves out.

    In the controls (v_be, v_bc) the collector's row is ``(gm + go, -(go +
    gmu))``, whose sum at the base loses gm - gmu beside a large go (a
    saturated transistor).
    """
    vectors = evaluation.vectors
    collector, base, base_resistance = bjt.TOPOLOGY.currents[:3]
    be, bc = bjt.TOPOLOGY.controls[:2]
    return (
        Transconductance(collector, be, vectors["gm"]),
        Transconductance(collector, collector, vectors["go"]),
        Transconductance(collector, bc, -vectors["gmu"]),
        Transconductance(base, be, vectors["gpi"]),
        Transconductance(base, bc, vectors["gmu"]),
        Transconductance(base_resistance, base_resistance, vectors["gx"]),
    )


#: element kind (`netc.compiler.nonlinear.groups.DEVICE_MODULES`' keys) -> its stamp
TERMS: dict[str, Callable[[Evaluation], tuple[Transconductance, ...]]] = {
    "diode": _diode,
    "bjt": _bjt,
    "mosfet": _mos1,
    "jfet": _jfet,
}


def small_signal_terms(kind: str, evaluation: Evaluation) -> tuple[Transconductance, ...]:
    """The small-signal stamp of the instances of element kind ``kind`` in ``evaluation``, in ngspice's terms.

    Their node matrix (`~netc.compiler.devices.evaluation.node_matrix`
    of ``evaluation.small_signal``) is the same to rounding; the terms make
    each entry as ngspice does.
    """
    return TERMS[kind](evaluation)
