"""Non-linear decks under PULSE, SIN and PWL inputs, written for these tests, with their .tran lines.

Each entry is ``name -> (netlist, signals)``; the netlist carries its own
``.tran tstep tstop`` line (no tmax: the harness sets the reference's).
"""

from __future__ import annotations

__all__ = ["DECKS", "OSCILLATORS", "inverter_chain", "diode_ladder"]

_CMOS_MODELS = (
    ".model nch NMOS(LEVEL=1 VTO=0.7 KP=110u GAMMA=0.4 LAMBDA=0.04 TOX=10n CGSO=0.3n CGDO=0.3n CJ=0.4m CJSW=0.2n)\n"
    ".model pch PMOS(LEVEL=1 VTO=-0.8 KP=40u GAMMA=0.5 LAMBDA=0.05 TOX=10n CGSO=0.3n CGDO=0.3n CJ=0.4m CJSW=0.2n)\n"
)


def inverter_chain(stages: int) -> tuple[str, str, str]:
    """``stages`` CMOS inverters in a chain under one PULSE (issue 18's benchmark): (netlist, .tran line, last node)."""
    cards = [f"A chain of {stages} CMOS inverters", "VDD vdd 0 3.3", "VIN n0 0 PULSE(0 3.3 1n 0.2n 0.2n 5n 10n)"]
    for k in range(1, stages + 1):
        cards += [f"MN{k} n{k} n{k - 1} 0 0 nch W=2u L=1u", f"MP{k} n{k} n{k - 1} vdd vdd pch W=5u L=1u",
                  f"C{k} n{k} 0 5e-15"]  # fmt: skip
    return "\n".join(cards) + "\n" + _CMOS_MODELS, ".tran 0.05n 30n", f"v(n{stages})"


def diode_ladder(stages: int) -> tuple[str, str, str]:
    """``stages`` sections of series R, shunt C and a shunt diode to ground under a SIN (issue 18's benchmark):
    (netlist, .tran line, last node)."""
    cards = [f"A {stages}-stage diode-RC ladder", "V1 n0 0 SIN(0 5 1k)"]
    for k in range(1, stages + 1):
        cards += [f"R{k} n{k - 1} n{k} 100", f"C{k} n{k} 0 100n", f"D{k} n{k} 0 dm"]
    cards.append(".model dm D(IS=1e-14 N=1.5 RS=1 CJO=5p)")
    return "\n".join(cards) + "\n", ".tran 10u 3m", f"v(n{stages})"


