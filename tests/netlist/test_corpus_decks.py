"""Public decks that issue 16 was about, read in place, against ngspice 39 (skipped without the corpus or ngspice).

The decks are in ``/work/shared/corpus`` (``SOURCES.md`` says where each comes
from); they are read where they are and never copied here. Each case names
the analyses compared on every node voltage: netc's answer on the deck
against ngspice's run of the same deck (`tests.support.ngspice`).
"""

from pathlib import Path

import numpy as np
import pytest

import netc
from tests.support import ngspice

CORPUS = Path("/work/shared/corpus")

pytestmark = [
    pytest.mark.ngspice,
    pytest.mark.skipif(not CORPUS.is_dir(), reason="the public corpus is not here"),
    pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed"),
]

#: deck -> (what it has that issue 16 was about, AC sweep compared or None, whether .op is compared)
CASES = {
    "ddd__topamp.sp": ("X cards naming subcircuit opamp", ("dec", 5, 1.0, 1e6), True),
    "ddd__starzyk2_lin.sp": ("X cards naming subcircuit opamp", ("dec", 5, 1.0, 1e6), True),
    "ngspice__lowpass.cir": ("SIN ... DISTOF1 0 DISTOF2 0", ("dec", 10, 1e3, 1e6), True),
    "ngspice__Tschebyschef-LP.cir": ("V ... portnum 1 z0 50", ("lin", 10, 2.5e6, 250e6), True),
    "ngspice__sp2.cir": ("V ... portnum 1 z0 50", ("dec", 10, 1.0, 1e6), True),
    "ngspice__res_partition.cir": ("R ac=", ("dec", 10, 1.0, 1e4), True),
    "ngspice__ac-resistance.cir": ("R ac=; .control with .endc", ("lin", 3, 100e3, 200e3), True),
    "ngspice__resdiv.cir": ("R noisy=0", ("dec", 10, 1.0, 1e5), True),
    "ngspice__if-elseif.cir": ("nested .if/.elseif/.else/.endif", None, True),
    "pyspice__small-signal-amplifier.cir": ("E1 (amp_out 0) (amp_in 0) -10", None, True),
}
#: signals compared besides the node voltages
CURRENTS = {"ngspice__if-elseif.cir": ["i(V1)"]}  # -1/300 A: the nested branch R1 = 300 ohm
#: decks whose transient is compared too: (tstep, tstop) [s]
TRANSIENTS = {"pyspice__small-signal-amplifier.cir": (1e-5, 4e-3)}


def _deck(name: str):
    path = CORPUS / name
    if not path.is_file():
        pytest.skip(f"{name} is not in the corpus")
    text = path.read_text(encoding="utf-8", errors="replace")
    return text, netc.load(path)


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_deck_agrees_with_ngspice(name):
    text, circuit = _deck(name)
    _, sweep, op = CASES[name]
    signals = [f"v({node})" for node in circuit.nodes] + CURRENTS.get(name, [])
    if op:
        theirs = ngspice.run_op(text, signals)
        ours = netc.operating_point(circuit)
        for signal in signals:
            assert ours[signal] == pytest.approx(theirs[signal], rel=1e-6, abs=1e-9), signal
    if sweep is not None and any(e.kind in ("vsource", "isource") and e.ac_magnitude for e in circuit.elements):
        freqs, theirs = ngspice.run_ac(text, signals, sweep)
        _, ours = netc.ac(circuit, freqs, outputs=signals)
        for signal in signals:
            scale = max(np.abs(theirs[signal]).max(), 1e-12)
            assert np.abs(ours[signal] - theirs[signal]).max() <= 1e-6 * scale, signal
    if name in TRANSIENTS:
        tstep, tstop = TRANSIENTS[name]
        _, theirs = ngspice.run_tran(text, signals, tstep, tstop, tmax=tstep / 10)
        _, ours = netc.transient(circuit, tstep=tstep, tstop=tstop, outputs=signals)
        for signal in signals:
            expected = theirs[signal]
            assert np.abs(ours[signal][: expected.size] - expected).max() <= 1e-3 * np.abs(expected).max(), signal


def test_an_rf_port_deck_has_a_model_with_its_terminations():
    # Tschebyschef-LP: both ports terminate the ladder in 50 ohm, so the DC gain to v(out) is 1/2
    _, circuit = _deck("ngspice__Tschebyschef-LP.cir")
    [h] = netc.transfer_functions(circuit, inputs=["V1"], outputs=["v(out)"])
    assert h.dc_gain == pytest.approx(0.5, rel=1e-12)


@pytest.mark.parametrize("name", ["pyspice__test_pole_zero.cir", "pyspice__ac-coupled-amplifier.cir"])
def test_a_control_block_without_endc_is_read_to_the_end(name):
    path = CORPUS / name
    if not path.is_file():
        pytest.skip(f"{name} is not in the corpus")
    try:
        circuit = netc.load(path)
    except netc.NetlistError as exc:  # ac-coupled-amplifier has a BJT: refused, but not for its .control
        assert not any(".control" in d.message for d in exc.errors)
        return
    assert any(w.message.startswith(".control has no .endc") for w in circuit.warnings)
