"""Coupled inductors that no real coils can be (an inductance matrix that is not positive semi-definite) are
accepted, as ngspice 39 accepts them, with a warning at the first K card that names the K and L cards; perfect
coupling (k = 1) and every consistent set pass quietly, whatever the units.

For three coils with coupling factors a = k12, b = k13, c = k23 the normalized inductance matrix
[[1, a, b], [a, 1, c], [b, c, 1]] is positive semi-definite exactly when its 2 x 2 minors 1 - k^2 and its
determinant 1 + 2abc - a^2 - b^2 - c^2 are >= 0: that closed form decides the expected verdict here, and
ngspice's own check ("is not positive definite") is compared too. The compiled model's poles are held
against their closed form (`loop_poles`).
"""

from __future__ import annotations

import os
import subprocess
import warnings

import numpy as np
import pytest
import scipy.linalg as la

import netc
from tests.support import ngspice


def three_coils(k12: float, k13: float, k23: float, *, inductances=(1e-3, 1e-3, 1e-3)) -> str:
    l1, l2, l3 = inductances
    return f"""three coupled coils
V1 1 0 DC 1 AC 1
R1 1 2 1k
L1 2 0 {l1:.17g}
R2 3 0 1k
L2 3 0 {l2:.17g}
R3 4 0 1k
L3 4 0 {l3:.17g}
K12 L1 L2 {k12:.17g}
K13 L1 L3 {k13:.17g}
K23 L2 L3 {k23:.17g}
.end
"""


def determinant(k12: float, k13: float, k23: float) -> float:
    return 1 + 2 * k12 * k13 * k23 - k12**2 - k13**2 - k23**2


def is_positive_semidefinite(k12: float, k13: float, k23: float) -> bool:
    return determinant(k12, k13, k23) >= -1e-15 and max(abs(k12), abs(k13), abs(k23)) <= 1


def loop_poles(k12: float, k13: float, k23: float, inductances=(1e-3, 1e-3, 1e-3)) -> np.ndarray:
    """The poles of three_coils in closed form: with V1 shorted each coil closes a loop through its own
    1k resistor, R i + L i' = 0 with R = 1k I and L the inductance matrix (M_jk = k_jk sqrt(|L_j L_k|)),
    so the poles are -1k / mu for the eigenvalues mu of L. Perfect coupling makes an eigenvalue 0: no pole."""
    L = np.array(inductances)
    k = np.array([[1.0, k12, k13], [k12, 1.0, k23], [k13, k23, 1.0]])
    matrix = k * np.sqrt(np.abs(np.outer(L, L)))
    np.fill_diagonal(matrix, L)  # a negative inductance keeps its sign, its couplings a real M
    mu = np.linalg.eigvalsh(matrix)
    mu = mu[np.abs(mu) > 1e-12 * np.abs(mu).max()]
    return np.sort_complex(-1e3 / mu + 0j)


#: (k12, k13, k23) on both sides of the boundary; the first two are ngspice's positive-definite-2 example
TRIPLES = {
    "inside, near the boundary": (0.96, 0.9898988607, 0.99),
    "outside, near the boundary": (0.96, 0.9898988608, 0.99),
    "all -0.9": (-0.9, -0.9, -0.9),
    "two +0.9 and one -0.9": (0.9, -0.9, 0.9),
    "moderate": (0.5, 0.3, -0.4),
    "perfect": (1.0, 1.0, 1.0),
    "perfect with a sign": (1.0, -1.0, -1.0),
    "one |k| above 1": (1.01, 0.5, 0.5),
}


def coupling_warnings(ckt) -> list:
    return [w for w in ckt.warnings if "inductance matrix" in w.message]


@pytest.mark.parametrize("name", TRIPLES)
def test_three_coils_are_warned_about_exactly_when_their_matrix_is_indefinite(name):
    k12, k13, k23 = TRIPLES[name]
    ckt = netc.parse(three_coils(k12, k13, k23), filename="coils.cir")
    found = coupling_warnings(ckt)
    if is_positive_semidefinite(k12, k13, k23):
        assert found == []
        return
    (problem,) = found
    assert (problem.span.file, problem.span.line, problem.span.column) == ("coils.cir", 9, 1)  # the first K card
    assert problem.message.startswith("K12, K13, K23: the inductance matrix of L1, L2, L3 is not positive definite")
    assert "non-physical" in problem.message and "negative energy" in problem.message
    assert "K13 at coils.cir:10:1, K23 at coils.cir:11:1" in problem.message
    if abs(k12) > 1:
        assert "(|K12| = 1.01 > 1)" in problem.message and problem.hint == "|k| <= 1 for real coupled coils"
    else:
        assert "k12 k23 +- sqrt((1 - k12^2) (1 - k23^2))" in problem.hint


