"""Small-signal models of non-linear circuits against ngspice 39: its ``.ac`` at every frequency, its ``.pz`` poles.

Each deck of `tests.linearized.decks` and each random network is run by
ngspice's ``ac`` (tight tolerances, so its operating point is the exact one)
and by netc twice: ``netc.ac`` and the compiled model's
``C (jwI - A)^-1 B + D``. DESIGN.md asks for 1e-5; the bound asserted is
1e-7 of the response's scale (measured: 1e-8 at worst, ngspice's own
operating point at reltol=1e-9; see `harness.compare_ac`). ngspice's ``pz``
misses the lone pole of a stage with only a diffusion capacitance (the
"transit time only" deck), and its poles of B sources are not those of its
own ``.ac`` (-4000 where the conductance of ``1m tanh(3 v(4))`` at the
operating point gives -3800, which netc's model and ngspice's ``.ac`` agree
on), so those decks are left out of the pole check.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, reject, settings
from hypothesis import strategies as st

import netc
from netc.compiler.devices.temperature import thermal_voltage
from tests.nonlinear.harness import random_deck, unsolved_by_ngspice
from tests.support import ngspice

from .decks import DECKS
from .harness import compare_ac, ngspice_poles

pytestmark = [pytest.mark.ngspice, pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")]

FREQS = np.logspace(0, 10, 31)
BOUND = 1e-7


@pytest.mark.parametrize("name", sorted(DECKS))
def test_the_small_signal_response_is_ngspices(name):
    text, outputs = DECKS[name]
    errors = compare_ac(f"* {name}\n{text}", outputs, FREQS)
    assert errors["ac"] <= BOUND and errors["model"] <= BOUND, errors


@pytest.mark.parametrize(
    ("name", "source", "output"),
    [
        ("diode with CJO and TT", ("1", "0"), ("2", "0")),
        ("common emitter with its capacitances", ("in", "0"), ("out", "0")),
        ("pnp common emitter", ("in", "0"), ("c", "0")),
        ("differential pair with a mirror tail", ("inp", "0"), ("c2", "0")),
        ("common source with Meyer capacitances", ("in", "0"), ("d", "0")),
        ("two-stage op-amp from transistors, open loop", ("inp", "0"), ("out", "0")),
        ("JFET source follower", ("in", "0"), ("s", "0")),
        ("p-channel JFET amplifier", ("in", "0"), ("d", "0")),
        ("non-linear E and G", ("1", "0"), ("4", "0")),
    ],
)
def test_the_models_poles_are_ngspices_pz(name, source, output):
    text = f"* {name}\n{DECKS[name][0]}"
    theirs = ngspice_poles(text, source, output)
    model = netc.compile(netc.parse(text), outputs=[f"v({output[0]})"])
    ours = np.linalg.eigvals(np.asarray(model.A))
    assert len(theirs) == len(ours) > 0
    for pole in theirs:  # ngspice's pz iterates each root to some 1e-6 (measured: 1.5e-6 at worst, the Meyer stage)
        assert np.min(np.abs(ours - pole)) <= 1e-5 * abs(pole), (pole, ours)


@st.composite
def driven_deck(draw):
    """A random network of `tests.nonlinear.harness.random_deck`, its first source driven (AC 1) and a
    capacitor on some of its nodes."""
    deck = draw(random_deck())
    lines = deck.splitlines()
    lines = [line + " AC 1" if line.startswith("V0 ") else line for line in lines]
    nodes = sorted({word for line in lines if line.startswith("RG") for word in line.split()[1:2]})
    caps = [f"CX{k} {node} 0 {draw(st.sampled_from(['1p', '100p', '10n']))}"
            for k, node in enumerate(nodes) if draw(st.booleans())]  # fmt: skip
    return "\n".join(lines[:1] + caps + lines[1:]) + "\n", [f"v({node})" for node in nodes]


#: the random profile's example: a 6 fF node (the Meyer capacitances of a MOSFET whose gate is ground) beside a
#: 10 nF one; the model is exact, and `harness.model_response` must not lose v(n2) (1e-5 of v(n1)) in its solve
WIDE_SCALES = (
    "random network\nCX1 n2 0 10n\nRG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 0.6 AC 1\nRS0 s0 n1 100\nV1 s1 0 -9\n"
    "RS1 s1 n1 1k\nM0 n1 0 n1 n2 mnmos0 w=10u l=1u\nD1 0 n1 md1\nD2 0 n1 md2\n"
    ".model mnmos0 NMOS(LEVEL=1 VTO=0.5 KP=20u LAMBDA=0 GAMMA=0 RD=0 RS=0 TOX=10n)\n"
    ".model md1 D(IS=1e-16 RS=0 N=1)\n.model md2 D(IS=1e-16 RS=0 N=1)\n"
)


#: the random profile's seed 3231541948: drain and source on one node through RD and RS, v_ds some 1e-12 V, so
#: the channel's gm (1e-15 S) sits beside its gds (2e-3 S) and v(n2) hears the gate only through gm and the 1e-12 S
#: of gmin; stamped as (gm + gds) v_gs - gds v_gd, gm lost 1.7e-19 S and v(n2) 1.7e-7
TIED_CHANNEL = (
    "random network\nRG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 -9 AC 1\nRS0 s0 n1 10k\nJ0 n2 n1 n2 mnjf0\n"
    ".model mnjf0 NJF(VTO=-2 BETA=1e-3 LAMBDA=0 RD=1 RS=1)\n"
)


#: the random profile's seed 1552254493: a JFET's gate held at 1e-9 of its drain by gmin beside 1 kohm; the
#: gate's column has gm (1.000000005e-3) just above its own 1.0000000024e-3, so the eliminated block's inverse
#: read v(n1) through the drain's equation, 4.5e-7 off, until the elimination was refined
GATE_BY_GMIN = (
    "random network\nRG0 n1 0 1k\nRG1 n2 0 1k\nRG2 n3 0 1k\nV0 s0 0 3 AC 1\nRS0 s0 n2 100\n"
    "J0 n2 n1 0 mnjf0\n.model mnjf0 NJF(VTO=-0.5 BETA=1e-3 LAMBDA=0 RD=0 RS=0)\n"
)


#: the random profiles' seeds 682809834 and 3108253410: a collector (n4) the reverse-biased junctions hold 1e-9
#: below the emitter's node (the model's v(n4) is 3e-7 of its peak from its own 40-digit solve), and a MOSFET
#: whose drain, gate and source are one node 3e-6 below its bulk's; judged at `harness.FAINT` of the largest
FAINT_COLLECTOR = (
    "random network\nCX0 n1 0 100p\nCX3 n4 0 10n\nRG0 n1 0 1k\nRG1 n2 0 1k\nRG2 n3 0 1k\nRG3 n4 0 1k\n"
    "RG4 n5 0 1k\nV0 s0 0 0.6 AC 1\nRS0 s0 n1 100\nD0 0 n1 md0\nD1 n4 n1 md1\nQ2 n4 0 n1 mnpn2\n"
    ".model md0 D(IS=1e-16 RS=0 N=1)\n.model md1 D(IS=1e-16 RS=0 N=1)\n"
    ".model mnpn2 NPN(IS=1e-16 BF=20 VAF=20 RB=50 RC=1 RE=0 CJE=1p CJC=0.5p)\n"
)

FAINT_CHANNEL = (
    "random network\nCX0 n1 0 10n\nRG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 -9 AC 1\nRS0 s0 n2 100\n"
    "M0 n1 n1 n1 n2 mnmos0 w=10u l=1u\nD1 0 n2 md1\nD2 0 n1 md2\nD3 0 n1 md3\n"
    ".model mnmos0 NMOS(LEVEL=1 VTO=0.5 KP=20u LAMBDA=0 GAMMA=0 RD=0 RS=0 TOX=10n)\n"
    ".model md1 D(IS=1e-16 RS=0 N=1)\n.model md2 D(IS=1e-16 RS=0 N=1)\n.model md3 D(IS=1e-16 RS=0 N=1)\n"
)


@settings(suppress_health_check=[HealthCheck.too_slow])
@given(driven_deck())
@example((FAINT_COLLECTOR, ["v(n1)", "v(n2)", "v(n3)", "v(n4)", "v(n5)"]))
@example((FAINT_CHANNEL, ["v(n1)", "v(n2)"]))
@example((GATE_BY_GMIN, ["v(n1)", "v(n2)", "v(n3)"]))
@example((WIDE_SCALES, ["v(n1)", "v(n2)"]))
@example((TIED_CHANNEL, ["v(n1)", "v(n2)"]))
def test_random_networks_agree_with_ngspices_ac(deck):
    text, outputs = deck
    try:
        errors = compare_ac(text, outputs, FREQS[::5], unresolved_apart=True)
    except ngspice.NgspiceError:  # no operating point at ngspice's tight tolerances: nothing to compare with
        reject()
    # an output whose DC gain the model says it cannot resolve (a zero at s = 0 behind a capacitor loop, time
    # constants decades apart) is held to the AC contract's 1e-5 (the random profile's seed 4087314467:
    # v(n5) at 1.6e-6, 25 times inside one rounding of the model's entries); the model is held to BOUND beyond
    # what rounding its entries can move it (`harness.model_rounding`: MODEL_DRIFT below)
    agree = errors["ac"] <= BOUND and errors["model_beyond_rounding"] <= BOUND and errors["unresolved"] <= 1e-5
    if not agree and unsolved_by_ngspice(text):
        reject()  # ngspice's operating point is not a solution of the circuit's equations
    assert agree, errors


#: the random profile (seed 2150300839): a diode-connected MOSFET and a JFET; `netc ac` agrees with ngspice to
#: 6.6e-13, the compiled model to 2.0e-7 only, inside the 2.0e-6 its entries' rounding allows (BUGS.md #13 of
#: tests/compiler)
MODEL_DRIFT = (
    "random network\nCX2 n3 0 10n\nRG0 n1 0 4.7k\nRG1 n2 0 22k\nRG2 n3 0 22k\nRX0 n1 n2 220\nRX1 n1 n2 220\n"
    "V0 s0 0 -9 AC 1\nRS0 s0 n1 10k\nM0 n1 n3 n1 n1 mnmos0 w=10u l=1u\nJ1 n2 0 n2 mnjf1\n"
    ".model mnmos0 NMOS(LEVEL=1 VTO=1 KP=20u LAMBDA=0 GAMMA=0 RD=1 RS=1 TOX=10n)\n"
    ".model mnjf1 NJF(VTO=-0.5 BETA=1e-4 LAMBDA=0 RD=0 RS=0)\n"
)


def test_the_linearized_model_of_a_diode_connected_mosfet_beside_a_jfet_agrees_with_ngspices_ac():
    # v(n3), the gate, is 1.7e-6 of v(n1) and comes from states of rates 1.7e16 1/s beside the slow 4.5e3 1/s:
    # one ulp in one of A's stiff entries moves it by up to 1.2e-6 of its scale: held to its entries' rounding
    errors = compare_ac(MODEL_DRIFT, ["v(n1)", "v(n2)", "v(n3)"], FREQS[::5], unresolved_apart=True)
    assert errors["ac"] <= BOUND and errors["model_beyond_rounding"] <= BOUND, errors


def test_a_gmin_beside_a_one_ohm_collector_resistance_survives_the_reduction():
    # regression: the block triangular solve cleaned entries below 1e-12 of their bound, and v(n3) lost half its
    # low-frequency real part (3.02e-11 -> 1.51e-11). The random profile's second example (seed 3745501000): the
    # base at -0.89 V, both junctions reverse biased, so n3 (collector and emitter) hears n1 only through the two
    # gmin conductances of 1e-12 S and the capacitances
    text = (
        "random network\nCX2 n3 0 100p\nRG0 n1 0 1k\nRG2 n3 0 4.7k\nV0 s0 0 -9 AC 1\nRS0 s0 n1 100\n"
        "Q0 n3 n1 n3 mnpn0\nD1 0 n1 md1\n.model mnpn0 NPN(IS=1e-16 BF=20 VAF=20 RB=0 RC=1 RE=0 CJE=1p CJC=0.5p)\n"
        ".model md1 D(IS=1e-16 RS=0 N=1)\n"
    )
    errors = compare_ac(text, ["v(n1)", "v(n3)"], FREQS[::5])
    assert errors["ac"] <= BOUND and errors["model"] <= BOUND, errors


def test_a_node_reached_only_through_gmin_hears_no_substrate_diode_at_ac():
    # the random profile (seed 2924259941): both junctions of the lateral PNP reverse biased, n3 hears n1 only
    # through the two junctions' GMIN; ngspice's .ac leaves out the substrate diode's GMIN at the base
    # (bjtacld.c stamps only its capacitance), which netc had stamped: v(n3) 1e-7 (= GMIN x RG2) off
    text = (
        "random network\nRG0 n1 0 1k\nRG1 n2 0 1k\nRG2 n3 0 100k\nV0 s0 0 -9 AC 1\nRS0 s0 n1 100\n"
        "Q0 n1 n3 n1 mpnp0\n.model mpnp0 PNP(IS=1e-16 BF=20 VAF=20 RB=50 RC=0 RE=0)\n"
    )
    errors = compare_ac(text, ["v(n1)", "v(n3)"], FREQS[::5])
    assert errors["ac"] <= 1e-12 and errors["model"] <= 1e-12, errors


#: conductance spreads where the controls' Jacobian form cancels: a JFET's channel with v_ds near zero (gm 1e-15 S
#: beside gds 2e-3 S) either way round and of either polarity, a reversed saturated MOSFET (gds 1e-7 of gm) with a
#: PMOS load, a saturated BJT; netc must stamp gm, gds, gmbs, go as ngspice does (`netc.compiler.devices.stamps`)
SPREADS = {
    "jfet, v_ds of +1e-12 V": ("RG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 -9 AC 1\nRS0 s0 n1 10k\nJ0 n2 n1 n2 mj\n"
                               ".model mj NJF(VTO=-2 BETA=1e-3 RD=1 RS=2)\n", ["v(n1)", "v(n2)"]),
    "jfet, v_ds of -1e-12 V": ("RG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 -9 AC 1\nRS0 s0 n1 10k\nJ0 n2 n1 n2 mj\n"
                               ".model mj NJF(VTO=-2 BETA=1e-3 RD=2 RS=1 CGS=1p CGD=1p)\n", ["v(n1)", "v(n2)"]),
    "p-channel jfet, reversed": ("RG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 9 AC 1\nRS0 s0 n1 10k\nJ0 n2 n1 n2 mj\n"
                                 ".model mj PJF(VTO=-2 BETA=1e-3 RD=2 RS=1)\n", ["v(n1)", "v(n2)"]),
    "reversed mosfet, pmos load": (
        "VDD 5 0 5\nVG g 0 1.2 AC 1\nM1 3 g 2 b mn W=10u L=1u\nVB b 0 -1\nR3 3 0 1k\nC3 2 0 1p\n"
        "M2 2 p 5 5 mp W=10u L=1u\nVP p 0 3.9\n.model mn NMOS(LEVEL=1 VTO=0.5 KP=100u LAMBDA=1e-6 GAMMA=0.5)\n"
        ".model mp PMOS(LEVEL=1 VTO=-0.5 KP=100u LAMBDA=1e-6)\n",
        ["v(2)", "v(3)"],
    ),
    "saturated bjt": ("RG0 n1 0 1k\nRG1 n2 0 1k\nV0 s0 0 9 AC 1\nRS0 s0 n1 10k\nQ0 n2 n1 n2 mq\n"
                      ".model mq NPN(IS=1e-16 BF=100 VAF=20 RC=1 RE=2 CJE=1p CJC=1p)\n", ["v(n1)", "v(n2)"]),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(SPREADS))
def test_extreme_conductance_spreads_agree_with_ngspices_ac(name):
    text, outputs = SPREADS[name]
    errors = compare_ac(f"* {name}\n{text}", outputs, FREQS[::5])
    assert errors["ac"] <= BOUND and errors["model"] <= BOUND, errors


#: the random profile (seed 1731134184): an NMOS off (gate 8.6 V below its source) whose bulk-drain junction is
#: 0.58 V forward; ngspice 39 keeps the vds of an early iteration and leaves the junction out (`unsolved_by_ngspice`)
STALE_VDS = (
    "random network\nRG0 n1 0 1k\nRG1 n2 0 1k\nRX0 n1 n2 220\nRX1 n1 n2 220\nRX2 n1 n2 220\nV0 s0 0 12 AC 1\n"
    "RS0 s0 n1 100\nV1 s1 0 -9\nRS1 s1 n1 1k\nM0 n2 0 n1 n1 mnmos0 w=10u l=1u\n"
    ".model mnmos0 NMOS(LEVEL=1 VTO=0.5 KP=20u LAMBDA=0 GAMMA=0 RD=0 RS=0 TOX=10n)\n"
)


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_a_forward_junction_ngspice_leaves_stale_is_solved_by_kirchhoffs_law():
    assert unsolved_by_ngspice(STALE_VDS)
    # the same junction 0.5 V forward, the channel off: ngspice leaves it out with VTO = 5 V, not with 0.5 V
    deck = "junction\nV1 n1 0 1.2\nR1 n1 n2 10k\nR2 n2 0 14k\nM0 n2 0 n1 n1 mn w=10u l=1u\n.model mn NMOS(VTO={})\n"
    assert unsolved_by_ngspice(deck.format(5)) and not unsolved_by_ngspice(deck.format(0.5))
    point = netc.operating_point(netc.parse(STALE_VDS))
    v1, v2 = point["v(n1)"], point["v(n2)"]
    vt = thermal_voltage(300.15)  # ngspice's constants
    junction = 1e-14 * np.expm1((v1 - v2) / vt) + 1e-12 * (v1 - v2)  # IS's default, and ngspice's GMIN beside it
    # node n2: its resistors' currents out equal the bulk-drain junction's in (the channel is off)
    assert v2 / 1e3 + 3 * (v2 - v1) / 220 == pytest.approx(junction, rel=1e-9)
    assert junction > 1e-5
