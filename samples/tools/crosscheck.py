"""Cross-check every sample's expect lines numerically, independently of netc.

For each samples/*.cir (parsed with the test suite's own expect-line parser):

1. MNA (``mini.py``, a separate textbook MNA solver): the expected (A, B, C, D)
   must reproduce the circuit exactly.  Test sources are injected at every state
   element (a current source across each capacitor, a series voltage source in
   each inductor); with T(s) the MNA transfer matrix from [inputs, injections] to
   the states, (sI - A) T(s) must be the same at every s and equal B in the input
   columns, and Y(s) - C T(s) must be constant and equal D.  That pins A, B, C, D
   down entry by entry (not only up to a change of state).
2. MNA: every tf / impedance line against the MNA solve at random complex s;
   every op line against the DC solve; poles against the finite generalized
   eigenvalues of the MNA pencil (G + s C).
3. ngspice: every tf and impedance line against an AC analysis at three
   frequencies (op-amp cards become E sources of gain 1e9), every op line
   against .op, and the closed-form time responses quoted in the headers against
   .tran.
4. c2d lines: the hand-derived discrete models against scipy's discretization of
   the expected continuous model, and the notes' printed numbers against both.

    python samples/tools/crosscheck.py           # prints one line per check, exit 1 on failure
"""

from __future__ import annotations

import importlib.util
import math
import os
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import mini  # noqa: E402

spec = importlib.util.spec_from_file_location("sample_expectations", os.path.join(ROOT, "tests", "test_samples.py"))
T = importlib.util.module_from_spec(spec)
sys.modules["sample_expectations"] = T
spec.loader.exec_module(T)

FAILURES = []
COUNT = {"ok": 0}


def report(ok, sample, what, detail=""):
    if ok:
        COUNT["ok"] += 1
        print(f"  ok   {sample:40s} {what} {detail}")
    else:
        FAILURES.append((sample, what, detail))
        print(f"  FAIL {sample:40s} {what} {detail}")


def close(a, b, rtol, atol=0.0):
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    return bool(np.all(np.abs(a - b) <= atol + rtol * np.abs(b)))


def relerr(a, b):
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300))) if a.size else 0.0


def H(rational, s):
    return np.polyval(rational["num"], s) / np.polyval(rational["den"], s)


def scale_of(sample):
    rs = []
    for e in sample.expectations:
        if e.kind == "poles":
            rs += [abs(p) for p in e.value]
        if e.kind in ("tf", "impedance"):
            for key in ("num", "den"):
                if len(e.value[key]) > 1:
                    rs += list(np.abs(np.roots(e.value[key])))
    rs = [r for r in rs if r > 0]
    if not rs:
        # no finite non-zero root (K/s^k): use the frequency where |H| = 1
        for e in sample.expectations:
            if e.kind == "tf" and len(e.value["den"]) > len(e.value["num"]):
                k = len(e.value["den"]) - len(e.value["num"])
                rs.append(abs(e.value["num"][-1] / e.value["den"][len(e.value["num"]) - 1]) ** (1.0 / k))
    return max(rs) if rs else 1.0


def test_points(sample, k=3):
    rng = np.random.default_rng(abs(hash(sample.name)) % 2**32)
    rho = scale_of(sample)
    return [rho * complex(rng.uniform(-0.5, 0.5), rng.uniform(0.3, 2.0)) for _ in range(k)]


def matrices(sample):
    n = len(sample.get("states", []))
    m = len(sample.get("inputs", []))
    p = len(sample.get("outputs", []))
    out = {}
    for key, shape in {"A": (n, n), "B": (n, m), "C": (p, n), "D": (p, m)}.items():
        v = np.asarray(sample.get(key), dtype=float)
        out[key] = np.zeros(shape) if v.size == 0 else v.reshape(shape)
    return out


# ----------------------------------------------------------------------------- 1. realization vs MNA


