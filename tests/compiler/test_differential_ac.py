"""The compiled model against ngspice's AC analysis on 40 generated circuits (R, C, L with K, E, F, G, H).

Each circuit of :func:`tests.support.circuits.generate` (seeds 0..39, 1 to 5
main nodes, every element kind) is compiled with every node voltage and
every element current as outputs; H(j omega) = C (j omega I - A)^-1 B + D for
its AC source must agree with ngspice's ``ac`` at seven frequencies spread
over its natural frequencies to 1e-5, relative to the scale of the response
(:func:`tests.compiler.test_properties.response_scale`: a current that is
zero by structure is judged on the scale of the circuit's currents). ngspice
runs once per circuit; the whole module takes a few seconds.
"""

from __future__ import annotations

import numpy as np
import pytest

import netc
from tests.compiler.test_properties import (
    assert_responses_close,
    descriptor_response,
    response_scale,
    state_space_response,
)
from tests.support import ngspice
from tests.support.circuits import generate

RTOL = 1e-5
SEEDS = range(40)

pytestmark = [
    pytest.mark.ngspice,
    pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed"),
]


def _circuit(seed: int):
    return generate(seed, n_nodes=1 + seed % 5)


def _frequencies(poles: np.ndarray) -> np.ndarray:
    """Seven frequencies [Hz] from a decade below the slowest natural frequency to a decade above the fastest."""
    magnitudes = np.abs(poles) if poles.size else np.array([1e3])
    return np.geomspace(magnitudes.min() / 10, magnitudes.max() * 10, 7) / (2 * np.pi)


def test_the_differential_set_has_every_element_kind():
    kinds = set()
    for seed in SEEDS:
        kinds |= {p.kind for p in _circuit(seed).parts}
    assert set("RCLKEFGHVI") <= kinds


@pytest.mark.parametrize("seed", SEEDS)
def test_compiled_model_matches_ngspice_ac(seed):
    circuit = _circuit(seed)
    model = netc.compile(netc.parse(circuit.text), outputs=circuit.signals)
    j = model.inputs.index(circuit.input)
    freqs, reference = ngspice.run_ac(circuit.text, circuit.signals, _frequencies(circuit.poles))
    for k, f in enumerate(freqs):
        s = 2j * np.pi * f
        got = state_space_response(model, s)[:, j]
        expected = np.array([reference[signal][k] for signal in circuit.signals])
        _, magnitude = descriptor_response(model.descriptor, s)
        scale = response_scale(expected, magnitude[:, j], circuit.signals)
        assert_responses_close(got, expected, scale, circuit.signals, rtol=RTOL, what=f"seed {seed}, {f:.5g} Hz")
