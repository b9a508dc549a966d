"""ngspice's search for the operating point: the homotopies, OFF and .nodeset, hard circuits, and the error
of one that does not converge (bounded, positioned, naming what did not settle)."""

import time

import numpy as np
import pytest

import netc
from tests.support import ngspice

from .decks import DECKS, FLIPFLOP
from .harness import agree
from .reference import TIGHT, NgspiceFailed, operating_point

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")


def solve(text: str):
    return netc.operating_point(netc.parse(text))


@pytest.mark.parametrize(
    "options, strategy",
    [
        ("itl1=3", "dynamic gmin stepping"),
        ("itl1=3 gminsteps=4", "gmin stepping"),
        ("itl1=3 gminsteps=0", "source stepping"),
        ("itl1=3 gminsteps=0 srcsteps=5", "source stepping"),
    ],
)
@pytest.mark.parametrize("name", ["npn common emitter", "cmos inverter at its switching point", "behavioural sources"])
def test_each_homotopy_reaches_plain_newtons_answer(name, options, strategy):
    plain = solve(f"{name}\n{DECKS[name]}\n")
    stepped = solve(f"{name}\n{DECKS[name]}\n.options {options}\n")
    assert (plain.strategy, stepped.strategy) == ("Newton", strategy)
    for key, value in plain.items():
        assert stepped[key] == pytest.approx(value, rel=1e-11, abs=1e-15), key


@needs_ngspice
@pytest.mark.parametrize("off1, off2, high", [("off", "", "c1"), ("", "off", "c2")])
def test_off_picks_the_state_of_a_bistable_circuit_as_in_ngspice(off1, off2, high):
    ours = agree(FLIPFLOP.format(off1=off1, off2=off2))
    low = "c2" if high == "c1" else "c1"
    assert ours[f"v({high})"] > 4 and ours[f"v({low})"] < 0.3
    assert {d.name: d.region for d in ours.devices}[f"Q{high[-1]}"] == "cut-off"


@needs_ngspice
@pytest.mark.parametrize("node", ["c1", "c2"])
def test_a_nodeset_picks_the_state_as_in_ngspice(node):
    ours = agree(FLIPFLOP.format(off1="", off2="") + f".nodeset v({node})=5\n")
    assert ours[f"v({node})"] > 4


#: a comparator with positive feedback: three operating points, v(n) = -2.5, 0 (unstable) and 2.5 V
COMPARATOR = """bistable comparator
VIN in 0 0
B1 out 0 V = 5*tanh(3*(v(n)-v(in)))
R1 out n 10k
R2 n 0 10k
C1 n 0 1n
"""


@needs_ngspice
@pytest.mark.parametrize("start", [-1.0, 1.0])
def test_an_ic_is_where_the_operating_points_newton_starts_as_in_ngspice(start):
    """ngspice's ``CKTic`` puts every ``.ic`` (and ``.nodeset``) node's voltage in the first iterate; from
    zero, Newton would stop at the unstable middle point at once."""
    ours = agree(COMPARATOR + f".ic v(n)={start}\n")
    assert ours["v(n)"] == pytest.approx(2.5 * start, rel=1e-5)


SCHMITT = """ecl schmitt trigger at vin = {vin}
vin 1 0 {vin}
vee 8 0 -5
rin 1 2 50
rc1 0 3 50
r1 3 5 185
r2 5 8 760
rc2 0 6 100
re 4 8 260
rth1 7 8 125
rth2 7 0 85
q1 3 2 4 qstd off
q2 6 5 4 qstd
q3 0 6 7 qstd
q4 0 6 7 qstd
.model qstd npn(level=1 is=1.0e-16 bf=50 br=0.1 rb=50 rc=10 tf=0.12ns tr=5ns cje=0.4pf pe=0.8 me=0.4 cjc=0.5pf
+ pc=0.8 mc=0.333 ccs=1pf va=50)
"""


@needs_ngspice
@pytest.mark.parametrize("vin", [-1.6, -1.45, -1.4, -1.3, -1.2])
def test_a_schmitt_trigger_with_an_off_transistor_lands_where_ngspice_does(vin):
    agree(SCHMITT.format(vin=vin))