def check_realization(sample, net):
    if sample.get("A") is None:
        return
    M = matrices(sample)
    states, outputs, n, m = (
        sample.get("states"),
        sample.get("outputs"),
        len(sample.get("states")),
        len(sample.get("inputs")),
    )
    assert [e.name for e in net.sources] == sample.get("inputs"), "inputs are the sources in netlist order"
    extra = [("C" if st.startswith("v_") else "L", st.split("_", 1)[1]) for st in states]
    mna = mini.MNA(net, extra=extra)
    Ks, Ls, mags = [], [], []
    for s in test_points(sample):
        Z = mna.solve(s)
        Tm = np.array([mna.state(Z, s, st) for st in states]).reshape(n, m + n)
        Y = np.array([mna.signal(Z, s, o) for o in outputs]).reshape(len(outputs), m + n)
        Ks.append((s * np.eye(n) - M["A"]) @ Tm)
        Ls.append(Y - M["C"] @ Tm)
        mags.append(max([1.0] + [float(np.max(np.abs(x))) for x in (Y, M["C"] @ Tm, s * Tm, M["A"] @ Tm) if x.size]))
    Bscale = max(mags)
    const = all(close(K, Ks[0], 1e-9, 1e-12 * Bscale) for K in Ks)
    b_ok = close(Ks[0][:, :m], M["B"], 1e-9, 1e-12 * Bscale)
    rank = np.linalg.matrix_rank(Ks[0][:, m:]) if n else 0
    report(
        const and b_ok and rank == n,
        sample.name,
        "A,B vs MNA",
        f"(sI-A)T(s) constant={const}, =B {b_ok}, injection rank {rank}/{n}",
    )
    Dscale = max(mags)
    const = all(close(L, Ls[0], 1e-9, 1e-12 * Dscale) for L in Ls)
    d_ok = close(Ls[0][:, :m], M["D"], 1e-9, 1e-12 * Dscale)
    report(const and d_ok, sample.name, "C,D vs MNA", f"Y-CT constant={const}, =D {d_ok}")


def check_mna_functions(sample, net):
    for e in sample.expectations:
        if e.kind == "tf":
            pts = test_points(sample)
            got = [mini.transfer(net, e.args[0], e.args[1], s) for s in pts]
            want = [H(e.value, s) for s in pts]
            report(
                close(got, want, 1e-9, 1e-13),
                sample.name,
                f"tf {e.args[0]} {e.args[1]} vs MNA",
                f"max rel err {relerr(got, want):.1e}",
            )
        elif e.kind == "impedance":
            pts = test_points(sample)
            got = [mini.impedance(net, e.args[0], e.args[1], s) for s in pts]
            want = [H(e.value, s) for s in pts]
            report(
                close(got, want, 1e-9, 1e-13),
                sample.name,
                f"impedance {' '.join(e.args)} vs MNA",
                f"max rel err {relerr(got, want):.1e}",
            )
        elif e.kind == "op":
            mna, z = mini.operating_point(net)
            got = {
                sig: float(np.real(mna.signal(z.astype(complex), 0.0, sig) @ np.ones(z.shape[1]))) for sig in e.value
            }
            ok = all(abs(got[k] - v) <= 1e-9 * max(1, abs(v)) for k, v in e.value.items())
            report(ok, sample.name, "op vs MNA DC solve", "" if ok else f"{got} vs {e.value}")
        elif e.kind == "rejected":
            rho = scale_of(sample)
            for sig in e.value:
                src = [x.name for x in net.sources]
                growth = [
                    abs(mini.transfer(net, u, sig, 1e7 * rho * 1j)) / abs(mini.transfer(net, u, sig, 1e6 * rho * 1j))
                    if abs(mini.transfer(net, u, sig, 1e6 * rho * 1j)) > 0
                    else 0.0
                    for u in src
                ]
                report(
                    any(abs(g - 10) < 0.01 for g in growth),
                    sample.name,
                    f"rejected {sig}: |H| grows like s (needs u')",
                    f"|H(10^7 j rho)|/|H(10^6 j rho)| = {np.round(growth, 4)}",
                )
        elif e.kind == "poles":
            w = mini.natural_frequencies(net)
            want = np.asarray(e.value, dtype=complex)
            ok = w.size == want.size
            if ok:
                left = list(w)
                for r in want:
                    k = int(np.argmin([abs(r - a) for a in left]))
                    ok &= abs(left[k] - r) <= 1e-6 * max(1.0, abs(r))
                    left.pop(k)
            report(ok, sample.name, "poles vs MNA pencil eigenvalues", f"{np.round(w, 6)}")


# ----------------------------------------------------------------------------- 3. ngspice


def ng_vectors(signals):
    """The ngspice vectors needed for each signal, and how to combine them."""
    need, how = [], {}
    for sig in signals:
        kind, inner = sig[0].lower(), sig[2:-1]
        if kind == "v":
            need.append(sig)
            how[sig] = ("v", sig)
        else:
            how[sig] = ("i", inner)
    return need, how


