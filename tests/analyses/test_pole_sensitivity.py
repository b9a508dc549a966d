"""Pole, zero and DC-gain sensitivities (``netc tf --sensitivity``) against closed forms and finite differences."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import assume, given, settings

import netc
from netc.cli import main
from tests.support.circuits import circuits

SERIES_RLC = "series rlc\nV1 1 0 AC 1\nR1 1 2 3\nL1 2 3 1\nC1 3 0 0.5\n"


def test_series_rlc_poles_move_as_the_quadratic_formula_says():
    [s] = netc.pole_sensitivity(netc.parse(SERIES_RLC), outputs=["v(3)"])
    # p = (-R/L -+ sqrt((R/L)^2 - 4/(L C)))/2 with R = 3, L = 1, C = 1/2: p = -2, -1, sqrt(...) = 1
    by_pole = {round(p.root.real): p.d for p in s.poles}
    root = 1.0
    assert by_pole[-2]["R1"] == pytest.approx((-1 - 3 / root) / 2)
    assert by_pole[-1]["R1"] == pytest.approx((-1 + 3 / root) / 2)
    # dp/dC = +-(1/(L C^2)) / sqrt(...), and dp/dL from R/L and 1/(L C)
    assert by_pole[-2]["C1"] == pytest.approx(-(4 / 0.25 / 2) / (2 * root))
    assert by_pole[-1]["C1"] == pytest.approx((4 / 0.25 / 2) / (2 * root))
    assert by_pole[-2]["L1"] == pytest.approx((3 - (-2 * 9 + 8) / (2 * root)) / 2)


def test_the_dc_gain_of_a_divider_moves_as_its_derivative():
    ckt = netc.parse("div\nV1 1 0 AC 1\nR1 1 2 1k\nR2 2 0 3k\nC1 2 0 1u\n")
    [s] = netc.pole_sensitivity(ckt, outputs=["v(2)"])
    # H(0) = R2 / (R1 + R2)
    assert s.gain["R1"] == pytest.approx(-3e3 / 4e3**2, rel=1e-12)
    assert s.gain["R2"] == pytest.approx(1e3 / 4e3**2, rel=1e-12)
    assert s.gain["C1"] == 0.0
    assert s.gain_normalized["R2"] == pytest.approx(0.25) and list(s.gain_normalized)[-1] == "C1"  # ranked: C1 last


def _perturbed(circuit, name: str, factor: float):
    elements = tuple(
        dataclasses.replace(e, **{e.value_field: e.value * factor}) if e.name == name else e for e in circuit.elements
    )
    return dataclasses.replace(circuit, elements=elements)


def _nearest(roots: np.ndarray, target: complex) -> complex:
    return roots[np.argmin(np.abs(roots - target))]


def _central(circuit, s, kind: str, name: str, root: complex, h: float) -> complex:
    """dr/dx of the root nearest ``root`` by a central difference of relative step h in element ``name``."""
    moved = []
    for factor in (1 + h, 1 - h):
        [tf] = netc.transfer_functions(_perturbed(circuit, name, factor), inputs=[s.input], outputs=[s.output])
        moved.append(_nearest(getattr(tf, kind), root))
    return (moved[0] - moved[1]) / (2 * h * s.values[name])


def _check_by_finite_differences(circuit, sensitivities, kind: str, *, step: float = 1e-5) -> int:
    """(x/r)(dr/dx) of every root against central differences of netc's own roots; returns how many were checked.

    Where the central difference at ``step`` misses, the one at ``step / 2``
    joins it in a Richardson extrapolation (error O(step^4)): a complex pair
    near the parameter value where it meets the real axis moves as a square
    root of the distance, and a central difference's O(step^2) error there
    exceeds the tolerance.
    """
    checked = 0
    for s in sensitivities:
        for root in getattr(s, kind):
            others = [r.root for r in getattr(s, kind) if r is not root]
            if any(abs(o - root.root) < 1e-3 * abs(root.root) for o in others) or root.root == 0:
                continue  # a (nearly) repeated root has no derivative
            for name, d in root.d.items():
                assert d is not None
                x = s.values[name]
                finite = _central(circuit, s, kind, name, root.root, step)
                if abs((d - finite) * x / root.root) > 1e-5:
                    finite = (4 * _central(circuit, s, kind, name, root.root, step / 2) - finite) / 3
                assert abs((d - finite) * x / root.root) <= 1e-5, (kind, root.root, name, d, finite)
                checked += 1
    return checked


@settings(max_examples=25)
@given(circuits(min_nodes=2, max_nodes=4, kinds=("R", "C", "L", "V")))
def test_pole_sensitivities_equal_finite_differences_on_random_rlc_circuits(random):
    circuit = netc.parse(random.text)
    output = f"v({random.nodes[-1]})"
    sensitivities = netc.pole_sensitivity(circuit, inputs=[random.input], outputs=[output])
    assume(all(len(s.poles) for s in sensitivities))
    assert _check_by_finite_differences(circuit, sensitivities, "poles") > 0


@settings(max_examples=25)
@given(circuits(min_nodes=2, max_nodes=4, kinds=("R", "C", "L", "E", "G", "V")))
def test_zero_sensitivities_equal_finite_differences_on_random_circuits(random):
    circuit = netc.parse(random.text)
    output = f"v({random.nodes[-1]})"
    sensitivities = netc.pole_sensitivity(circuit, inputs=[random.input], outputs=[output])
    assume(any(len(s.zeros) for s in sensitivities))
    _check_by_finite_differences(circuit, sensitivities, "zeros")
    _check_by_finite_differences(circuit, sensitivities, "poles")


def test_a_pair_near_where_it_meets_the_real_axis_moves_as_finite_differences_say():
    # found by the random profile: poles -14788 -+ 666j, whose (R5/p) dp/dR5 of about 20 a plain central
    # difference misses by 2e-4; the pair meets the real axis some 0.1 ohm away from R5 = 111
    text = (
        "pair\nR1 2 0 1080\nR2 2 1 6690\nV1 1 0 DC 0 AC 1\nR3 1 2 69800\nR4 1 n1 40400\nV2 n1 0 DC -0.914\n"
        "L1 2 0 0.00939\nC1 2 1 4.86e-07\nG1 0 2 2 0 -0.000113\nE1 n2 1 0 2 0.462\nR5 2 n2 111\n"
    )
    circuit = netc.parse(text)
    sensitivities = netc.pole_sensitivity(circuit, inputs=["V1"], outputs=["v(n2)"])
    assert any(abs(p.root.imag) > 0 for s in sensitivities for p in s.poles)
    assert _check_by_finite_differences(circuit, sensitivities, "poles") > 0


def test_mutual_inductance_and_its_inductors_move_the_poles_as_finite_differences_say():
    text = "k\nV1 1 0 AC 1\nR1 1 2 10\nL1 2 0 1m\nL2 3 0 2m\nK1 L1 L2 0.6\nR2 3 4 50\nC1 4 0 1u\nR3 4 0 1k\n"
    circuit = netc.parse(text)
    sensitivities = netc.pole_sensitivity(circuit, inputs=["V1"], outputs=["v(4)"])
    assert _check_by_finite_differences(circuit, sensitivities, "poles") >= 4 * 3


def test_netc_tf_sensitivity_json_has_the_contract_shape(tmp_path, capsys):
    path = tmp_path / "rlc.cir"
    path.write_text(SERIES_RLC)
    assert main(["tf", str(path), "--output", "v(3)", "--sensitivity", "--format", "json"]) == 0
    [entry] = json.loads(capsys.readouterr().out)["transfer_functions"]
    sensitivities = entry["sensitivities"]
    assert set(sensitivities) >= {"poles", "zeros", "gain"}
    first = sensitivities["poles"][0]
    assert set(first) >= {"pole", "d"} and set(first["d"]) == {"R1", "L1", "C1"}
    magnitudes = [abs(complex(*z)) for z in first["normalized"].values()]
    assert magnitudes == sorted(magnitudes, reverse=True)
    assert main(["tf", str(path), "--output", "v(3)", "--sensitivity"]) == 0
    assert "sensitivities, (x/p) dp/dx" in capsys.readouterr().out
