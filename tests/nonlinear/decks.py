"""Hand-written non-linear decks for the differential tests: every device kind in every region, behavioural
sources, POLY, subcircuit models, temperatures, vendor-style model cards. Each is (name, deck text)."""

from __future__ import annotations

_DIODES = """
.model dsi D(IS=1e-14 RS=5 N=1.05 CJO=2p TT=5n)
.model dz D(IS=1e-15 BV=5.1 IBV=1m RS=2)
"""
_BJTS = """
.model qn NPN(IS=1e-16 BF=120 BR=2 VAF=60 VAR=20 IKF=20m RB=80 RBM=20 IRB=1m RC=10 RE=1 ISE=1e-14 NE=1.5 CJE=1p CJC=0.5p TF=0.3n XTF=2 VTF=3 ITF=10m)
.model qp PNP(IS=5e-17 BF=80 VAF=40 RB=100 RC=15 RE=2 CJE=1p CJC=1p)
"""
_MOS = """
.model nm NMOS(LEVEL=1 VTO=0.7 KP=110u LAMBDA=0.04 GAMMA=0.45 PHI=0.7 RD=10 RS=10 TOX=10n CGSO=0.3n CGDO=0.3n CJ=0.5m CJSW=0.2n)
.model pm PMOS(LEVEL=1 VTO=-0.8 KP=40u LAMBDA=0.05 GAMMA=0.5 PHI=0.75 TOX=10n CGSO=0.3n CGDO=0.3n)
"""
_JFETS = """
.model jn NJF(VTO=-2 BETA=1.3m LAMBDA=0.02 RD=5 RS=5 CGS=2p CGD=1p B=0.9)
.model jp PJF(VTO=1.5 BETA=0.8m LAMBDA=0.01)
"""

