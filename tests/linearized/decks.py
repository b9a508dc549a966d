"""Small-signal test decks, written for these tests: each with one AC source and the outputs to compare.

Every deck is a circuit an electronics course draws, biased where its devices
do something interesting (active BJTs, saturated MOSFETs and JFETs, a
forward-biased diode with its diffusion charge), with capacitances everywhere
a model has them, so that the small-signal conductances, capacitances and
transcapacitances are all exercised.
"""

from __future__ import annotations

__all__ = ["DECKS"]

#: name -> (netlist without title, outputs)
DECKS: dict[str, tuple[str, list[str]]] = {
    "diode with CJO and TT": (
        "V1 1 0 DC 2 AC 1\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 10p\n"
        ".model dm D(IS=1e-14 N=1.3 RS=8 CJO=4p VJ=0.65 M=0.4 TT=20n)\n",
        ["v(2)", "i(V1)"],
    ),
    "reverse-biased varactor": (
        "V1 1 0 DC -3 AC 1\nR1 1 2 10k\nD1 2 0 dv\nR2 2 3 1k\nC2 3 0 1n\n.model dv D(IS=1e-15 CJO=20p VJ=0.8 M=0.5)\n",
        ["v(2)", "v(3)"],
    ),
    "common emitter with its capacitances": (
        "VIN in 0 DC 0 AC 1\nRS in s 600\nC1 s b 4.7u\nVCC vcc 0 15\nR1 vcc b 56k\nR2 b 0 12k\n"
        "RC vcc c 3.9k\nRE e 0 820\nCE e 0 47u\nC2 c out 4.7u\nRL out 0 22k\nQ1 c b e qn\n"
        ".model qn NPN(IS=5f BF=200 BR=3 VAF=90 VAR=20 IKF=80m RB=60 RC=2 RE=0.4 CJE=12p VJE=0.75 "
        "MJE=0.33 CJC=4p VJC=0.6 MJC=0.4 CJS=2p TF=0.4n TR=50n)\n",
        ["v(out)", "v(c)"],
    ),
    "common emitter, transit time and Early effect only": (
        "VIN in 0 DC 0.68 AC 1\nRS in b 1k\nVCC vcc 0 10\nRC vcc c 2k\nQ1 c b 0 qn\n"
        ".model qn NPN(IS=1e-15 BF=100 VAF=50 TF=0.3n)\n",
        ["v(c)"],
    ),
    "pnp common emitter": (
        "VIN in 0 DC 0 AC 1\nRS in s 1k\nC1 s b 10u\nVCC vcc 0 -12\nR1 vcc b 47k\nR2 b 0 15k\n"
        "RC vcc c 4.7k\nRE e 0 1k\nQ1 c b e qp\n.model qp PNP(IS=2f BF=120 VAF=60 RB=40 CJE=8p CJC=3p TF=0.5n)\n",
        ["v(c)"],
    ),
    "differential pair with a mirror tail": (
        "VCC vcc 0 12\nVEE vee 0 -12\nVP inp 0 DC 0 AC 1\nVN inn 0 0\nRB1 inp b1 1k\nRB2 inn b2 1k\n"
        "RC1 vcc c1 10k\nRC2 vcc c2 10k\nQ1 c1 b1 tail qn\nQ2 c2 b2 tail qn\nQ3 bias bias vee qn\nQ4 tail bias vee qn\n"
        "RBIAS vcc bias 22k\n.model qn NPN(IS=0.1f BF=100 VAF=60 RB=50 CJE=5p CJC=2p TF=0.2n)\n",
        ["v(c1)", "v(c2)", "v(c1,c2)"],
    ),
    "common source with Meyer capacitances": (
        "VIN in 0 DC 0 AC 1\nC1 in g 1u\nVDD vdd 0 5\nR1 vdd g 300k\nR2 g 0 200k\nRD vdd d 4.7k\n"
        "RS s 0 1k\nCS s 0 22u\nM1 d g s 0 nm w=20u l=2u\nCL d 0 2p\n"
        ".model nm NMOS(LEVEL=1 VTO=0.8 KP=120u LAMBDA=0.03 GAMMA=0.45 PHI=0.65 TOX=20n CGSO=0.4n CGDO=0.4n "
        "CGBO=0.2n CBD=5f CBS=5f RD=10 RS=10)\n",
        ["v(d)"],
    ),
    "pmos common source in the linear region": (
        "VIN g 0 DC 0 AC 1\nVDD vdd 0 5\nRD d 0 200\nM1 d g vdd vdd pm w=50u l=1u\n"
        ".model pm PMOS(LEVEL=1 VTO=-0.9 KP=40u LAMBDA=0.05 TOX=15n CGSO=0.3n CGDO=0.3n CJ=0.2m MJ=0.5 PB=0.8)\n",
        ["v(d)"],
    ),
    "two-stage op-amp from transistors, open loop": (
        "VDD vdd 0 2.5\nVSS vss 0 -2.5\nVINP inp 0 DC 0 AC 1\nVINN inn 0 DC 0\nIBIAS vdd bias 20u\n"
        "M8 bias bias vss vss nch w=10u l=1u\nM5 tail bias vss vss nch w=20u l=1u\n"
        "M1 d1 inn tail vss nch w=10u l=1u\nM2 d2 inp tail vss nch w=10u l=1u\n"
        "M3 d1 d1 vdd vdd pch w=20u l=1u\nM4 d2 d1 vdd vdd pch w=20u l=1u\n"
        "M6 out d2 vdd vdd pch w=80u l=1u\nM7 out bias vss vss nch w=40u l=1u\nCC d2 out 2p\nCL out 0 5p\n"
        ".model nch NMOS(LEVEL=1 VTO=0.7 KP=110u LAMBDA=0.04 GAMMA=0.4 PHI=0.7 TOX=9n CGSO=0.3n CGDO=0.3n)\n"
        ".model pch PMOS(LEVEL=1 VTO=-0.7 KP=50u LAMBDA=0.05 GAMMA=0.57 PHI=0.8 TOX=9n CGSO=0.3n CGDO=0.3n)\n",
        ["v(out)", "v(d2)"],
    ),
    "JFET source follower": (
        "VIN in 0 DC 1 AC 1\nRG in g 10k\nVDD vdd 0 15\nJ1 vdd g s jn\nRS s 0 2k\nCL s 0 100p\n"
        ".model jn NJF(VTO=-2 BETA=1m LAMBDA=0.01 RD=20 RS=15 CGS=3p CGD=1.5p PB=0.9 IS=1e-14)\n",
        ["v(s)"],
    ),
    "p-channel JFET amplifier": (
        "VIN in 0 DC 0 AC 1\nC1 in g 1u\nRG g 0 1meg\nVDD vdd 0 -12\nRD vdd d 3.3k\nJ1 d g s jp\nRS s 0 470\n"
        ".model jp PJF(VTO=1.8 BETA=1.5m LAMBDA=0.02 CGS=4p CGD=2p)\n",
        ["v(d)"],
    ),
    "behavioural sources": (
        "V1 1 0 DC 0.5 AC 1\nR1 1 2 1k\nC1 2 0 1u\nB1 3 0 V={v(2)*v(2) + 0.2*sin(v(2))}\nR3 3 4 1k\nC3 4 0 1u\n"
        "B2 4 0 I={1m*tanh(3*v(4))}\nVS 5 0 0\nR5 6 5 1k\nB3 6 0 V={0.1*exp(v(2))+100*i(VS)}\nC6 6 0 1n\n",
        ["v(3)", "v(4)", "v(6)"],
    ),
    "non-linear E and G": (
        "V1 1 0 DC 1 AC 1\nR1 1 2 1k\nC1 2 0 1u\nE1 3 0 value={2*v(2)**2}\nR3 3 4 1k\nC3 4 0 100n\n"
        "G1 4 0 poly(1) 2 0 0 1m 0.5m\nR4 4 0 2k\n",
        ["v(4)"],
    ),
    # with base and collector one node, VAF makes the transit charge depend on v_bc, whose capacitor is shorted
    # away: the transcapacitance is nothing (it read that capacitor's current and ended in KeyError 'q1.bc#i');
    # the PNP mirror (Q2 diode-connected, Q3 its output) has the same
    "diode-connected transistors with VAF, CJC and TF": (
        "I1 0 c DC 1m AC 1\nQ1 c c 0 QN\nV2 vp 0 DC 5 AC 0.1\nR2 m 0 4.7k\nQ2 m m vp QP\nQ3 o m vp QP\nR3 o 0 2.2k\n"
        ".model QN NPN(IS=1e-15 VAF=50 CJC=1p TF=1n)\n.model QP PNP(IS=2e-15 BF=80 VAF=30 CJC=2p CJE=3p TF=0.5n)\n",
        ["v(c)", "v(o)"],
    ),
}