@pytest.mark.parametrize("name", TRIPLES)
def test_the_model_has_the_loop_poles_unstable_exactly_when_indefinite(name):
    k12, k13, k23 = TRIPLES[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        model = netc.compile(netc.parse(three_coils(k12, k13, k23)), outputs=["v(2)"])
    poles = np.sort_complex(la.eigvals(model.A)) if model.A.size else np.zeros(0, complex)
    expected = loop_poles(k12, k13, k23)
    assert poles.size == expected.size  # perfect coupling: fewer states, as the pencil has fewer finite poles
    # within 1e-11 of perfect coupling the poles spread over 11 decades, and rounding grows with the spread
    spread = np.abs(expected).max() / np.abs(expected).min()
    np.testing.assert_allclose(poles, expected, rtol=max(1e-9, 1e-15 * spread))
    assert bool(np.any(poles.real > 0)) == (not is_positive_semidefinite(k12, k13, k23))


def test_the_verdict_does_not_depend_on_the_units_or_the_spread_of_the_inductances():
    spread = (1e-9, 1.0, 1e3)
    assert len(coupling_warnings(netc.parse(three_coils(-0.9, -0.9, -0.9, inductances=spread)))) == 1
    assert len(coupling_warnings(netc.parse(three_coils(0.96, 0.9898988608, 0.99, inductances=spread)))) == 1
    assert coupling_warnings(netc.parse(three_coils(0.96, 0.9898988607, 0.99, inductances=spread))) == []
    assert coupling_warnings(netc.parse(three_coils(1.0, 1.0, 1.0, inductances=spread))) == []


def test_sets_of_coils_are_judged_each_on_its_own_and_four_coils_too():
    # two separate sets: a passive transformer (k = 0.99) and four coils whose couplings are each fine
    # in pairs and in every triple but not together (eigenvalue 1 - 3 * 0.4 = -0.2 for [1, 1, 1, 1] / 2)
    text = """two sets
V1 1 0 AC 1
R1 1 2 1
La 2 0 1m
Lb 3 0 4m
R2 3 0 1
Ka La Lb 0.99
""" + "".join(f"L{i} n{i} 0 1u\nRn{i} n{i} 0 1\n" for i in range(1, 5))
    text += "".join(f"K{i}{j} L{i} L{j} -0.4\n" for i in range(1, 5) for j in range(i + 1, 5))
    matrix = np.eye(4) - 0.4 * (1 - np.eye(4))
    assert np.linalg.eigvalsh(matrix)[0] == pytest.approx(-0.2)
    for triple in ([0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]):
        assert np.linalg.eigvalsh(matrix[np.ix_(triple, triple)])[0] > 0
    (problem,) = coupling_warnings(netc.parse(text + ".end\n"))
    assert problem.message.startswith("K12, K13, K14, K23, K24, K34:") and "Ka" not in problem.message
    assert "normalized form is -0.2" in problem.message


def test_a_negative_inductance_makes_its_set_indefinite_and_both_are_warned():
    # ngspice 39: "is not positive definite ... l2 < 0"; netc warns at the L card and at the set
    text = three_coils(0.5, 0.5, 0.5, inductances=(1e-3, -1e-3, 1e-3))
    ckt = netc.parse(text, filename="coils.cir")
    messages = [w.message for w in ckt.warnings]
    assert any(m.startswith("L2: negative inductance") for m in messages)
    (problem,) = coupling_warnings(ckt)
    assert "(L2 < 0)" in problem.message and "check its sign" in problem.hint
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        model = netc.compile(ckt, outputs=["v(2)"])
    np.testing.assert_allclose(np.sort_complex(la.eigvals(model.A)), loop_poles(0.5, 0.5, 0.5, (1e-3, -1e-3, 1e-3)),
                               rtol=1e-9)  # fmt: skip


def test_the_warning_is_issued_once_for_every_instance_of_a_subcircuit_with_the_same_values():
    text = "t\n.subckt pair a\nR1 a n 1k\nL1 n 0 1u\nL2 m 0 1u\nR2 m 0 1k\nK1 L1 L2 1.5\n.ends\nV1 1 0 1\n"
    text += "".join(f"X{k} 1 pair\n" for k in range(4))
    (problem,) = coupling_warnings(netc.parse(text))
    assert problem.message.startswith("X0.K1: the inductance matrix of X0.L1, X0.L2 is not positive definite")


def _ngspice_says_not_positive_definite(text: str, tmp_path) -> bool:
    deck = tmp_path / "deck.cir"
    deck.write_text(text.replace(".end", ".op\n.end"))
    result = subprocess.run(
        ["ngspice", "-b", str(deck)],
        cwd=tmp_path,
        env={**os.environ, "HOME": str(tmp_path)},
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        timeout=60,
    )
    return "is not positive definite" in result.stdout + result.stderr


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
@pytest.mark.parametrize("name", TRIPLES)
def test_netc_warns_about_the_sets_ngspice_calls_not_positive_definite(name, tmp_path):
    text = three_coils(*TRIPLES[name])
    assert bool(coupling_warnings(netc.parse(text))) == _ngspice_says_not_positive_definite(text, tmp_path)


@pytest.mark.ngspice
@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
@pytest.mark.parametrize("name", ["all -0.9", "two +0.9 and one -0.9", "one |k| above 1"])
def test_an_indefinite_set_agrees_with_ngspice_at_the_operating_point_in_ac_and_through_its_model(name):
    text = three_coils(*TRIPLES[name])
    signals = ["v(2)", "v(3)", "v(4)", "i(L1)", "i(L2)", "i(L3)", "i(V1)"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", netc.NetcWarning)
        ckt = netc.parse(text)
        op = netc.operating_point(ckt)
        freqs, theirs = ngspice.run_ac(text, signals, ("dec", 5, 1e3, 1e8))
        _, ours = netc.ac(ckt, freqs, outputs=signals)
        model = netc.compile(ckt, outputs=signals)
    reference = ngspice.run_op(text, signals)
    for signal in signals:
        assert op[signal] == pytest.approx(reference[signal], rel=1e-9, abs=1e-15), signal
        np.testing.assert_allclose(ours[signal], theirs[signal], rtol=1e-6, atol=1e-12, err_msg=signal)
    A, B, C, D = (np.asarray(m) for m in (model.A, model.B, model.C, model.D))
    for f, column in zip(freqs, range(len(freqs))):
        s = 2j * np.pi * f
        response = C @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B) + D
        for row, signal in enumerate(model.outputs):
            assert response[row, 0] == pytest.approx(theirs[signal][column], rel=1e-6, abs=1e-12), (signal, f)