def signal_from_ng(net, data, sig, freq):
    kind, inner = sig[0].lower(), sig[2:-1]
    if kind == "v":
        nodes = inner.split(",")
        val = [0.0 if n in ("0", "gnd") else data[f"v({n})".lower()] for n in nodes]
        return val[0] - (val[1] if len(val) > 1 else 0.0)
    e = net.get(inner)
    if e.kind in ("V", "L"):
        return data[f"i({e.name})".lower()]
    va = data.get(f"v({e.nodes[0]})".lower(), 0.0) if e.nodes[0] != "0" else 0.0
    vb = data.get(f"v({e.nodes[1]})".lower(), 0.0) if e.nodes[1] != "0" else 0.0
    if e.kind == "R":
        return (va - vb) / e.value
    if e.kind == "C":
        return 2j * np.pi * freq * e.value * (va - vb)
    raise KeyError(sig)


def run_vectors(net, control_head, vectors, workdir, **deck_kw):
    outfile = os.path.join(workdir, "out.txt")
    names = sorted(set(v.lower() for v in vectors))
    control = control_head + f"\nwrdata {outfile} " + " ".join(names)
    deck = mini.ngspice_deck(net, control=control, **deck_kw)
    res = mini.run_ngspice(deck, workdir)
    if not os.path.exists(outfile):
        raise RuntimeError(f"ngspice wrote nothing:\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}")
    data = mini.read_wrdata(outfile, names)
    os.remove(outfile)
    return data


def all_node_vectors(net):
    return [f"v({n})" for n in net.nodes]


def check_ngspice(sample, net):
    rshunt = 1e15 if "rshunt" in sample.text else None
    rho = scale_of(sample)
    freqs = [rho / (2 * np.pi) * k for k in (0.37, 1.0, 2.9)]
    with tempfile.TemporaryDirectory() as work:
        for e in sample.expectations:
            if e.kind == "tf":
                src, sig = e.args
                vecs = all_node_vectors(net) + [f"i({x.name})" for x in net.elements if x.kind in ("V", "L")]
                got, want = [], []
                for f in freqs:
                    data = run_vectors(
                        net, f"ac lin 1 {float(f):.17g} {float(f):.17g}", vecs, work, ac_source=src, rshunt=rshunt
                    )
                    assert abs(data["scale"][0] - f) <= 1e-9 * f, "ngspice ran another frequency"
                    got.append(complex(np.atleast_1d(signal_from_ng(net, data, sig, f))[0]))
                    want.append(H(e.value, 2j * np.pi * f))
                report(
                    close(got, want, 1e-6, 1e-12),
                    sample.name,
                    f"tf {src} {sig} vs ngspice AC",
                    f"max rel err {relerr(got, want):.1e}",
                )
            elif e.kind == "impedance":
                n1, n2 = e.args
                zero = mini.Netlist(net.title, [x for x in net.elements if x.kind != "I"])
                for x in zero.elements:
                    if x.kind == "V":
                        x.dc = 0.0
                zero.elements.append(mini.Element("Itest", "I", (n2, n1), dc=0.0, ac=1.0))
                got, want = [], []
                for f in freqs:
                    data = run_vectors(
                        zero,
                        f"ac lin 1 {float(f):.17g} {float(f):.17g}",
                        all_node_vectors(zero),
                        work,
                        ac_source="Itest",
                        rshunt=rshunt,
                    )
                    assert abs(data["scale"][0] - f) <= 1e-9 * f, "ngspice ran another frequency"
                    v1 = data[f"v({n1})"] if n1 != "0" else 0
                    v2 = data[f"v({n2})"] if n2 != "0" else 0
                    got.append(complex(np.atleast_1d(v1 - v2)[0]))
                    want.append(H(e.value, 2j * np.pi * f))
                report(
                    close(got, want, 1e-6, 1e-12),
                    sample.name,
                    f"impedance {n1} {n2} vs ngspice AC",
                    f"max rel err {relerr(got, want):.1e}",
                )
            elif e.kind == "op":
                vecs = all_node_vectors(net) + [f"i({x.name})" for x in net.elements if x.kind in ("V", "L")]
                data = run_vectors(net, "op", vecs, work, rshunt=rshunt)
                got = {sig: float(np.real(np.atleast_1d(signal_from_ng(net, data, sig, 0.0))[0])) for sig in e.value}
                ok = all(abs(got[k] - v) <= 1e-6 * max(1, abs(v)) + 1e-9 for k, v in e.value.items())
                report(ok, sample.name, "op vs ngspice .op", f"{got}" if not ok else "")