DECKS: dict[str, str] = {
    "diode forward with RS": "V1 1 0 5\nR1 1 2 1k\nD1 2 0 dsi" + _DIODES,
    "diode reverse": "V1 1 0 -5\nR1 1 2 1k\nD1 2 0 dsi" + _DIODES,
    "zener in breakdown": "V1 1 0 12\nR1 1 2 1k\nD1 0 2 dz" + _DIODES,
    "diode area, m and temperature": "V1 1 0 3\nR1 1 2 100\nD1 2 0 dsi 3 m=2 dtemp=20\nD2 2 0 dsi temp=60" + _DIODES,
    "diode chain of eight": "V1 1 0 10\nR1 1 2 470\n"
    + "".join(f"D{k} {k + 1} {k + 2 if k < 8 else 0} dsi\n" for k in range(1, 9))
    + _DIODES,
    "bridge rectifier at dc": "V1 a b 10\nR0 b 0 1meg\nD1 a p dsi\nD2 b p dsi\nD3 n a dsi\nD4 n b dsi\nRL p n 1k"
    + _DIODES,
    "npn common emitter": "VCC c 0 10\nRB c b 220k\nRC c o 2.2k\nQ1 o b 0 qn" + _BJTS,
    "npn saturated switch": "VCC c 0 5\nRB c b 4.7k\nRC c o 1k\nQ1 o b 0 qn" + _BJTS,
    "npn cut off": "VCC c 0 5\nVB b 0 -1\nRC c o 1k\nQ1 o b 0 qn" + _BJTS,
    "npn reverse active": "VE e 0 5\nRB e b 100k\nRC o 0 1k\nQ1 o b e qn" + _BJTS,
    "pnp emitter follower": "VEE 0 n 10\nVB b 0 -2\nRE 0 e 2k\nQ1 n b e qp" + _BJTS,
    "npn with a substrate node": "VCC c 0 5\nVS s 0 -5\nRB c b 100k\nRC c o 1k\nQ1 o b 0 s qn 2 areab=1.5" + _BJTS,
    "current mirror": "VCC c 0 12\nR1 c 1 10k\nQ1 1 1 0 qn\nQ2 2 1 0 qn\nRL c 2 5k" + _BJTS,
    "darlington": "VCC c 0 12\nRB c b 1meg\nQ1 c b m qn\nQ2 c m e qn\nRE e 0 100" + _BJTS,
    "nmos saturation with body effect": "VDD d 0 5\nVG g 0 2.5\nRS s 0 2k\nRD d 1 5k\nM1 1 g s 0 nm w=10u l=1u" + _MOS,
    "nmos triode": "VDD d 0 0.2\nVG g 0 3\nRD d 1 1k\nM1 1 g 0 0 nm w=20u l=1u ad=20p as=20p pd=24u ps=24u" + _MOS,
    "nmos cut off": "VDD d 0 5\nVG g 0 0.3\nRD d 1 1k\nM1 1 g 0 0 nm w=20u l=1u" + _MOS,
    "nmos reversed drain and source": "VDD d 0 -1\nVG g 0 3\nRD d 1 1k\nM1 1 g 0 0 nm w=20u l=1u" + _MOS,
    "cmos inverter at its switching point": "VDD vdd 0 3.3\nVIN in 0 1.55\nM1 out in 0 0 nm w=2u l=1u\n"
    "M2 out in vdd vdd pm w=6u l=1u\nRL out 0 1meg" + _MOS,
    "pmos current source": "VDD vdd 0 5\nVG g 0 3\nM1 o g vdd vdd pm w=50u l=2u m=2\nRL o 0 10k" + _MOS,
    "njf saturation": "VDD d 0 10\nRD d 1 2k\nRS s 0 500\nJ1 1 0 s jn" + _JFETS,
    "njf linear region": "VDD d 0 0.3\nRD d 1 100\nJ1 1 0 0 jn 2" + _JFETS,
    "pjf": "VSS 0 n 10\nRD 1 n 2k\nRS 0 s 500\nJ1 1 0 s jp m=2" + _JFETS,
    "njf gate forward": "VDD d 0 5\nVG g 0 1\nRG g 2 10k\nRD d 1 1k\nJ1 1 2 0 jn" + _JFETS,
    "behavioural sources": "V1 1 0 2\nR1 1 2 1k\nB1 2 0 I=1m*tanh(v(2)) + 1e-4*v(2)**2\n"
    "E1 3 0 value={2*v(2) + sin(v(1))}\nR3 3 0 1k\nG1 0 4 cur='1m*exp(-v(3)/2)'\nR4 4 0 1k\n"
    "B2 5 0 V=v(2) > 0.5 ? sqrt(v(2)) : abs(v(3))\nR5 5 0 1k\nB3 6 0 V=atan(v(2)) + pwr(v(3)-5, 3) + u(v(1)-1)\nR6 6 0 1",
    "behavioural current of a source": "V1 1 0 1\nR1 1 2 500\nVS 2 3 0\nD1 3 0 dsi\nB1 0 4 I=2*i(VS)\nR4 4 0 1k"
    + _DIODES,
    "poly sources with cross terms": "V1 1 0 0.7\nV2 2 0 -0.3\nR1 1 0 1k\nR2 2 0 1k\n"
    "E1 3 0 POLY(2) 1 0 2 0 0.1 1 2 0.5 -0.3 0.2\nR3 3 0 1k\nG1 0 4 POLY(3) 1 0 2 0 3 0 0 1m 2m 3m 1m 1m 1m 1m 1m 1m\n"
    "R4 4 0 1k\nF1 0 5 POLY(1) V1 1m 2\nR5 5 0 1k\nH1 6 0 POLY(2) V1 V2 0 100 200 10\nR6 6 0 1k\nD1 4 0 dsi" + _DIODES,
    "diode in a behavioural loop": "V1 1 0 1\nR1 1 2 1k\nD1 2 0 dsi\nE1 3 0 value={-5*v(2)}\nR3 3 2 10k" + _DIODES,
    "models in subcircuits": ".subckt stage in out vcc params: rc=4.7k\nQ1 out in e qloc\nRC vcc out {rc}\nRE e 0 470\n"
    ".model qloc NPN(IS=1e-16 BF={bf})\n.ends\n.param bf=150\nVCC vcc 0 12\nRB vcc b 470k\n"
    "X1 b c1 vcc stage\nX2 c1 c2 vcc stage rc=10k\nRL c2 0 100k\nD1 c2 0 dsi" + _DIODES,
    "temperature 75 C": "V1 1 0 5\nR1 1 2 1k\nD1 2 0 dsi\nVCC c 0 10\nRB c b 220k\nRC c o 2.2k\nQ1 o b 0 qn\n"
    "VDD d 0 5\nVG g 0 1.5\nRD d 3 5k\nM1 3 g 0 0 nm w=10u l=1u\nJ1 d 0 s jn\nRS s 0 1k\n.temp 75"
    + _DIODES
    + _BJTS
    + _MOS
    + _JFETS,
    "tnom and options": "V1 1 0 5\nR1 1 2 1k\nD1 2 0 dsi\nQ1 1 2 3 qn\nR3 3 0 1k\n.options tnom=35 gmin=1e-10"
    + _DIODES
    + _BJTS,
    "vendor models": "VCC vcc 0 9\nRB1 vcc b 33k\nRB2 b 0 4.7k\nRC vcc c 1k\nRE e 0 100\nQ1 c b e Q2N3904\nD1 c 0 D1N4148\n"
    ".MODEL Q2N3904 NPN(Is=6.734f Xti=3 Eg=1.11 Vaf=74.03 Bf=416.4 Ne=1.259 Ise=6.734f Ikf=66.78m Xtb=1.5 Br=.7371\n"
    "+ Nc=2 Isc=0 Ikr=0 Rc=1 Cjc=3.638p Mjc=.3085 Vjc=.75 Fc=.5 Cje=4.493p Mje=.2593 Vje=.75 Tr=239.5n Tf=301.2p\n"
    "+ Itf=.4 Vtf=4 Xtf=2 Rb=10)\n"
    ".model D1N4148 D(Is=2.52n Rs=.568 N=1.752 Cjo=4p M=.4 tt=20n Bv=100 Ibv=100u)",
    "two stage bjt amplifier with feedback": "VCC vcc 0 15\nR1 vcc b1 100k\nR2 b1 0 22k\nRC1 vcc c1 10k\nRE1 e1 0 2.2k\n"
    "Q1 c1 b1 e1 qn\nQ2 vcc c1 e2 qn\nRE2 e2 0 3.3k\nRF e2 e1 47k" + _BJTS,
}


