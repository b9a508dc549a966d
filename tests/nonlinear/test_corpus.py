"""The public corpus's non-linear decks, read in place, against ngspice 39 (skipped without the corpus or ngspice).

The decks are in ``/work/shared/corpus`` (``SOURCES.md`` says where each is
from); they are read where they are and never copied here. A deck netc
solves is compared with ngspice at tight tolerances by the differential
harness (`tests.nonlinear.harness.agree`); a deck netc refuses must say
why, at the card that is the reason, as ngspice's answer would differ or
not exist.
"""

from pathlib import Path

import pytest

import netc
from netc.netlist.diagnostics import CircuitError, NetlistError
from tests.support import ngspice

from .harness import agree

CORPUS = Path("/work/shared/corpus")

pytestmark = [
    pytest.mark.ngspice,
    pytest.mark.skipif(not CORPUS.is_dir(), reason="the public corpus is not here"),
    pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed"),
]

#: decks whose operating point netc finds -> what they exercise
SOLVED = {
    "ngspice__diffpair.cir": "a BJT differential pair",
    "ngspice__diode_ac_par.sp": "a diode with parameters",
    "ngspice__jfet_vds-vgs.cir": "a JFET",
    "ngspice__rca3040.cir": "the RCA 3040 amplifier: many BJTs",
    "ngspice__schmitt.cir": "a BJT Schmitt trigger",
    "pyspice__ac-coupled-amplifier.cir": "a common-emitter amplifier",
    "pyspice__diode.cir": "a diode with a high-injection knee (IKF)",
    "pyspice__operational-amplifier-model-2.cir": "an op-amp macro model",
}

#: decks netc refuses -> words its positioned error must hold
REFUSED = {
    "ngspice__mosamp.cir": "LEVEL=2",  # Grove-Frohman MOSFETs: netc computes level 1 only
    "learnng__colpitts_bc548.cir": "a loop of inductors and voltage sources",  # VCC shorted at DC, as in ngspice
}


@pytest.mark.parametrize("name", sorted(SOLVED))
def test_the_corpus_operating_points_are_ngspices(name):
    agree((CORPUS / name).read_text())


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_the_corpus_decks_netc_refuses_say_why_at_the_card(name):
    with pytest.raises((CircuitError, NetlistError)) as raised:
        netc.operating_point(netc.load(CORPUS / name))
    message = str(raised.value)
    assert REFUSED[name] in message and f"{name}:" in message, message
