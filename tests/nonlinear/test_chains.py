"""Long DC-coupled chains of common-emitter stages: ngspice 39 converges on them, and so must netc.

From about 200 stages plain Newton and the diagonal gmin stepping fail on
`decks.chain`; ngspice 39 then steps the devices' own GMIN ("true gmin
stepping", ``new_gmin`` in its ``cktop.c``) and converges. netc's answers
are compared with ngspice's at tight tolerances (`harness.agree`: 1e-6
relative on every node voltage and branch current).
"""

import pytest

from tests.support import ngspice

from .decks import chain
from .harness import agree

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("stages", [10, 30, 100])
def test_a_chain_converges_to_ngspices_answer(stages):
    agree(chain(stages))


@pytest.mark.slow
@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("stages", [500, 1000])
def test_a_long_chain_converges_to_ngspices_answer(stages):
    agree(chain(stages))


@pytest.mark.ngspice
@needs_ngspice
def test_three_hundred_stages_converge_by_stepping_the_devices_gmin():
    found = agree(chain(300))
    assert found.strategy == "true gmin stepping"
    collector = {device.name: device.currents["collector"] for device in found.devices}
    for k in range(1, 300):  # Kirchhoff at each collector: RC's current feeds the transistor and the next 47k
        vc, vb = found[f"v(c{k})"], found[f"v(b{k + 1})"]
        supplied = (12.0 - vc) / 10e3
        assert supplied == pytest.approx(collector[f"Q{k}"] + (vc - vb) / 47e3, rel=1e-9, abs=1e-15)
