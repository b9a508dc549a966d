"""ngspice's vector forms vdb vm vp vr vi (and idb im ip ir ii) wherever a signal is accepted."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import netc
from netc.netlist.signals import Signal, parse_signal
from tests.cli.running import run
from tests.support import ngspice

RC = "rc\nV1 1 0 AC 1 DC 1\nR1 1 2 1k\nC1 2 0 1u\n"
CORNER = 1 / (2 * math.pi * 1e3 * 1e-6)  # 1/(2 pi R C): v(2) = 1/(1 + j) there


@pytest.mark.parametrize(
    "text, signal, shown",
    [("vdb(out)", Signal("v", "out", None, None, "db"), "vdb(out)"),
     ("VP(a,b)", Signal("v", "a", "b", None, "p"), "vp(a,b)"),
     ("im(R1)", Signal("i", "R1", None, None, "m"), "im(R1)"), ("vi(gnd)", Signal("v", "0", None, None, "i"), "vi(0)")],
)  # fmt: skip
def test_vector_forms_parse_and_print_in_lower_case(text, signal, shown):
    assert parse_signal(text) == signal
    assert str(signal) == shown


def test_forms_at_the_corner_of_an_rc_low_pass_have_ngspice_meaning():
    # v(2) = 1/(1 + j): |v| = 1/sqrt 2, -3.0103 dB, phase -pi/4 rad (ngspice 39's .meas ac MAX vp(2)
    # prints -7.853982e-01 there), Re 1/2, Im -1/2; i(V1) = -(1 - v(2))/R = -(1 + j)/2k... of phase -3 pi/4
    freqs, y = netc.ac(netc.parse(RC), [CORNER], outputs=["vdb(2)", "vm(2)", "vp(2)", "vr(2)", "vi(2)", "ip(V1)"])
    expected = {"vdb(2)": -10 * math.log10(2), "vm(2)": 2**-0.5, "vp(2)": -math.pi / 4, "vr(2)": 0.5,
                "vi(2)": -0.5, "ip(V1)": -3 * math.pi / 4}  # fmt: skip
    for name, value in expected.items():
        assert y[name][0] == pytest.approx(value, rel=1e-12), name
        assert y[name].imag[0] == 0.0


@pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")
def test_forms_match_ngspice_over_a_sweep():
    freqs, theirs = ngspice.run_ac(RC, ["v(2)", "i(V1)"], ("dec", 5, 10.0, 1e5))
    _, ours = netc.ac(netc.parse(RC), freqs, outputs=["vdb(2)", "vp(2)", "vm(2)", "idb(V1)"])
    np.testing.assert_allclose(ours["vdb(2)"].real, 20 * np.log10(np.abs(theirs["v(2)"])), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ours["vp(2)"].real, np.angle(theirs["v(2)"]), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(ours["vm(2)"].real, np.abs(theirs["v(2)"]), rtol=1e-6)
    np.testing.assert_allclose(ours["idb(V1)"].real, 20 * np.log10(np.abs(theirs["i(V1)"])), rtol=1e-6)


def test_print_card_forms_are_the_default_outputs(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC + f".ac lin 1 {CORNER!r} {CORNER!r}\n.print ac vdb(2) vp(2)\n")
    status, out, err = run(capsys, "ac", path, "--format", "json")
    data = json.loads(out)
    assert status == 0 and "ignored" not in err
    assert list(data["outputs"]) == ["vdb(2)", "vp(2)"]
    assert data["outputs"]["vdb(2)"] == {"re": [pytest.approx(-10 * math.log10(2))], "im": [0.0]}


def test_forms_of_real_responses_in_tran_and_dc():
    ckt = netc.parse("div\nV1 1 0 -2\nR1 1 2 1k\nR2 2 0 1k\n.dc V1 -2 2 2\n")
    result = netc.dc_sweep(ckt, outputs=["vdb(2)", "vp(2)", "vr(2)", "vi(2)"])
    # v(2) = V1/2 = -1, 0, 1: 0 dB, -inf, 0 dB; phase pi (a negative real), 0, 0
    assert result.outputs["vdb(2)"].tolist() == [0.0, -math.inf, 0.0]
    assert result.outputs["vp(2)"].tolist() == [math.pi, 0.0, 0.0]
    assert result.outputs["vr(2)"].tolist() == [-1.0, 0.0, 1.0] and result.outputs["vi(2)"].tolist() == [0.0] * 3
    time, y = netc.transient(netc.parse(RC), tstep=1e-3, tstop=2e-3, outputs=["vm(2)", "v(2)"])
    assert np.array_equal(y["vm(2)"], np.abs(y["v(2)"]))


def test_ac_text_shows_a_vector_form_as_its_value(capsys, tmp_path):
    path = tmp_path / "rc.cir"
    path.write_text(RC + f".ac lin 1 {CORNER!r} {CORNER!r}\n")
    status, out, _ = run(capsys, "ac", path, "--output", "vp(2)", "--output", "v(2)")
    header, row = out.splitlines()
    assert header.split() == ["freq", "[Hz]", "vp(2)", "|v(2)|", "[dB]", "arg", "v(2)", "[deg]"]
    assert float(row.split()[1]) == pytest.approx(-math.pi / 4, rel=1e-9)
