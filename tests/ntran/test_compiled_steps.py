"""The compiled step control (`netc.solvers.ntran.compiled_steps`) against the Python one (`stepping`).

Both loops call the same compiled Newton iteration and make the same
arithmetic, so on random device networks under a PULSE, a SIN or a PWL
(every kind, both polarities, a capacitor on every node) they take the same
steps, accepted, rejected and failed, with the same Newton iterations, and
give the same responses: to the last bit, and within the issue's 1e-12 of
full scale in any case. A circuit neither can integrate gives both the same
error; one with a behavioural source runs the Python loop.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import netc
import netc.solvers.ntran as ntran
from netc.netlist.diagnostics import CircuitError
from netc.solvers.ntran import simulate
from netc.solvers.timegrid import output_grid
from tests.nonlinear.harness import random_deck

from .loops import assert_same_steps, loop_runs

_TOLERANCE = 1e-12  # of full scale: the bound

#: the first source's waveform, by kind, from its DC value ``{v}``
_WAVES = {
    "pulse": "PULSE(0 {v} 0.1u 0.2u 0.3u 1u 2.5u)",
    "sin": "SIN(0 {v} 400k 0.2u 1e5)",
    "pwl": "PWL(0 0 0.3u {v} 1.1u {v} 1.2u 0 2u -{v} 3.5u 0)",
}


def _transient_deck(deck: str, wave: str, capacitance: str) -> str:
    """A random DC network made a transient: its first source ``wave``, a capacitor on every node."""
    lines = deck.splitlines()
    nodes = sorted({word for line in lines if line.startswith("RG") for word in line.split()[1:2]})
    source = next(k for k, line in enumerate(lines) if line.startswith("V0 "))
    value = abs(float(lines[source].split()[3]))
    lines[source] = "V0 s0 0 " + _WAVES[wave].format(v=value)
    lines += [f"CT{k} {node} 0 {capacitance}" for k, node in enumerate(nodes)]
    return "\n".join(lines) + "\n"


@settings(max_examples=24, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(deck=random_deck(), wave=st.sampled_from(sorted(_WAVES)), capacitance=st.sampled_from(["10p", "1n"]))
def test_random_device_networks_take_the_same_steps_in_both_loops(deck, wave, capacitance):
    text = _transient_deck(deck, wave, capacitance)
    try:
        assert_same_steps(text, tolerance=_TOLERANCE, tstep=0.05e-6, tstop=5e-6)
    except CircuitError as problem:  # a network neither loop can integrate: both must say so alike
        with pytest.raises(CircuitError) as again:
            loop_runs(text, tstep=0.05e-6, tstop=5e-6)
        assert str(again.value) == str(problem)


def test_the_second_order_under_gear_and_a_maxord_of_one_take_the_same_steps():
    base = "ring\nV1 1 0 SIN(0 2 1meg)\nR1 1 2 1k\nD1 2 3 dm\nC1 3 0 1n\nR2 3 0 10k\nD2 0 3 dm\n"
    models = ".model dm D(IS=1e-14 N=1.2 RS=2 CJO=2p TT=5n)\n"
    for options in (".options method=gear\n", ".options maxord=1\n", ""):
        text = base + options + models
        (_, slow), (_, fast) = loop_runs(text, tstep=20e-9, tstop=3e-6)
        assert max(slow.orders) == (1 if "maxord" in options else 2)  # the order rose where it may
        assert_same_steps(text, tolerance=_TOLERANCE, tstep=20e-9, tstop=3e-6)


def test_a_circuit_with_a_behavioural_source_runs_the_python_loop(monkeypatch):
    chosen = []
    compiled = ntran.integrate_compiled
    monkeypatch.setattr(ntran, "integrate_compiled", lambda *a, **k: chosen.append(1) or compiled(*a, **k))
    diode = "V1 1 0 SIN(0 1 1meg)\nR1 1 2 1k\nD1 2 0 dm\n.model dm D(IS=1e-14 CJO=1p)\n"
    for card, loops in (("", [1]), ("B1 3 0 V=v(2)*v(2)\nR3 3 0 1k\n", [])):
        chosen.clear()
        _, _, trajectory = simulate(netc.parse("b\n" + diode + card), grid=output_grid(0.1e-6, 2e-6, 0.0),
                                    tstep=0.1e-6, tstop=2e-6, tmax=0.04e-6, uic=False)  # fmt: skip
        assert chosen == loops and trajectory.times[-1] == pytest.approx(2e-6, rel=1e-12)