_CMOS = (".model nch NMOS(LEVEL=1 VTO=0.7 KP=110u GAMMA=0.4 LAMBDA=0.04 PHI=0.7)\n"
         ".model pch PMOS(LEVEL=1 VTO=-0.8 KP=40u GAMMA=0.5 LAMBDA=0.05 PHI=0.75)")  # fmt: skip
_BIPOLAR = ".model qn NPN(IS=1e-16 BF=200 VAF=100)\n.model qp PNP(IS=1e-16 BF=100 VAF=50)"
#: circuits hard to converge: latches at their metastable points, diode chains, high-gain feedback, several
#: operating points; each converges to ngspice 39's answer (`agree`) in bounded time
HARD = {
    "cmos latch at its metastable point": "VDD vdd 0 3.3\nM1 q qb 0 0 nm w=2u l=1u\nM2 q qb vdd vdd pm w=6u l=1u\n"
    "M3 qb q 0 0 nm w=2u l=1u\nM4 qb q vdd vdd pm w=6u l=1u\n"
    ".model nm NMOS(LEVEL=1 VTO=0.7 KP=110u LAMBDA=0.04)\n.model pm PMOS(LEVEL=1 VTO=-0.7 KP=37u LAMBDA=0.05)",
    "hundred diodes in series": "V1 1 0 80\nR1 1 2 10\n"
    + "".join(f"D{k} {k + 1} {k + 2 if k < 100 else 0} dd\n" for k in range(1, 101))
    + ".model dd D(IS=1e-14)",
    "high-gain comparator": "VCC vcc 0 15\nVEE vee 0 -15\nVP inp 0 1m\nQ1 c1 inp e qn\nQ2 c2 0 e qn\nIT e vee 1m\n"
    "Q3 c1 c1 vcc qp\nQ4 c2 c1 vcc qp\nQ5 out c2 vcc qp\nRL out vee 10k\n"
    ".model qn NPN(IS=1e-16 BF=200 VAF=100)\n.model qp PNP(IS=1e-16 BF=100 VAF=50)",
    "self-biased reference with two stable points": "VCC vcc 0 5\nQ1 a a 0 qn\nQ2 b a e qn 8\nRE e 0 1k\n"
    "M3 a g vcc vcc pm w=10u l=1u\nM4 b g vcc vcc pm w=10u l=1u\nM5 g g b b nm w=1u l=1u\nRG g 0 10meg\n"
    ".model qn NPN(IS=1e-16 BF=200 VAF=100)\n.model nm NMOS(LEVEL=1 VTO=0.7 KP=110u)\n"
    ".model pm PMOS(LEVEL=1 VTO=-0.7 KP=40u LAMBDA=0.02)",
    "twenty stacked diode-connected mosfets": "VDD n0 0 30\n"
    + "".join(f"M{k} n{k} n{k} n{k + 1} 0 nm w=1u l=1u\n" for k in range(20))
    + "R1 n20 0 1meg\n.model nm NMOS(LEVEL=1 VTO=1 KP=50u GAMMA=1)",
    "a kilovolt across a diode": "V1 1 0 1000\nR1 1 2 0.1\nD1 2 0 dd\n.model dd D(IS=1e-18)",
    "negative resistance": "V1 1 0 0.3\nR1 1 2 100\nB1 2 0 I=1e-3*(5*v(2) - 30*v(2)**2 + 40*v(2)**3)",
    # symmetric: Newton from the symmetric first guess stays on the metastable point, as ngspice's does
    "bjt latch at its metastable point": FLIPFLOP.format(off1="", off2="").split("\n", 1)[1],
    "bjt latch with a 0.1 % mismatch": "VCC vcc 0 5\nRC1 vcc c1 1k\nRC2 vcc c2 1.001k\nR1 c1 b2 10k\nR2 c2 b1 10k\n"
    "Q1 c1 b1 0 qn\nQ2 c2 b2 0 qn\n.model qn NPN(IS=1e-16 BF=100 VAF=80 RB=50)",
    "sram cell held at its metastable point by its access transistors": "VDD vdd 0 1.8\nVWL wl 0 1.8\n"
    "VBL bl 0 0.9\nVBLB blb 0 0.9\nM1 q qb 0 0 nm w=1u l=0.5u\nM2 q qb vdd vdd pm w=1u l=0.5u\n"
    "M3 qb q 0 0 nm w=1u l=0.5u\nM4 qb q vdd vdd pm w=1u l=0.5u\nM5 bl wl q 0 nm w=0.5u l=0.5u\n"
    "M6 blb wl qb 0 nm w=0.5u l=0.5u\n.model nm NMOS(LEVEL=1 VTO=0.5 KP=120u LAMBDA=0.05 GAMMA=0.4 PHI=0.7)\n"
    ".model pm PMOS(LEVEL=1 VTO=-0.5 KP=40u LAMBDA=0.06 GAMMA=0.4 PHI=0.7)",
    "ring of three inverters, whose only operating point is metastable": "VDD vdd 0 3.3\n"
    + "".join(
        f"MN{k} {o} {i} 0 0 nch W=2u L=1u\nMP{k} {o} {i} vdd vdd pch W=5u L=1u\n"
        for k, (i, o) in enumerate([("c", "a"), ("a", "b"), ("b", "c")], 1)
    )
    + _CMOS,
    # a chain of gain stages, whose Jacobian is a near-singular bidiagonal one (`netc.solvers.newton.linear`)
    "fifty-stage inverter chain": "VDD vdd 0 3.3\nVIN n0 0 0\n"
    + "".join(
        f"MN{k} n{k} n{k - 1} 0 0 nch W=2u L=1u\nMP{k} n{k} n{k - 1} vdd vdd pch W=5u L=1u\n" for k in range(1, 51)
    )
    + _CMOS,
    # the input at the switching point: plain Newton's second step overflows (a gain of 3.8 per stage), and
    # dynamic gmin stepping stalls at 2.3e-5 S in both; ngspice's plain Newton from there converges, netc's
    # does not and true gmin stepping does
    "two hundred inverters, the input at the switching point": "VDD vdd 0 3.3\nVIN n0 0 1.5\n"
    + "".join(
        f"MN{k} n{k} n{k - 1} 0 0 nch W=2u L=1u\nMP{k} n{k} n{k - 1} vdd vdd pch W=5u L=1u\n" for k in range(1, 201)
    )
    + _CMOS,
    "open-loop cmos comparator, 10 uV apart": "VDD vdd 0 2.5\nVSS vss 0 -2.5\nVP inp 0 0.10001\nVN inn 0 0.1\n"
    "M1 d1 inn s vss nch w=20u l=1u\nM2 d2 inp s vss nch w=20u l=1u\nM3 d1 d1 vdd vdd pch w=10u l=1u\n"
    "M4 d2 d1 vdd vdd pch w=10u l=1u\nM5 s nb vss vss nch w=10u l=1u\nM8 nb nb vss vss nch w=10u l=1u\n"
    "IB vdd nb 20u\nM6 out d2 vdd vdd pch w=60u l=1u\nM7 out nb vss vss nch w=30u l=1u\n" + _CMOS,
    "thirty diodes across a stiff source": "V1 1 0 30\nR1 1 2 1m\n"
    + "".join(f"D{k} {k + 1} {k + 2 if k < 30 else 0} dd\n" for k in range(1, 31))
    + ".model dd D(IS=1e-14)",
    "five hundred diodes straight across 400 V": "V1 1 0 400\n"
    + "".join(f"D{k} {k} {k + 1 if k < 500 else 0} dd\n" for k in range(1, 501))
    + ".model dd D(IS=1e-14 RS=0.1 N=1.2)",
    "bjt op-amp in unity feedback": "VCC vcc 0 15\nVEE vee 0 -15\nVIN inp 0 1.234\nQ1 c1 out e qn\n"
    "Q2 c2 inp e qn\nIT e vee 100u\nQ3 c1 c1 vcc qp\nQ4 c2 c1 vcc qp\nQ5 o2 c2 vcc qp\nQ6 o2 b6 vee qn\n"
    "Q7 b6 b6 vee qn\nRB b6 0 150k\nQ8 vcc o2 out qn\nRE out vee 5k\n" + _BIPOLAR,
    # ngspice 39 needs dynamic gmin stepping here (241 iterations); netc's plain Newton converges
    "cmos op-amp in unity feedback": "VDD vdd 0 2.5\nVSS vss 0 -2.5\nVIN inp 0 0.3\n"
    "M1 d1 out s vss nch w=20u l=1u\nM2 d2 inp s vss nch w=20u l=1u\nM3 d1 d1 vdd vdd pch w=10u l=1u\n"
    "M4 d2 d1 vdd vdd pch w=10u l=1u\nM5 s nb vss vss nch w=10u l=1u\nM8 nb nb vss vss nch w=10u l=1u\n"
    "IB vdd nb 20u\nM6 out d2 vdd vdd pch w=60u l=1u\nM7 out nb vss vss nch w=30u l=1u\n" + _CMOS,
    # plain Newton fails in both; dynamic gmin stepping converges
    "high-gain amplifier in unity feedback with a clamp diode": "VCC vcc 0 12\nVEE vee 0 -12\n"
    "VIN inp 0 -0.7\nQ1 c1 out e qn\nQ2 c2 inp e qn\nIT e vee 20u\nQ3 c1 c1 vcc qp\nQ4 c2 c1 vcc qp\n"
    "Q5 o2 c2 vcc qp\nI5 o2 vee 100u\nQ6 vcc o2 out qn\nI6 out vee 1m\nD1 out clamp dd\nVCL clamp 0 5\n"
    ".model qn NPN(IS=1e-16 BF=400 VAF=200)\n.model qp PNP(IS=1e-16 BF=200 VAF=150)\n.model dd D(IS=1e-14)",
    # two stable states and zero current (b = 0) a third operating point; both land on the reference
    "bandgap reference with a zero-current solution": "VCC vcc 0 5\nQ1 c1 b e1 qn 8\nQ2 c2 b e2 qn\n"
    "R2 e1 e2 1k\nR1 e2 0 6k\nRC1 vcc c1 10k\nRC2 vcc c2 10k\nE1 out 0 c1 c2 1000\nRO out b 100\n"
    "RB1 b out 1meg\nRB2 b 0 10meg\n" + _BIPOLAR,
    # a ring of gain stages (condition 1.07) keeps every diagonal pivot under the threshold rule, and the column
    # that closes the loop grows as 30 ** 12: the dense solve must fall back to partial pivoting (review finding)
    "ring of twelve transconductance stages": "I1 0 a0 DC 1m\n"
    + "".join(f"R{k} a{k} 0 10k\nG{k} a{k} 0 a{(k - 1) % 12} 0 3m\n" for k in range(12))
    + "V9 d9 0 DC 0.5\nD9 d9 0 dm\n.model dm D(IS=1e-14)",
    **{
        f"bjt schmitt trigger at {vin} V": f"VCC vcc 0 5\nVIN in 0 {vin}\nRS in b1 1k\nQ1 c1 b1 e qn\n"
        "Q2 c2 b2 e qn\nRC1 vcc c1 2k\nRC2 vcc c2 1k\nR1 c1 b2 4k\nR2 b2 0 6k\nRE e 0 200\n"
        ".model qn NPN(IS=1e-16 BF=100 VAF=80)"
        for vin in (1.0, 1.6, 2.2)  # 2.2 V: plain Newton fails in both, dynamic gmin stepping converges
    },
}