DECKS = {
    "half_wave_rectifier": (
        """half-wave rectifier with a smoothing capacitor
V1 in 0 SIN(0 10 1k)
D1 in out dr
C1 out 0 20u
R1 out 0 2k
.model dr d(is=2n rs=0.5 n=1.8 cjo=20p)
.tran 20u 2.5m
""",
        ["v(out)"],
    ),
    "bridge_rectifier": (
        """full-wave bridge into an RC load
V1 a b SIN(0 12 500)
R0 b 0 1meg
D1 a p dr
D2 b p dr
D3 n a dr
D4 n b dr
C1 p n 47u
R1 p n 500
Rg n 0 1k
.model dr d(is=1e-12 rs=0.2 cjo=5p tt=5n)
.tran 40u 3m
""",
        ["v(p,n)", "v(a)"],
    ),
    "diode_clipper": (
        """clipper: two diodes under a PWL ramp
V1 in 0 PWL(0 -5 1m 5 2m -5 3m 3)
R1 in out 1k
D1 out 1 dc
V2 1 0 2
D2 2 out dc
V3 0 2 1.5
C1 out 0 10n
.model dc d(is=1e-14 cjo=2p)
.tran 10u 3m
""",
        ["v(out)"],
    ),
    "ce_amplifier": (
        """common-emitter amplifier, small signal then driven into clipping
VCC vcc 0 12
VIN in 0 SIN(0 0.02 2k 0 0 0)
VIN2 in2 in PWL(0 0 1m 0 1.2m 0.3 3m 0.3)
C1 in2 b 10u
R1 vcc b 100k
R2 b 0 22k
RC vcc c 4.7k
RE e 0 1k
CE e 0 100u
Q1 c b e qn
.model qn npn(is=1e-15 bf=150 vaf=80 cje=10p cjc=5p tf=0.3n rb=50)
.tran 10u 2.5m
""",
        ["v(c)", "v(b)"],
    ),
    "cmos_inverter_chain": (
        """three CMOS inverters under a PULSE
VDD vdd 0 3.3
VIN in 0 PULSE(0 3.3 1n 0.5n 0.5n 10n 20n)
M1 o1 in 0 0 nm W=2u L=1u
M2 o1 in vdd vdd pm W=4u L=1u
M3 o2 o1 0 0 nm W=2u L=1u
M4 o2 o1 vdd vdd pm W=4u L=1u
M5 o3 o2 0 0 nm W=2u L=1u
M6 o3 o2 vdd vdd pm W=4u L=1u
C3 o3 0 20e-15
.model nm nmos(level=1 vto=0.7 kp=110u gamma=0.4 lambda=0.04 tox=10n cgso=0.3n cgdo=0.3n cj=0.4m cjsw=0.2n)
.model pm pmos(level=1 vto=-0.8 kp=40u gamma=0.5 lambda=0.05 tox=10n cgso=0.3n cgdo=0.3n cj=0.4m cjsw=0.2n)
.tran 0.1n 25n
""",
        ["v(o1)", "v(o3)"],
    ),
    "cmos_inverter_chain_ten": (
        "ten CMOS inverters under a PULSE with 0.2 ns edges: each stage's delay adds to the last edge's timing\n"
        "VDD vdd 0 3.3\nVIN n0 0 PULSE(0 3.3 1n 0.2n 0.2n 5n 10n)\n"
        + "".join(
            f"MN{k} n{k} n{k - 1} 0 0 nm W=2u L=1u\nMP{k} n{k} n{k - 1} vdd vdd pm W=5u L=1u\nC{k} n{k} 0 5e-15\n"
            for k in range(1, 11)
        )
        + """.model nm nmos(level=1 vto=0.7 kp=110u gamma=0.4 lambda=0.04 tox=10n cgso=0.3n cgdo=0.3n cj=0.4m cjsw=0.2n)
.model pm pmos(level=1 vto=-0.8 kp=40u gamma=0.5 lambda=0.05 tox=10n cgso=0.3n cgdo=0.3n cj=0.4m cjsw=0.2n)
.tran 0.05n 20n
""",
        ["v(n5)", "v(n10)"],
    ),
    "bsource_saturating_integrator": (
        """B-source: a tanh transconductor charging an RC, under a PULSE
V1 in 0 PULSE(-1 1 0.1m 10u 10u 1m 2m)
R0 in 0 1k
B1 0 x I=1m*tanh(3*v(in)-v(x))
C1 x 0 1u
R1 x 0 2k
B2 y 0 V=v(x)*v(x)/(1+v(x)*v(x))
R2 y 0 1k
.tran 10u 5m
""",
        ["v(x)", "v(y)"],
    ),
    # uic with a state that forward-biases a junction: the start is the circuit held at that state
    "diode_discharge_uic": (
        """a 1 uF capacitor charged to 1 V (IC=, uic) discharging through a diode (560 A at the start) and 1 kohm
C1 x 0 1u IC=1
R1 x 0 1k
D1 x 0 DD
.model DD D(IS=1e-14)
.tran 0.1m 2m uic
""",
        ["v(x)"],
    ),
    # uic with a state the circuit contradicts: the source wins at t = 0, the state's charges move at the first step
    "current_source_into_inductor_uic": (
        """I1 drives L1 (0 A in uic's state) into R1 || D1 || C1: i(L1) is 1 mA from t = 0+, C1 charges from 0
I1 0 a 1m
L1 a b 1m
R1 b 0 1k
D1 b 0 DD
C1 b 0 1n
.model DD D(IS=1e-14)
.tran 0.1u 5u uic
""",
        ["v(a)", "v(b)"],
    ),
    "capacitor_ic_across_source_uic": (
        """C1's IC=2 across V1 = 1 V (the source wins), R1 and D1 || C2 charging from 0 behind it
V1 a 0 1
C1 a 0 1u IC=2
R1 a b 1k
D1 b 0 DD
C2 b 0 1n
.model DD D(IS=1e-14)
.tran 0.1u 5u uic
""",
        ["v(b)", "i(V1)"],
    ),
    "pmos_stage_uic": (
        """a PMOS whose gate is at 0 holds its drain at the supply from .ic under uic, then turns off at 1 ns
* (the supply node is 0 in uic's unknowns: the drain-bulk junction is 3 V forward if the first step starts there)
VDD vdd 0 3
VG g 0 PULSE(0 3 1n 0.1n 0.1n 10n 20n)
MP1 n2 g vdd vdd PM W=4u L=1u
C2 n2 0 50e-15
R2 n2 0 20k
.ic v(n2)=3
.model PM PMOS(LEVEL=1 VTO=-0.5 KP=40u)
.tran 0.01n 5n uic
""",
        ["v(n2)"],
    ),
}
for _name, (_text, _tran, _last) in (("cmos_inverter_chain_fifty", inverter_chain(50)),
                                     ("diode_rc_ladder_hundred", diode_ladder(100))):  # fmt: skip
    DECKS[_name] = (f"{_text}{_tran}\n", [_last])

