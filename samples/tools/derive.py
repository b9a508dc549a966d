"""Hand derivations of every sample, written out in sympy, and the expect lines they give.

Each entry below is the derivation of DERIVATIONS.md in executable form: the
state equations written symbolically from KVL/KCL (component symbols first,
the sample's values substituted after), the transfer functions written *by
hand* in closed form (not computed from A, B, C, D), the DC operating point
and, for the discretization examples, the discrete models.  ``check()``
confirms the two hand derivations agree (C (sI - A)^-1 B + D == H(s));
``crosscheck.py`` then compares the expect lines against an independent MNA
solve and against ngspice.

    python samples/tools/derive.py            # consistency checks + print the expect lines
    python samples/tools/derive.py --write    # rewrite the '* expect' lines of samples/*.cir

Needs sympy (a tool of the samples, not a dependency of netc).
"""

from __future__ import annotations

import json
import os
import sys

import sympy as sp

s, z = sp.symbols("s z")
Rn = sp.Rational
E = sp.exp
HERE = os.path.dirname(os.path.abspath(__file__))
SAMPLES_DIR = os.path.dirname(HERE)

SAMPLES: dict[str, dict] = {}


def sample(name, **kw):
    SAMPLES[name] = kw


def M(rows):
    return sp.Matrix(rows)


def empty(r, c):
    return sp.zeros(r, c)


# ----------------------------------------------------------------------------- seed 000
# Exercise 6.1 (first system): CR high-pass, y across R.  C = 1u, R = 1k.
R_, C_, L_ = sp.symbols("R C L", positive=True)
v = {R_: 1000, C_: Rn(1, 10**6)}
sample(
    "s0_ex6_1a_cr_highpass",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(2)"],
    A=M([[-1 / (R_ * C_)]]).subs(v),
    B=M([[1 / (R_ * C_)]]).subs(v),
    C=M([[-1]]),
    D=M([[1]]),
    eliminated=[],
    tfs={("V1", "v(2)"): (s / (s + 1 / (R_ * C_))).subs(v)},
    op={"v(1)": 1, "v(2)": 0, "i(V1)": 0},
)

# Exercise 6.1 (second system): RL low-pass, y across R.  L = 10m, R = 100.
v = {R_: 100, L_: Rn(1, 100)}
sample(
    "s0_ex6_1b_rl_lowpass",
    states=["i_L1"],
    inputs=["V1"],
    outputs=["v(2)"],
    A=M([[-R_ / L_]]).subs(v),
    B=M([[1 / L_]]).subs(v),
    C=M([[R_]]).subs(v),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(2)"): ((R_ / L_) / (s + R_ / L_)).subs(v)},
    op={"v(2)": 1, "i(L1)": Rn(1, 100), "i(V1)": -Rn(1, 100)},
)

# Exercise 6.2 a) and b): the RC pair with RC = 1 (R = 1, C = 1), both outputs.
sample(
    "s0_ex6_2_rc_lowpass_highpass",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(2)", "v(1,2)"],
    A=M([[-1]]),
    B=M([[1]]),
    C=M([[1], [-1]]),
    D=M([[0], [1]]),
    eliminated=[],
    tfs={("V1", "v(2)"): 1 / (s + 1), ("V1", "v(1,2)"): s / (s + 1)},
)

# Exercise 6.3 a): V1 - R - L - R - C, y = R i + v_C.  R = 1, L = 1/2, C = 1/4.
v = {R_: 1, L_: Rn(1, 2), C_: Rn(1, 4)}
A63 = M([[-2 * R_ / L_, -1 / L_], [1 / C_, 0]])
B63 = M([[1 / L_], [0]])
sample(
    "s0_ex6_3a_rlrc_series",
    states=["i_L1", "v_C1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=A63.subs(v),
    B=B63.subs(v),
    C=M([[R_, 1]]).subs(v),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): ((s * R_ / L_ + 1 / (L_ * C_)) / (s**2 + s * 2 * R_ / L_ + 1 / (L_ * C_))).subs(v)},
)

