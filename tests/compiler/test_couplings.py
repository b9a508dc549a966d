"""Coupled inductors that no passive coils can be (an inductance matrix that is not positive semi-definite) are
refused, with the K cards; perfect coupling (k = 1) and every consistent set are accepted, whatever the units.

For three coils with coupling factors a = k12, b = k13, c = k23 the normalized inductance matrix
[[1, a, b], [a, 1, c], [b, c, 1]] is positive semi-definite exactly when its determinant
1 + 2abc - a^2 - b^2 - c^2 is >= 0 (its 2 x 2 minors 1 - k^2 are, since |k| <= 1): that closed form
decides the expected verdict here, and ngspice's own check ("is not positive definite") is compared too.
"""

from __future__ import annotations

import os
import subprocess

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


#: (k12, k13, k23) on both sides of the boundary; the first two are ngspice's positive-definite-2 example
TRIPLES = {
    "inside, near the boundary": (0.96, 0.9898988607, 0.99),
    "outside, near the boundary": (0.96, 0.9898988608, 0.99),
    "all -0.9": (-0.9, -0.9, -0.9),
    "two +0.9 and one -0.9": (0.9, -0.9, 0.9),
    "moderate": (0.5, 0.3, -0.4),
    "perfect": (1.0, 1.0, 1.0),
    "perfect with a sign": (1.0, -1.0, -1.0),
}


@pytest.mark.parametrize("name", TRIPLES)
def test_three_coils_are_refused_exactly_when_their_matrix_is_indefinite(name):
    k12, k13, k23 = TRIPLES[name]
    passive = determinant(k12, k13, k23) >= -1e-15
    ckt = netc.parse(three_coils(k12, k13, k23), filename="coils.cir")
    if passive:
        model = netc.compile(ckt, outputs=["v(2)"])
        eigenvalues = la.eigvals(model.A) if model.A.size else np.zeros(0)
        assert np.all(eigenvalues.real < 0), eigenvalues  # passive: nothing grows
        return
    with pytest.raises(netc.NetcError) as refusal:
        netc.compile(ckt, outputs=["v(2)"])
    (problem,) = refusal.value.errors
    assert (problem.span.file, problem.span.line) == ("coils.cir", 9)  # the first K card
    assert problem.message.startswith("K12, K13, K23: no passive coils have these coupling factors")
    assert "L1, L2, L3" in problem.message and "K13 at coils.cir:10:1, K23 at coils.cir:11:1" in problem.message
    assert "k12 k23 +- sqrt((1 - k12^2) (1 - k23^2))" in problem.hint


def test_the_verdict_does_not_depend_on_the_units_or_the_spread_of_the_inductances():
    spread = (1e-9, 1.0, 1e3)
    with pytest.raises(netc.NetcError, match="not positive semi-definite"):
        netc.compile(netc.parse(three_coils(-0.9, -0.9, -0.9, inductances=spread)), outputs=["v(2)"])
    with pytest.raises(netc.NetcError, match="not positive semi-definite"):
        netc.compile(netc.parse(three_coils(0.96, 0.9898988608, 0.99, inductances=spread)), outputs=["v(2)"])
    netc.compile(netc.parse(three_coils(0.96, 0.9898988607, 0.99, inductances=spread)), outputs=["v(2)"])
    netc.compile(netc.parse(three_coils(1.0, 1.0, 1.0, inductances=spread)), outputs=["v(2)"])


def test_every_analysis_refuses_them_not_only_compile():
    ckt = netc.parse(three_coils(-0.9, -0.9, -0.9))
    for analysis in (
        lambda: netc.ac(ckt, [1e3], outputs=["v(2)"]),
        lambda: netc.operating_point(ckt),
        lambda: netc.transfer_functions(ckt, outputs=["v(2)"]),
    ):
        with pytest.raises(netc.NetcError, match="no passive coils"):
            analysis()


def test_sets_of_coils_are_checked_each_on_its_own_and_four_coils_too():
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
    with pytest.raises(netc.NetcError) as refusal:
        netc.compile(netc.parse(text + ".end\n"), outputs=["v(2)"])
    (problem,) = refusal.value.errors
    assert problem.message.startswith("K12, K13, K14, K23, K24, K34:") and "Ka" not in problem.message


def test_a_negative_inductance_is_left_to_its_own_warning():
    # SPICE accepts negative inductances (netc warns about each); such a set is not passive by intent
    text = three_coils(0.5, 0.5, 0.5, inductances=(1e-3, -1e-3, 1e-3))
    model = netc.compile(netc.parse(text), outputs=["v(2)"])
    assert model.A.shape == (3, 3)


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
def test_netc_refuses_the_sets_ngspice_calls_not_positive_definite(name, tmp_path):
    text = three_coils(*TRIPLES[name])
    try:
        netc.compile(netc.parse(text), outputs=["v(2)"])
        refused = False
    except netc.NetcError:
        refused = True
    assert refused == _ngspice_says_not_positive_definite(text, tmp_path)