def chain(stages: int) -> str:
    """``stages`` DC-coupled common-emitter stages: each collector drives the next base through 47k.

    A high-gain cascade whose bias settles stage by stage: plain Newton and
    the diagonal gmin stepping fail from 300 stages on, and ngspice 39 converges by stepping the
    devices' own GMIN (its "true gmin stepping").
    """
    cards = [f"A chain of {stages} DC-coupled common-emitter stages", "VCC vcc 0 12", "RIN vcc c0 100k"]
    for k in range(1, stages + 1):
        cards += [f"RX{k} c{k - 1} b{k} 47k", f"RB{k} b{k} 0 22k", f"RC{k} vcc c{k} 10k", f"RE{k} e{k} 0 1k",
                  f"Q{k} c{k} b{k} e{k} qn"]  # fmt: skip
    cards += [".model qn NPN(IS=1f BF=120 VAF=60 RB=50 RC=2 RE=0.5 CJE=2p CJC=1p)", ".op", ".end"]
    return "\n".join(cards) + "\n"


#: two cross-coupled BJTs: two stable states and a metastable one; ``{off1}``/``{off2}`` mark Q1/Q2 OFF
FLIPFLOP = """bistable flip-flop
VCC vcc 0 5
RC1 vcc c1 1k
RC2 vcc c2 1k
R1 c1 b2 10k
R2 c2 b1 10k
Q1 c1 b1 0 qn {off1}
Q2 c2 b2 0 qn {off2}
.model qn NPN(IS=1e-16 BF=100)
"""