# Exercise 6.3 b): V1 - R - C - R - L, y across R + L (D = 1).  Same values.
sample(
    "s0_ex6_3b_rcrl_feedthrough",
    states=["i_L1", "v_C1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=A63.subs(v),
    B=B63.subs(v),
    C=M([[-R_, -1]]).subs(v),
    D=M([[1]]),
    eliminated=[],
    tfs={("V1", "v(3)"): ((s**2 + s * R_ / L_) / (s**2 + s * 2 * R_ / L_ + 1 / (L_ * C_))).subs(v)},
)

# Exercise 6.3 c) ("b)" in the notes): RC-CR ladder, R = 1k, C = 1u (1/RC = 1000).
a = sp.Symbol("a", positive=True)  # a = 1/RC
sample(
    "s0_ex6_3c_rc_cr_ladder",
    states=["v_C1", "v_C2"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=M([[-2 * a, a], [a, -a]]).subs(a, 1000),
    B=M([[a], [0]]).subs(a, 1000),
    C=M([[1, -1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): (a * s / (s**2 + 3 * a * s + a**2)).subs(a, 1000)},
)

# ----------------------------------------------------------------------------- seed 001
# Unnumbered RLC exercise: A = [[-25,-5],[1,-2]], B = [10, 0].  Reconstructed as
# V1 - R1 - node2 { C || R2, and L + R3 }:  1/C = 5, 1/L = 1, R3/L = 2,
# 1/(R1 C) = 10, (1/R1 + 1/R2)/C = 25  =>  C = 0.2, L = 1, R3 = 2, R1 = 0.5, R2 = 1/3.
R1, R2, R3 = sp.symbols("R1 R2 R3", positive=True)
v = {R1: Rn(1, 2), R2: Rn(1, 3), R3: 2, C_: Rn(1, 5), L_: 1}
A3r = M([[-(1 / R1 + 1 / R2) / C_, -1 / C_], [1 / L_, -R3 / L_]])
B3r = M([[1 / (R1 * C_)], [0]])
det3 = s**2 + ((1 / R1 + 1 / R2) / C_ + R3 / L_) * s + ((1 / R1 + 1 / R2) * R3 + 1) / (L_ * C_)
sample(
    "s1_unnumbered_rlc",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["v(2)", "i(L1)"],
    A=A3r.subs(v),
    B=B3r.subs(v),
    C=sp.eye(2),
    D=M([[0], [0]]),
    eliminated=[],
    tfs={
        ("V1", "v(2)"): ((s + R3 / L_) / (R1 * C_) / det3).subs(v),
        ("V1", "i(L1)"): (1 / (R1 * L_ * C_) / det3).subs(v),
    },
    op={"v(2)": Rn(4, 11), "v(3)": Rn(4, 11), "i(L1)": Rn(2, 11), "i(V1)": -Rn(14, 11)},
)

# Example 1.4: RC, y = voltage on the resistor.  R = 2k, C = 1u (tau = 2 ms).
tau = Rn(2, 1000)
sample(
    "s1_ex1_4_rc_resistor_voltage",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(1,2)"],
    A=M([[-1 / tau]]),
    B=M([[1 / tau]]),
    C=M([[-1]]),
    D=M([[1]]),
    eliminated=[],
    tfs={("V1", "v(1,2)"): s / (s + 1 / tau)},
)

# Example 1.5: V1 - L - node { C || R }, y = i(R).  R = 2, L = 1/2, C = 1/4.
v = {R_: 2, L_: Rn(1, 2), C_: Rn(1, 4)}
sample(
    "s1_ex1_5_rlc_resistor_current",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["i(R1)"],
    A=M([[-1 / (R_ * C_), 1 / C_], [-1 / L_, 0]]).subs(v),
    B=M([[0], [1 / L_]]).subs(v),
    C=M([[1 / R_, 0]]).subs(v),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "i(R1)"): ((1 / (R_ * L_ * C_)) / (s**2 + s / (R_ * C_) + 1 / (L_ * C_))).subs(v)},
    op={"v(2)": 1, "i(R1)": Rn(1, 2), "i(L1)": Rn(1, 2), "i(V1)": -Rn(1, 2)},
)

# Example 1.6: the lightning-surge generator, no inputs, C2 charged (IC=1).
C1s, C2s, Ls, R1s, R2s = sp.symbols("C1 C2 L R1 R2", positive=True)
Alight = M([[0, 0, 1 / C1s], [0, -1 / (R2s * C2s), -1 / C2s], [-1 / Ls, 1 / Ls, -R1s / Ls]])
char_light = (
    s**3
    + (R1s / Ls + 1 / (R2s * C2s)) * s**2
    + (1 / (Ls * C1s) + (1 / (Ls * C2s)) * (1 + R1s / R2s)) * s
    + 1 / (Ls * C1s * R2s * C2s)
)
v_typ = {C1s: Rn(1, 10**9), C2s: Rn(6, 10**7), R1s: 350, R2s: 115, Ls: Rn(2, 10**4)}
v_one = {C1s: 1, C2s: 1, R1s: 1, R2s: 1, Ls: 1}
for name, vals in (("s1_ex1_6_lightning_surge", v_typ), ("s1_ex1_6_lightning_surge_unit", v_one)):
    sample(
        name,
        states=["v_C1", "v_C2", "i_L1"],
        inputs=[],
        outputs=["v(3)"],
        A=Alight.subs(vals),
        B=empty(3, 0),
        C=M([[1, 0, 0]]),
        D=empty(1, 0),
        x0=[0, 1, 0],
        eliminated=[],
        charpoly=char_light.subs(vals),
    )

# Example 1.8: y'' + 2y' + y = x with two integrators and an inverter (RC = 1 s).
sample(
    "s1_ex1_8_integrator_realization",
    states=["v_C1", "v_C2"],
    inputs=["V1"],
    outputs=["v(o2)"],
    A=M([[-2, 1], [-1, 0]]),
    B=M([[-1], [0]]),
    C=M([[0, 1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(o2)"): 1 / (s**2 + 2 * s + 1)},
    op={"v(o1)": 0, "v(o2)": 1, "v(o3)": -1, "v(n1)": 0},
)

# Example 1.11: RRLC.  v1 = v_C, v2 = i_L, y = i(R2).
v_rrlc = {R1: 1, R2: 2, C_: Rn(1, 4), L_: 1}
Arr = M([[-(1 / (R1 * C_) + 1 / (R2 * C_)), 1 / C_], [-1 / L_, 0]])
Brr = M([[1 / (R2 * C_)], [1 / L_]])
Hrr = ((1 / R2) * s * (s + 1 / (R1 * C_))) / (s**2 + (1 / (R1 * C_) + 1 / (R2 * C_)) * s + 1 / (L_ * C_))
sample(
    "s1_ex1_11_rrlc",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["i(R2)"],
    A=Arr.subs(v_rrlc),
    B=Brr.subs(v_rrlc),
    C=M([[-1 / R2, 0]]).subs(v_rrlc),
    D=M([[1 / R2]]).subs(v_rrlc),
    eliminated=[],
    tfs={("V1", "i(R2)"): Hrr.subs(v_rrlc)},
    op={"v(2)": 1, "i(R2)": 0, "i(L1)": 1, "i(V1)": -1},
)
v_rrlc2 = {R1: 1, R2: 2, C_: Rn(1, 2), L_: 1}
sample(
    "s1_ex1_11_rrlc_cancellation",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["i(R2)"],
    A=Arr.subs(v_rrlc2),
    B=Brr.subs(v_rrlc2),
    C=M([[-1 / R2, 0]]).subs(v_rrlc2),
    D=M([[1 / R2]]).subs(v_rrlc2),
    eliminated=[],
    tfs={("V1", "i(R2)"): Hrr.subs(v_rrlc2)},
)

# ----------------------------------------------------------------------------- seed 002
# Example 1.1: RC loop, hall sensor y = alpha i.  R = 1k, C = 100u, alpha = 500 V/A.
al = 500
sample(
    "s2_ex1_1_rc_hall_sensor",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=M([[-10]]),
    B=M([[10]]),
    C=M([[-Rn(al, 1000)]]),
    D=M([[Rn(al, 1000)]]),
    eliminated=[],
    tfs={("V1", "v(3)"): Rn(al, 1000) * s / (s + 10)},
    op={"v(3)": 0, "v(2)": 1, "i(V1)": 0},
)

# Example 1.2: DC motor as a circuit analogue.  Ra = 2, La = 1/2, Ke = Kt = 1/10,
# J = 1/50 (capacitor), B = 1/5 (conductance, Rb = 5).
Ra, La, Ke, Kt, J, Bf = sp.symbols("Ra La Ke Kt J B", positive=True)
vm = {Ra: 2, La: Rn(1, 2), Ke: Rn(1, 10), Kt: Rn(1, 10), J: Rn(1, 50), Bf: Rn(1, 5)}
a1 = (Ra * J + La * Bf) / (La * J)
a2 = (Ra * Bf + Kt * Ke) / (La * J)
b0 = Kt / (La * J)
sample(
    "s2_ex1_2_dc_motor",
    states=["i_La", "v_Cj"],
    inputs=["Va"],
    outputs=["v(w)", "i(La)"],
    A=M([[-Ra / La, -Ke / La], [Kt / J, -Bf / J]]).subs(vm),
    B=M([[1 / La], [0]]).subs(vm),
    C=M([[0, 1], [1, 0]]),
    D=M([[0], [0]]),
    eliminated=[],
    tfs={
        ("Va", "v(w)"): (b0 / (s**2 + a1 * s + a2)).subs(vm),
        ("Va", "i(La)"): ((J * s + Bf) / (La * J) / (s**2 + a1 * s + a2)).subs(vm),
    },
    op={"v(w)": Rn(10, 41), "i(La)": Rn(20, 41)},
)

# Example 1.8: the three-resistor RLC, R1 = R2 = R3 = 1, L = 1, C = 1.
v = {R1: 1, R2: 1, R3: 1, C_: 1, L_: 1}
sample(
    "s2_ex1_8_three_resistor_rlc",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=A3r.subs(v),
    B=B3r.subs(v),
    C=M([[0, R3]]).subs(v),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): (R3 / (R1 * L_ * C_) / det3).subs(v)},
    op={"v(2)": Rn(1, 3), "v(3)": Rn(1, 3), "i(L1)": Rn(1, 3), "i(V1)": -Rn(2, 3)},
)

# Example 1.15: electric oven, thermal analogue.  C = 1000 J/degC, R = 0.05 degC/W.
sample(
    "s2_ex1_15_thermal_oven",
    states=["v_C1"],
    inputs=["I1"],
    outputs=["v(temp)"],
    A=M([[-Rn(1, 50)]]),
    B=M([[Rn(1, 1000)]]),
    C=M([[1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("I1", "v(temp)"): Rn(1, 20) / (50 * s + 1)},
    op={"v(temp)": 100},
)

# Example 2.2: the controller 10(s + 0.5)/(s + 0.1), as a non-inverting op-amp stage.
Gc = 10 * (s + Rn(1, 2)) / (s + Rn(1, 10))


def lag_discrete(Ts):
    """The five discretizations of Example 2.2 by hand, as G(z)."""
    a, b = E(-Rn(1, 10) * Ts), E(-Rn(1, 2) * Ts)
    out = {
        "forward_euler": Gc.subs(s, (z - 1) / Ts),
        "backward_euler": Gc.subs(s, (z - 1) / (Ts * z)),
        "tustin": Gc.subs(s, 2 * (z - 1) / (Ts * (z + 1))),
        # matched: zero e^{-0.5 Ts}, pole e^{-0.1 Ts}, gain from G(0) = G_D(1) = 50
        "matched": 50 * (1 - a) / (1 - b) * (z - b) / (z - a),
        # zoh: G = 10 + 4/(s + 0.1) -> 10 + 40 (1 - a)/(z - a)
        "zoh": 10 + 40 * (1 - a) / (z - a),
    }
    return out


c2d_lag = []
for Ts in (1, 4):
    for method, Gz in lag_discrete(Ts).items():
        c2d_lag.append(("V1", "v(out)", method, Ts, Gz))
sample(
    "s2_ex2_2_lag_controller",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(out)"],
    A=M([[-Rn(1, 10)]]),
    B=M([[-4]]),
    C=M([[-1]]),
    D=M([[10]]),
    eliminated=[],
    tfs={("V1", "v(out)"): Gc},
    op={"v(out)": 50, "v(fb)": 1, "v(mid)": 10, "i(V1)": 0},
    c2d_tf=c2d_lag,
)

# Example 2.3: y'' + 3y' + 2y = u as a circuit whose states are exactly x1 = y, x2 = y'.
A23 = M([[0, 1], [-2, -3]])
B23 = M([[0], [1]])
T = sp.Symbol("T", positive=True)
Phi = M([[2 * E(-T) - E(-2 * T), E(-T) - E(-2 * T)], [-2 * E(-T) + 2 * E(-2 * T), -E(-T) + 2 * E(-2 * T)]])
Hd = M([[Rn(1, 2) - E(-T) + E(-2 * T) / 2], [E(-T) - E(-2 * T)]])
ea, eb = E(-1), E(-2)
Gz23 = ((Rn(1, 2) - ea + eb / 2) * z + (ea / 2 - eb + ea * eb / 2)) / ((z - ea) * (z - eb))
sample(
    "s2_ex2_3_second_order_zoh",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=A23,
    B=B23,
    C=M([[1, 0]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): 1 / (s**2 + 3 * s + 2)},
    op={"v(3)": Rn(1, 2), "i(L1)": 0, "i(V1)": -Rn(1, 6)},
    c2d=[("zoh", 1, Phi.subs(T, 1), Hd.subs(T, 1))],
    c2d_tf=[("V1", "v(3)", "zoh", 1, Gz23)],
)

# ----------------------------------------------------------------------------- course circuits
sample(
    "course_series_rlc_ic_vc",
    states=["v_C1", "i_L1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=M([[0, 2], [-1, -3]]),
    B=M([[0], [1]]),
    C=M([[1, 0]]),
    D=M([[0]]),
    x0=[2, 0],
    eliminated=[],
    tfs={("V1", "v(3)"): 2 / (s**2 + 3 * s + 2)},
)
sample(
    "course_series_rlc_ic_current",
    states=["i_L1", "v_C1"],
    inputs=["V1"],
    outputs=["i(L1)"],
    A=M([[-3, -1], [2, 0]]),
    B=M([[1], [0]]),
    C=M([[1, 0]]),
    D=M([[0]]),
    x0=[0, 2],
    eliminated=[],
    tfs={("V1", "i(L1)"): s / (s**2 + 3 * s + 2)},
)
sample(
    "course_critically_damped_rlc",
    states=["i_L1", "v_C1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=M([[-4, -1], [4, 0]]),
    B=M([[1], [0]]),
    C=M([[0, 1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): 4 / (s + 2) ** 2},
)
sample(
    "course_first_order_step_rc",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(2)"],
    A=M([[-1000]]),
    B=M([[1000]]),
    C=M([[1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(2)"): 1000 / (s + 1000)},
)
v = {R_: 10, L_: Rn(1, 100), C_: Rn(1, 10**4)}
sample(
    "course_second_order_step_rlc",
    states=["i_L1", "v_C1"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=M([[-R_ / L_, -1 / L_], [1 / C_, 0]]).subs(v),
    B=M([[1 / L_], [0]]).subs(v),
    C=M([[0, 1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): ((1 / (L_ * C_)) / (s**2 + R_ / L_ * s + 1 / (L_ * C_))).subs(v)},
)
v = {R_: 50, L_: Rn(1, 100), C_: Rn(1, 10**4)}
Zpar = ((s / C_) / (s**2 + s / (R_ * C_) + 1 / (L_ * C_))).subs(v)
sample(
    "course_parallel_rlc",
    states=["v_C1", "i_L1"],
    inputs=["I1"],
    outputs=["v(1)", "i(L1)"],
    A=M([[-1 / (R_ * C_), -1 / C_], [1 / L_, 0]]).subs(v),
    B=M([[1 / C_], [0]]).subs(v),
    C=sp.eye(2),
    D=M([[0], [0]]),
    eliminated=[],
    tfs={("I1", "v(1)"): Zpar, ("I1", "i(L1)"): ((1 / (L_ * C_)) / (s**2 + s / (R_ * C_) + 1 / (L_ * C_))).subs(v)},
    imps={("1", "0"): Zpar},
    op={"v(1)": 0, "i(L1)": Rn(1, 1000)},
)

# ----------------------------------------------------------------------------- op-amp circuits
sample(
    "opamp_inverting",
    states=[],
    inputs=["V1"],
    outputs=["v(out)"],
    A=empty(0, 0),
    B=empty(0, 1),
    C=empty(1, 0),
    D=M([[-10]]),
    eliminated=[],
    tfs={("V1", "v(out)"): sp.Integer(-10)},
    op={"v(out)": -10, "v(n)": 0, "v(in)": 1, "i(V1)": -Rn(1, 1000)},
)
sample(
    "opamp_noninverting",
    states=[],
    inputs=["V1"],
    outputs=["v(out)"],
    A=empty(0, 0),
    B=empty(0, 1),
    C=empty(1, 0),
    D=M([[10]]),
    eliminated=[],
    tfs={("V1", "v(out)"): sp.Integer(10)},
    op={"v(out)": 5, "v(n)": Rn(1, 2), "i(V1)": 0},
)
sample(
    "opamp_integrator",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(out)"],
    A=M([[0]]),
    B=M([[-1000]]),
    C=M([[1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(out)"): -1000 / s},
)
sample(
    "opamp_summer",
    states=[],
    inputs=["V1", "V2"],
    outputs=["v(out)"],
    A=empty(0, 0),
    B=empty(0, 2),
    C=empty(1, 0),
    D=M([[-1, -Rn(1, 2)]]),
    eliminated=[],
    tfs={("V1", "v(out)"): sp.Integer(-1), ("V2", "v(out)"): -Rn(1, 2)},
    op={"v(out)": -2, "v(n)": 0, "i(V1)": -Rn(1, 10**4), "i(V2)": -Rn(1, 10**4)},
)
Rk1, Rk2, Ck1, Ck2 = 10**4, 10**4, Rn(2, 10**8), Rn(1, 10**8)
sample(
    "opamp_sallen_key_lowpass",
    states=["v_C1", "v_C2"],
    inputs=["V1"],
    outputs=["v(out)"],
    A=M([[-(Rn(1, Rk1) + Rn(1, Rk2)) / Ck1, -1 / (Rk1 * Ck1)], [1 / (Rk2 * Ck2), 0]]),
    B=M([[1 / (Rk1 * Ck1)], [0]]),
    C=M([[0, 1]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(out)"): 1 / (Rk1 * Rk2 * Ck1 * Ck2 * s**2 + Ck2 * (Rk1 + Rk2) * s + 1)},
    op={"v(out)": 1, "v(a)": 1, "v(b)": 1, "i(V1)": 0},
)
# MFB band-pass: R1 in-a, R3 a-0, C1 a-n, C2 a-out, R2 n-out; op-amp + at ground, - at n.
r1, r2, r3, c1, c2, A0 = sp.symbols("r1 r2 r3 c1 c2 A0", positive=True)
vmfb = {r1: 10**4, r2: 10**5, r3: 10**4, c1: Rn(1, 10**8), c2: Rn(1, 10**8)}


def mfb(gain):
    # states x1 = v(a) - v(n) (C1), x2 = v(a) - v(out) (C2); v(out) - v(n) = x1 - x2.
    x1, x2, u = sp.symbols("x1 x2 u")
    vn = 0 if gain is None else -(x1 - x2) / (1 + gain)
    va = x1 + vn
    vout = va - x2
    dx1 = -(x1 - x2) / (r2 * c1)  # KCL at n: C1 x1' = (v(out) - v(n))/R2
    dx2 = ((u - va) / r1 - va / r3 - c1 * dx1) / c2  # KCL at a
    A = M([[sp.diff(dx1, x1), sp.diff(dx1, x2)], [sp.diff(dx2, x1), sp.diff(dx2, x2)]])
    B = M([[sp.diff(dx1, u)], [sp.diff(dx2, u)]])
    Cm = M([[sp.diff(vout, x1), sp.diff(vout, x2)]])
    return A, B, Cm


A_m, B_m, C_m = mfb(None)
H_mfb = -(s / (r1 * c1)) / (s**2 + s * (c1 + c2) / (r2 * c1 * c2) + (1 / r1 + 1 / r3) / (r2 * c1 * c2))
sample(
    "opamp_mfb_bandpass",
    states=["v_C1", "v_C2"],
    inputs=["V1"],
    outputs=["v(out)"],
    A=A_m.subs(vmfb),
    B=B_m.subs(vmfb),
    C=C_m.subs(vmfb),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(out)"): H_mfb.subs(vmfb)},
    op={"v(out)": 0, "v(a)": Rn(1, 2), "i(V1)": -Rn(1, 2 * 10**4)},
)
A_f, B_f, C_f = mfb(A0)
# finite gain by hand: H = -(A0/(1+A0)) (s/(r1 c1)) / (s^2 + s[(c1+c2)/(r2 c1 c2) + G/((1+A0) c2)] + G/(r2 c1 c2))
Gsum = 1 / r1 + 1 / r3
H_mfb_f = (
    -(A0 / (1 + A0))
    * (s / (r1 * c1))
    / (s**2 + s * ((c1 + c2) / (r2 * c1 * c2) + Gsum / ((1 + A0) * c2)) + Gsum / (r2 * c1 * c2))
)
vmfb_f = dict(vmfb)
vmfb_f[A0] = 1000
sample(
    "opamp_mfb_bandpass_finite_gain",
    states=["v_C1", "v_C2"],
    inputs=["V1"],
    outputs=["v(out)"],
    A=A_f.subs(vmfb_f),
    B=B_f.subs(vmfb_f),
    C=C_f.subs(vmfb_f),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(out)"): H_mfb_f.subs(vmfb_f)},
)

# ----------------------------------------------------------------------------- degenerate circuits
sample(
    "degenerate_cap_across_source",
    states=["v_C2"],
    inputs=["V1"],
    outputs=["v(2)"],
    A=M([[-1000]]),
    B=M([[1000]]),
    C=M([[1]]),
    D=M([[0]]),
    eliminated=["C1"],
    tfs={
        ("V1", "v(2)"): 1000 / (s + 1000),
        ("V1", "i(C1)"): Rn(2, 10**6) * s,
        ("V1", "i(V1)"): -(Rn(2, 10**6) * s + Rn(1, 10**6) * s / (1 + s / 1000)),
    },
    op={"v(1)": 1, "v(2)": 1, "i(V1)": 0},
    rejected=["i(C1)", "i(V1)"],
)
sample(
    "degenerate_parallel_capacitors",
    states=["v_C1"],
    inputs=["V1"],
    outputs=["v(2)", "i(C2)"],
    A=M([[-250]]),
    B=M([[250]]),
    C=M([[1], [-Rn(3, 4000)]]),
    D=M([[0], [Rn(3, 4000)]]),
    eliminated=["C2"],
    tfs={("V1", "v(2)"): 250 / (s + 250), ("V1", "i(C2)"): Rn(3, 4000) * s / (s + 250)},
    op={"v(2)": 1, "i(V1)": 0},
)
kk = Rn(1000, 3)
sample(
    "degenerate_capacitor_loop",
    states=["v_C1", "v_C2"],
    inputs=["V1"],
    outputs=["v(3)", "i(C3)"],
    A=M([[-1000, kk], [0, -kk]]),
    B=M([[2 * kk], [kk]]),
    C=M([[1, -1], [-Rn(1, 1000), Rn(2, 3000)]]),
    D=M([[0], [Rn(1, 3000)]]),
    eliminated=["C3"],
    tfs={
        ("V1", "v(3)"): kk * s / ((s + 1000) * (s + kk)),
        ("V1", "i(C3)"): Rn(1, 3000) * s**2 / ((s + 1000) * (s + kk)),
    },
    op={"v(2)": 1, "v(3)": 0, "i(V1)": 0},
)
sample(
    "degenerate_series_inductors",
    states=["i_L1"],
    inputs=["V1"],
    outputs=["v(2)", "v(3)"],
    A=M([[-25000]]),
    B=M([[250]]),
    C=M([[25], [100]]),
    D=M([[Rn(3, 4)], [0]]),
    eliminated=["L2"],
    tfs={("V1", "v(3)"): 25000 / (s + 25000), ("V1", "v(2)"): (Rn(3, 4) * s + 25000) / (s + 25000)},
    op={"v(2)": 1, "v(3)": 1, "i(L1)": Rn(1, 100), "i(V1)": -Rn(1, 100)},
)
Zcs = Rn(1, 1000) * s + 1000 / (1 + s / 1000)
sample(
    "degenerate_current_source_inductor",
    states=["v_C1"],
    inputs=["I1"],
    outputs=["v(2)"],
    A=M([[-1000]]),
    B=M([[10**6]]),
    C=M([[1]]),
    D=M([[0]]),
    eliminated=["L1"],
    tfs={("I1", "v(2)"): 10**6 / (s + 1000), ("I1", "v(1)"): Zcs},
    imps={("1", "0"): Zcs},
    op={"v(1)": 1, "v(2)": 1, "i(L1)": Rn(1, 1000)},
    rejected=["v(1)"],
)
Zser = 3 + s + 2 / s
sample(
    "degenerate_current_driven_series_rlc",
    states=["v_C1"],
    inputs=["I1"],
    outputs=["v(3)"],
    A=M([[0]]),
    B=M([[2]]),
    C=M([[1]]),
    D=M([[0]]),
    eliminated=["L1"],
    tfs={("I1", "v(3)"): 2 / s, ("I1", "v(1)"): Zser},
    imps={("1", "0"): Zser, ("2", "0"): s + 2 / s},
    rejected=["v(1)", "v(2)"],
)
sample(
    "degenerate_capacitive_divider",
    states=["v_C1"],
    inputs=["V1"],
    eliminated=["C2"],
    tfs={("V1", "v(2)"): Rn(1, 4) * s / (s + 250)},
    poles=[-250],
)
# Coupled inductors, k = 1/2: L1 = 1m, L2 = 4m, M = 1m, R1 = 10, R2 = 100.
Lm = M([[Rn(1, 1000), Rn(1, 1000)], [Rn(1, 1000), Rn(4, 1000)]])
Linv = Lm.inv()
Ak = Linv * M([[-10, 0], [0, -100]])
Bk = Linv * M([[1], [0]])
l1, l2, mm, rr1, rr2 = Rn(1, 1000), Rn(4, 1000), Rn(1, 1000), 10, 100
# by hand: V3/U = s M R2 / (s^2 (L1 L2 - M^2) + s (L1 R2 + L2 R1) + R1 R2)
Hk = s * mm * rr2 / (s**2 * (l1 * l2 - mm**2) + s * (l1 * rr2 + l2 * rr1) + rr1 * rr2)
sample(
    "degenerate_coupled_inductors",
    states=["i_L1", "i_L2"],
    inputs=["V1"],
    outputs=["v(3)"],
    A=Ak,
    B=Bk,
    C=M([[0, -100]]),
    D=M([[0]]),
    eliminated=[],
    tfs={("V1", "v(3)"): Hk},
    op={"v(2)": 0, "v(3)": 0, "i(L1)": Rn(1, 10), "i(L2)": 0, "i(V1)": -Rn(1, 10)},
)
# k = 1: L1 L2 - M^2 = 0, the order drops to one.
mm1 = Rn(2, 1000)
Hk1 = s * mm1 * rr2 / (s * (l1 * rr2 + l2 * rr1) + rr1 * rr2)
sample(
    "degenerate_coupled_inductors_k1",
    inputs=["V1"],
    tfs={("V1", "v(3)"): Hk1},
    poles=[-Rn(50000, 7)],
)


# ============================================================================ machinery


def tf_coeffs(expr, var=s):
    num, den = sp.fraction(sp.cancel(sp.together(sp.nsimplify(expr) if False else expr)))
    pn, pd = sp.Poly(sp.expand(num), var), sp.Poly(sp.expand(den), var)
    lc = pd.LC()
    return [sp.nsimplify(c / lc) if c.is_rational else c / lc for c in pn.all_coeffs()], [
        c / lc for c in pd.all_coeffs()
    ]


def roots(coeffs):
    """Roots as sorted [re, im] pairs: exact (with multiplicity) for rational coefficients."""
    if len(coeffs) <= 1:
        return []
    if all(sp.nsimplify(c).is_rational for c in coeffs) and all(c.is_rational for c in map(sp.sympify, coeffs)):
        rs = [sp.N(r, 40) for r in sp.Poly(coeffs, s).all_roots()]
    else:
        rs = sp.Poly([sp.N(c, 50) for c in coeffs], s).nroots(n=30, maxsteps=200)
    return sorted(([float(sp.re(r)), float(sp.im(r))] for r in rs), key=lambda t: (t[0], t[1]))


def f(x):
    return float(sp.N(x, 40))


def mat(Mx):
    return [[f(x) for x in Mx.row(i)] for i in range(Mx.rows)] if Mx.cols else [[] for _ in range(Mx.rows)]


def natural_poles(d):
    if "poles" in d:
        return sorted(([f(sp.re(p)), f(sp.im(p))] for p in d["poles"]), key=lambda t: (t[0], t[1]))
    if "charpoly" in d:
        return roots(sp.Poly(d["charpoly"], s).all_coeffs())
    A = d.get("A")
    if A is None or A.rows == 0:
        return None
    return roots(sp.Poly(A.charpoly(s).as_expr(), s).all_coeffs())


def check(name, d):
    """The two hand derivations agree; returns a list of problems."""
    problems = []
    A, B, C, D = (d.get(k) for k in "ABCD")
    if A is not None and A.rows:
        H = C * (s * sp.eye(A.rows) - A).inv() * B + D
        for (src, sig), expr in d.get("tfs", {}).items():
            if sig in d["outputs"]:
                i, j = d["outputs"].index(sig), d["inputs"].index(src)
                if sp.simplify(sp.cancel(H[i, j] - expr)) != 0:
                    problems.append(
                        f"{name}: C(sI-A)^-1B+D != hand H for {src}->{sig}: {sp.cancel(H[i, j])} vs {sp.cancel(expr)}"
                    )
        if "charpoly" in d:
            if sp.simplify(A.charpoly(s).as_expr() - d["charpoly"]) != 0:
                problems.append(f"{name}: det(sI - A) != the notes' characteristic polynomial")
    elif A is not None and D is not None:
        for (src, sig), expr in d.get("tfs", {}).items():
            if sig in d["outputs"]:
                if sp.simplify(D[d["outputs"].index(sig), d["inputs"].index(src)] - expr) != 0:
                    problems.append(f"{name}: D != H for {src}->{sig}")
    # d["c2d_tf"] is cross-checked numerically against scipy in crosscheck.py
    for _method, Ts, F, G in d.get("c2d", []):
        aug = sp.zeros(A.rows + B.cols, A.rows + B.cols)
        aug[: A.rows, : A.rows] = A * Ts
        aug[: A.rows, A.rows :] = B * Ts
        ex = aug.exp()
        if sp.simplify(ex[: A.rows, : A.rows] - F) != sp.zeros(*F.shape):
            problems.append(f"{name}: exp(A Ts) != the hand Phi(Ts)")
        if sp.simplify(ex[: A.rows, A.rows :] - G) != sp.zeros(*G.shape):
            problems.append(f"{name}: the hand H(Ts) != int exp(A t) dt B")
    return problems


def expect_lines(d):
    out = []
    j = lambda x: json.dumps(x)  # noqa: E731
    if "states" in d:
        out.append(f"* expect states: {j(d['states'])}")
    if "inputs" in d:
        out.append(f"* expect inputs: {j(d['inputs'])}")
    if "outputs" in d:
        out.append(f"* expect outputs: {j(d['outputs'])}")
    for k in "ABCD":
        if d.get(k) is not None:
            out.append(f"* expect {k}: {j(mat(d[k]))}")
    if "x0" in d:
        out.append(f"* expect x0: {j([f(x) for x in d['x0']])}")
    if "eliminated" in d:
        out.append(f"* expect eliminated: {j(d['eliminated'])}")
    poles = natural_poles(d)
    if poles is not None:
        out.append(f"* expect poles: {j(poles)}")
    for (src, sig), expr in d.get("tfs", {}).items():
        num, den = tf_coeffs(expr)
        obj = {"num": [f(c) for c in num], "den": [f(c) for c in den]}
        if len(den) > 1:
            obj["poles"] = roots(den)
        if len(num) > 1:
            obj["zeros"] = roots(num)
        out.append(f"* expect tf {src} {sig}: {j(obj)}")
    for (n1, n2), expr in d.get("imps", {}).items():
        num, den = tf_coeffs(expr)
        out.append(f"* expect impedance {n1} {n2}: {j({'num': [f(c) for c in num], 'den': [f(c) for c in den]})}")
    if "op" in d:
        out.append(f"* expect op: {j({k: f(x) for k, x in d['op'].items()})}")
    if "rejected" in d:
        out.append(f"* expect rejected: {j(d['rejected'])}")
    for method, Ts, F, G in d.get("c2d", []):
        out.append(f"* expect c2d {method} {float(Ts)!r}: {j({'F': mat(F), 'G': mat(G)})}")
    for src, sig, method, Ts, Gz in d.get("c2d_tf", []):
        num, den = tf_coeffs(Gz, z)
        obj = {"num": [f(c) for c in num], "den": [f(c) for c in den]}
        out.append(f"* expect c2d-tf {src} {sig} {method} {float(Ts)!r}: {j(obj)}")
    return out


def write(name, lines):
    path = os.path.join(SAMPLES_DIR, name + ".cir")
    with open(path) as fh:
        text = fh.read().splitlines()
    kept = [ln for ln in text if not ln.startswith("* expect ")]
    # the expect block goes right after the marker line
    marker = next(i for i, ln in enumerate(kept) if ln.startswith("* --- expectations"))
    new = kept[: marker + 1] + lines + kept[marker + 1 :]
    with open(path, "w") as fh:
        fh.write("\n".join(new) + "\n")


def main(argv):
    problems = []
    for name, d in SAMPLES.items():
        problems += check(name, d)
    for p in problems:
        print("PROBLEM:", p)
    for name, d in SAMPLES.items():
        lines = expect_lines(d)
        if "--write" in argv:
            write(name, lines)
        else:
            print(f"== {name}")
            print("\n".join(lines))
    print(f"{len(SAMPLES)} samples, {len(problems)} problems", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