# closed-form responses quoted in the headers: (sample, signal, step source or None, tstop, tstep, y(t))
def _wd(t):
    wd = 500 * math.sqrt(3)
    return 1 - np.exp(-500 * t) * (np.cos(wd * t) + 500 / wd * np.sin(wd * t))


CLOSED_FORMS = [
    ("course_series_rlc_ic_vc", "v(3)", None, 8.0, 1e-3, lambda t: 4 * np.exp(-t) - 2 * np.exp(-2 * t)),
    ("course_series_rlc_ic_vc", "i(L1)", None, 8.0, 1e-3, lambda t: -2 * np.exp(-t) + 2 * np.exp(-2 * t)),
    ("course_series_rlc_ic_current", "i(L1)", None, 8.0, 1e-3, lambda t: -2 * np.exp(-t) + 2 * np.exp(-2 * t)),
    ("course_critically_damped_rlc", "v(3)", "V1", 6.0, 1e-3, lambda t: 1 - (1 + 2 * t) * np.exp(-2 * t)),
    ("course_first_order_step_rc", "v(2)", "V1", 6e-3, 1e-6, lambda t: 1 - np.exp(-1000 * t)),
    ("course_second_order_step_rlc", "v(3)", "V1", 15e-3, 1e-6, _wd),
    ("s2_ex2_3_second_order_zoh", "v(3)", "V1", 10.0, 1e-3, lambda t: 0.5 - np.exp(-t) + 0.5 * np.exp(-2 * t)),
    ("s0_ex6_1a_cr_highpass", "v(2)", "V1", 8e-3, 1e-6, lambda t: np.exp(-1000 * t)),
    ("s1_ex1_4_rc_resistor_voltage", "v(1,2)", "V1", 10e-3, 1e-6, lambda t: np.exp(-500 * t)),
]


def expm_response(sample):
    """y(t) = C e^{At} x0 for the samples with no inputs (the lightning-surge generators)."""
    M = matrices(sample)
    x0 = np.asarray(sample.get("x0"), dtype=float)
    ev, V = np.linalg.eig(M["A"])
    c = np.linalg.solve(V, x0)
    return lambda t: np.real((M["C"] @ V * c) @ np.exp(np.outer(ev, t)))[0]


def check_tran(samples, nets):
    by_name = {s.name: s for s in samples}
    cases = list(CLOSED_FORMS)
    cases.append(
        ("s1_ex1_6_lightning_surge", "v(3)", None, 100e-6, 2e-9, expm_response(by_name["s1_ex1_6_lightning_surge"]))
    )
    cases.append(
        (
            "s1_ex1_6_lightning_surge_unit",
            "v(3)",
            None,
            20.0,
            1e-3,
            expm_response(by_name["s1_ex1_6_lightning_surge_unit"]),
        )
    )
    with tempfile.TemporaryDirectory() as work:
        for name, sig, step, tstop, tmax, y in cases:
            net = nets[name]
            waves = {}
            if step:
                waves[step] = f"PULSE(0 1 0 {tmax * 1e-3:.17g} {tmax * 1e-3:.17g} {10 * tstop:.17g} {20 * tstop:.17g})"
                net.get(step).dc = 0.0  # the step starts from 0 (the last use of this netlist)
            outfile = os.path.join(work, "tran.txt")
            vecs = sorted(
                set(
                    [f"v({n})" for n in net.nodes]
                    + [f"i({x.name})".lower() for x in net.elements if x.kind in ("V", "L")]
                )
            )
            control = (
                f"option reltol=1e-7 abstol=1e-14 vntol=1e-12 chgtol=1e-18 method=gear maxord=2\n"
                f"tran {tmax:.17g} {tstop:.17g} 0 {tmax:.17g}"
                + (" uic" if step is None else "")
                + f"\nwrdata {outfile} "
                + " ".join(vecs)
            )
            deck = mini.ngspice_deck(net, control=control, waveforms=waves)
            mini.run_ngspice(deck, work)
            data = mini.read_wrdata(outfile, vecs)
            t = data["scale"]
            if sig.lower().startswith("v("):
                got = (
                    data[sig.lower()]
                    if "," not in sig
                    else data[f"v({sig[2:-1].split(',')[0]})"] - data[f"v({sig[2:-1].split(',')[1]})"]
                )
            else:
                got = data[sig.lower()]
            if step:  # the closed forms hold from t = 0+, after the 1e-3 tmax rise of the step
                keep = t >= 3e-3 * tmax
                t, got = t[keep], got[keep]
            want = y(t)
            fs = max(np.max(np.abs(want)), 1e-300)
            err = float(np.max(np.abs(got - want)) / fs)
            report(
                err < 2e-3, name, f"tran {sig} vs closed form", f"max error {err:.1e} of full scale ({t.size} points)"
            )