@needs_ngspice
@pytest.mark.parametrize("name", sorted(HARD))
def test_hard_circuits_converge_to_ngspices_answer(name):
    ours = agree(f"{name}\n{HARD[name]}\n")
    start = time.process_time()  # again, the kernels compiled: bounded whatever the strategy
    solve(f"{name}\n{HARD[name]}\n")
    assert time.process_time() - start < 5.0
    if "metastable" in name:  # the latch's halves equal, the ring's three nodes equal
        values = [ours[f"v({node})"] for node in ("c1", "c2", "q", "qb", "a", "b", "c") if f"v({node})" in ours]
        assert max(values) - min(values) < 1e-9


def test_a_tank_without_a_nodeset_is_not_taken_at_ngspices_false_start():
    # ngspice 39 accepts v(h) = 3e-17 here (its test passes where the slope of sqrt is infinite); the
    # balance test does not, and Newton goes on to the equilibrium (Qin/K)^2 = 0.08
    ours = solve("tank\nIin 0 h {0.13e-2*sqrt(0.08)}\nC1 h 0 6.75e-3\nB1 h 0 I=0.13e-2*sqrt(v(h))\n")
    assert ours["v(h)"] == pytest.approx(0.08, rel=1e-12)


NO_SOLUTION = "no solution\nR1 1 0 1k\nB1 0 1 I=1m + 1m*v(1)*v(1)\n"  # 1/1k v + 1m (1 + v^2) = 0 has no real root


