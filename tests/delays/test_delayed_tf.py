"""``tf`` of circuits with lines: G(s) e^{-s T} when the delay factors out, checked against closed forms."""

import json

import numpy as np
import pytest

import netc
from tests.cli.running import run

TD, TAU = 1e-9, 50 * 1e-12  # the load's R C: 50 ohm, 1 pF
S = 2j * np.pi * np.array([1e6, 2.7e8, 3.1e9])


def functions(deck: str, outputs):
    return {h.output: h for h in netc.transfer_functions(netc.parse("t\n" + deck), outputs=outputs)}


def test_a_matched_line_is_half_a_pure_delay():
    h = functions(f"V1 in 0 AC 1\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 50\n", ["v(a)", "v(b)"])
    assert h["v(b)"].delay == pytest.approx(TD, rel=1e-15) and h["v(a)"].delay == 0
    np.testing.assert_allclose(h["v(b)"](S), 0.5 * np.exp(-S * TD), rtol=1e-12)
    assert h["v(b)"].num.tolist() == pytest.approx([0.5]) and h["v(b)"].den.tolist() == [1.0]


def test_a_matched_source_absorbs_the_reflection_of_any_load():
    """v(b) = e^{-sT} (1 + G_L) / 2 with Z_L = R || C = Z0 / (1 + s tau): e^{-sT} / (2 + s tau)."""
    h = functions(f"V1 in 0 AC 1\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 50\nC2 b 0 1p\n", ["v(b)"])["v(b)"]
    assert h.delay == pytest.approx(TD, rel=1e-15)
    np.testing.assert_allclose(h.poles, [-2 / TAU], rtol=1e-12)
    np.testing.assert_allclose(h(S), np.exp(-S * TD) / (2 + S * TAU), rtol=1e-12)


def test_matched_lines_in_cascade_add_their_delays():
    deck = f"V1 in 0 AC 1\nR1 in a 75\nT1 a 0 b 0 Z0=75 TD={TD:g}\nT2 b 0 c 0 Z0=75 TD=0.3n\nT3 c 0 d 0 Z0=75 TD=0.3n\n"
    h = functions(deck + "R2 d 0 75\n", ["v(d)"])["v(d)"]
    assert h.delay == pytest.approx(TD + 0.6e-9, rel=1e-12)
    np.testing.assert_allclose(h(S), 0.5 * np.exp(-S * (TD + 0.6e-9)), rtol=1e-12)


def test_a_current_into_a_matched_line():
    h = functions(f"I1 0 a AC 1\nR1 a 0 100\nT1 a 0 b 0 Z0=100 TD={TD:g}\nR2 b 0 100\n", ["v(b)", "i(R2)"])
    np.testing.assert_allclose(h["v(b)"](S), 50 * np.exp(-S * TD), rtol=1e-12)  # 100 || 100, then delayed
    np.testing.assert_allclose(h["i(R2)"](S), 0.5 * np.exp(-S * TD), rtol=1e-12)


@pytest.mark.parametrize(
    "deck, output",
    [
        (f"V1 in 0 AC 1\nR1 in a 10\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 200\n", "v(b)"),  # reflections both ends
        (f"V1 in 0 AC 1\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 50\nC2 b 0 1p\n", "v(a)"),  # 1 + G e^-2sT
    ],
)
def test_a_delay_inside_the_fraction_is_refused_offering_pade(deck, output):
    with pytest.raises(netc.CircuitError) as caught:
        netc.transfer_functions(netc.parse("t\n" + deck), outputs=[output])
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span.line == 4 and diagnostic.message.startswith(f"{output}/V1: the lines' delay does not factor")
    assert "--pade N" in diagnostic.hint


def test_the_command_prints_it_as_the_notes_write_it(capsys, tmp_path):
    deck = tmp_path / "line.cir"
    deck.write_text(f"t\nV1 in 0 AC 1\nR1 in a 50\nT1 a 0 b 0 Z0=50 TD={TD:g}\nR2 b 0 50\n.print ac v(b)\n")
    status, out, _ = run(capsys, "tf", deck)
    assert status == 0
    assert out.splitlines()[:4] == [
        "H(s) = v(b)/V1",
        "  = G(s) e^(-s T), a pure delay T = 1e-09 s",
        "G(s) = (0.5) / (1)",
        "  = 0.5",
    ]
    status, out, _ = run(capsys, "tf", deck, "--format", "json")
    [entry] = json.loads(out)["transfer_functions"]
    assert status == 0 and entry["delay"] == pytest.approx(TD) and entry["num"] == pytest.approx([0.5])