#: name -> (netlist, the signal whose period is measured, its crossing level, when the oscillation has settled [s],
#: the signals whose amplitude is measured)
OSCILLATORS = {
    "schmitt_astable": (
        """relaxation oscillator: a Schmitt trigger (a B-source comparator with a 100 ns pole) charging an RC
* the comparator switches at v(n) = +-v(out)/2, so the period is 2 R3 C1 ln 3 = 2.2 ms for an ideal one
B1 x 0 V=5*tanh(50*(v(p)-v(n)))
R0 x out 100
C0 out 0 1n
R1 out p 10k
R2 p 0 10k
R3 out n 10k
C1 n 0 100n
.ic v(n)=-1
.tran 10u 10m
""",
        "v(n)",
        0.0,
        3e-3,
        ["v(n)", "v(out)"],
    ),
    "ring_junction_uic": (
        """three-stage CMOS ring with junction and Meyer capacitances but no overlap ones, kicked by .ic under uic
* issue 18's fault: the first step's truncation test saw the jump of the state uic gives (v(vdd) = 0 there,
* 3 V at the first step) and cut the step to 1e-22 s, where Newton's method stalled in rounding
VDD vdd 0 3
MP1 n2 n1 vdd vdd PM W=4u L=1u AD=4p AS=4p PD=10u PS=10u
MN1 n2 n1 0 0 NM W=2u L=1u AD=2p AS=2p PD=6u PS=6u
MP2 n3 n2 vdd vdd PM W=4u L=1u AD=4p AS=4p PD=10u PS=10u
MN2 n3 n2 0 0 NM W=2u L=1u AD=2p AS=2p PD=6u PS=6u
MP3 n1 n3 vdd vdd PM W=4u L=1u AD=4p AS=4p PD=10u PS=10u
MN3 n1 n3 0 0 NM W=2u L=1u AD=2p AS=2p PD=6u PS=6u
C1 n1 0 50e-15
C2 n2 0 50e-15
C3 n3 0 50e-15
.ic v(n1)=0 v(n2)=3 v(n3)=0
.model NM NMOS(LEVEL=1 VTO=0.5 KP=100u LAMBDA=0.05 CJ=0.4m MJ=0.5 CJSW=0.3n MJSW=0.3 TOX=10n)
.model PM PMOS(LEVEL=1 VTO=-0.5 KP=40u LAMBDA=0.05 CJ=0.4m MJ=0.5 CJSW=0.3n MJSW=0.3 TOX=10n)
.tran 0.01n 12n uic
""",
        "v(n1)",
        1.5,
        3e-9,
        ["v(n1)", "v(n2)"],
    ),
}