# ----------------------------------------------------------------------------- 4. c2d and the notes' numbers

NOTES_PRINTED = {
    # (method, Ts): (a, b0, b1) as printed in seeds/002, Example 2.2, with the notes' label
    ("forward_euler", 1.0): ((0.9091, 13.6364, -9.091), "item 1, labelled 'diferenca anterior (2.21)'"),
    ("backward_euler", 1.0): ((0.9, 10.0, -5.0), "item 2, labelled 'diferenca posterior (2.26)'"),
    ("tustin", 1.0): ((0.904762, 11.904762, -7.142857), "item 3, trapezoidal (2.30)"),
    ("matched", 1.0): ((0.904963, 12.093, -7.334), "item 4, pole-zero mapping (2.38)"),
    ("zoh", 1.0): ((0.9048, 10.0, -5.2420), "item 5, step invariance (2.42)"),
}


def check_c2d(sample):
    for e in sample.expectations:
        if e.kind == "c2d":
            import scipy.signal as signal

            M = matrices(sample)
            F, G, _, _, _ = signal.cont2discrete((M["A"], M["B"], M["C"], M["D"]), e.args[1], method=e.args[0])
            ok = close(F, e.value["F"], 1e-12, 1e-14) and close(G, e.value["G"], 1e-12, 1e-14)
            report(ok, sample.name, f"c2d {e.args[0]} {e.args[1]} hand formula vs scipy", "")
            notes_F = np.array([[0.6004, 0.2325], [-0.4651, -0.0972]])
            notes_G = np.array([[0.1998], [0.2325]])
            report(
                close(F, notes_F, 0, 6e-5) and close(G, notes_G, 0, 6e-5),
                sample.name,
                "c2d zoh vs the notes' printed F, H (4 decimals)",
                "",
            )
        elif e.kind == "c2d-tf":
            src, sig, method, ts = e.args
            cont = next(x.value for x in sample.expectations if x.kind == "tf" and x.args == (src, sig))
            bz, az = T.discretize_tf(cont["num"], cont["den"], ts, method)
            ok = close(az, e.value["den"], 1e-12, 1e-14) and close(bz, e.value["num"], 1e-12, 1e-14)
            report(
                ok,
                sample.name,
                f"c2d-tf {method} Ts={ts} hand vs numeric",
                f"num {np.round(bz, 6)} den {np.round(az, 6)}",
            )
            if (method, ts) in NOTES_PRINTED:
                (a, b0, b1), label = NOTES_PRINTED[(method, ts)]
                mine = (-e.value["den"][1], e.value["num"][0], e.value["num"][1])
                agree = all(
                    abs(x - y) <= 0.6 * 10 ** -(len(repr(y).split(".")[1]) if "." in repr(y) else 0)
                    for x, y in zip(mine, (a, b0, b1))
                )
                print(
                    f"  note {sample.name:40s} {method} Ts={ts}: derived a={mine[0]:.6f} b0={mine[1]:.6f} "
                    f"b1={mine[2]:.6f}; the notes' {label}: {a}, {b0}, {b1} -> "
                    f"{'agrees' if agree else 'DIFFERS'}"
                )


def main():
    samples = [s for s in T.SAMPLES]
    nets = {}
    for s in samples:
        if s.error:
            report(False, s.name, "expect lines parse", str(s.error))
            continue
        net = mini.parse(s.text)
        nets[s.name] = net
        print(f"== {s.name}")
        check_realization(s, net)
        check_mna_functions(s, net)
        check_ngspice(s, net)
        check_c2d(s)
    print("== transient closed forms (ngspice)")
    check_tran(samples, nets)
    print(f"\n{COUNT['ok']} checks passed, {len(FAILURES)} failed")
    for f in FAILURES:
        print("FAILED:", *f)
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