def test_a_circuit_without_an_operating_point_fails_with_what_was_tried_in_bounded_time():
    start = time.process_time()
    with pytest.raises(netc.CircuitError) as caught:
        solve(NO_SOLUTION)
    seconds = time.process_time() - start
    [diagnostic, *_] = caught.value.diagnostics
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 1)  # at B1, the device that did not settle
    assert diagnostic.message.startswith("the DC operating point did not converge: tried Newton (")
    assert "dynamic gmin stepping (" in diagnostic.message and "source stepping (" in diagnostic.message
    assert "true gmin stepping (" in diagnostic.message
    assert "v(1)" in diagnostic.hint and "B1" in diagnostic.hint
    assert seconds < 60


#: devices only: the diode and the negative conductance sink at most 0.54 mA (at v = 0.56 V), I1 draws 1 mA
DIODE_WITHOUT_SOLUTION = "no solution\nI1 1 0 1m\nD1 1 0 dd\nG1 1 0 1 0 -1m\n.model dd D(IS=1e-14)\n"


@needs_ngspice
def test_a_device_circuit_without_an_operating_point_fails_in_both_and_names_the_diode():
    with pytest.raises(NgspiceFailed):
        operating_point(DIODE_WITHOUT_SOLUTION, [], options=TIGHT)
    start = time.process_time()
    with pytest.raises(netc.CircuitError) as caught:
        solve(DIODE_WITHOUT_SOLUTION)
    seconds = time.process_time() - start
    [diagnostic, *_] = caught.value.diagnostics
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 1)  # at D1
    assert "tried Newton (" in diagnostic.message and "source stepping (" in diagnostic.message
    assert "v(1)" in diagnostic.hint and "D1" in diagnostic.hint
    assert seconds < 60


def test_the_failure_is_the_same_every_time():
    messages = set()
    for _ in range(2):
        with pytest.raises(netc.CircuitError) as caught:
            solve(NO_SOLUTION)
        messages.add(str(caught.value))
    assert len(messages) == 1


def test_a_singular_jacobian_names_what_it_leaves_undetermined():
    # B1 holds v(x) = v(x): any voltage and any current would do
    with pytest.raises(netc.CircuitError) as caught:
        solve("flat\nI1 0 x 1m\nB1 x 0 V=v(x)\nR1 y 0 1k\nV1 y 0 1\n")
    text = str(caught.value)
    assert "did not converge" in text and "the Newton matrix is singular" in text and "node x" in text
    assert caught.value.diagnostics[0].span.line == 3  # at B1


def test_a_function_out_of_its_domain_is_named():
    with pytest.raises(netc.CircuitError) as caught:
        solve("neg\nI1 h 0 1m\nR1 h 0 1k\nB1 h 0 I=1m*sqrt(v(h))\n.options gminsteps=0 srcsteps=0\n")
    assert "sqrt(-" in str(caught.value) and "is out of range" in str(caught.value)


def test_a_polished_answer_balances_to_the_last_digits():
    ours = solve("d\nV1 1 0 5\nR1 1 2 1k\nD1 2 0 dm\n.model dm D(IS=1e-14)\n")
    current = (5 - ours["v(2)"]) / 1e3
    vt = 1.38064852e-23 * 300.15 / 1.6021766208e-19
    assert current == pytest.approx(1e-14 * np.expm1(ours["v(2)"] / vt) + 1e-12 * ours["v(2)"], rel=1e-13)


def test_equations_singular_whatever_the_unknowns_are_refused_before_the_search():
    # VCC is shorted by L1 and L2 at DC: no Newton iteration, GMIN or source step can determine their
    # currents, so the error is the one a linear circuit gets, not a list of strategies that failed.
    with pytest.raises(netc.CircuitError) as caught:
        solve("short\nVCC vcc 0 10\nL1 vcc c 1m\nL2 c 0 1m\nR1 vcc b 10k\nD1 b 0 dm\n.model dm D\n")
    text = str(caught.value)
    assert "a loop of inductors and voltage sources" in text and "VCC" in text and "L1" in text
    assert "did not converge" not in text
