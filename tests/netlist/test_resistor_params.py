"""The resistor's instance parameters as ngspice 39 reads them: ac=, m=, scale=, tc1=, tc2=, tce=, temp=, dtemp=, noisy=."""

import numpy as np
import pytest

import netc
from netc.compiler.exporters.spice import circuit_spice
from tests.support import ngspice

from .ngspice_probe import device_values, needs_ngspice

# One 1 V source, each resistor from its own node 1k to ground behind R0k = 1k, so v(k) = Rk / (1k + Rk).
# The resistances, by ngspice 39's rule (netc.netlist.resistors): factor 1 + tc1 dT + tc2 dT^2 (or
# 1.01^(tce dT)), dT = (temp or T + dtemp) - tnom, R factor scale / m; here T = 37 (.temp), tnom = 27.
CARDS = {
    "m=2": ("10k m=2", 5e3),
    "scale=2": ("10k scale=2", 20e3),
    "tc1 at the circuit's 37 degrees": ("10k tc1=0.01", 10e3 * 1.1),
    "tc1 tc2 at 37": ("10k tc1=0.01 tc2=0.001", 10e3 * (1 + 0.1 + 0.1)),
    "tc= is tc1=": ("10k tc=0.01", 10e3 * 1.1),
    "tc1 at temp=47": ("10k tc1=0.01 temp=47", 10e3 * 1.2),
    "tc1 at 37 + dtemp=10": ("10k tc1=0.01 dtemp=10", 10e3 * 1.2),
    "temp= wins over dtemp=": ("10k tc1=0.01 temp=47 dtemp=5", 10e3 * 1.2),
    "tce at 37 + dtemp=10": ("10k tce=0.7 dtemp=10", 10e3 * 1.01 ** (0.7 * 20)),
    "tce wins over tc1": ("10k tc1=0.5 tce=0.7", 10e3 * 1.01**7),
    "all at once": ("5k ac=15k m=2 scale=3 tc1=0.01", 5e3 * 1.1 * 3 / 2),
    "noisy=0 changes nothing": ("10k noisy=0", 10e3),
}
DECK = "V1 in 0 DC 1 AC 1\n.temp 37\n" + "".join(
    f"R0{k} in {k} 1k\nR{k} {k} 0 {card}\n" for k, (card, _) in enumerate(CARDS.values(), 1)
)
VOLTAGES = {f"v({k})": r / (1e3 + r) for k, (_, r) in enumerate(CARDS.values(), 1)}


def test_resistor_parameters_give_ngspices_resistances():
    # issue 16, item 8: refused before ("parameter 'tc1' is not supported", "unexpected 'ac'")
    ckt = netc.parse("t\n" + DECK)
    resistances = {name: ckt.element(f"R{k}").resistance for k, name in enumerate(CARDS, 1)}
    assert resistances == pytest.approx({name: r for name, (_, r) in CARDS.items()}, rel=1e-14)


@needs_ngspice
@pytest.mark.ngspice
def test_the_operating_point_agrees_with_ngspice():
    ours = netc.operating_point(netc.parse("t\n" + DECK))
    theirs = device_values(DECK, list(VOLTAGES))
    assert {s: ours[s] for s in VOLTAGES} == pytest.approx(theirs, rel=1e-6)
    assert theirs == pytest.approx(VOLTAGES, rel=1e-6)


def test_options_temp_and_tnom_set_the_temperatures():
    for options, factor in ((".options temp=47", 1.2), (".options tnom=17", 1.1), (".temp 27", 1.0), ("", 1.0)):
        ckt = netc.parse(f"t\nV1 1 0 1\nR1 1 0 10k tc1=0.01\n{options}\n")
        assert ckt.element("R1").resistance == pytest.approx(10e3 * factor, rel=1e-14), options


# AC resistance: ngspice 39's res_partition.cir idea, with m and scale: DC 5k*3/2, AC 15k*3/2
AC_DECK = "t\nV1 1 0 DC 1 AC 1\nR1 1 2 5k\nR2 2 0 5k ac=15k m=2 scale=3\nC1 2 0 10n\n"


def test_ac_resistance_is_the_ac_analysis_resistance_only():
    ckt = netc.parse(AC_DECK)
    assert (ckt.element("R2").resistance, ckt.element("R2").ac_resistance) == (7500.0, 22500.0)
    [warning] = ckt.warnings
    assert (warning.span.line, warning.span.column) == (
        4,
        1,
    ) and "used by the AC and noise analyses and by the small-signal models" in warning.message
    assert netc.operating_point(ckt)["v(2)"] == pytest.approx(7.5 / 12.5, rel=1e-12)
    freqs = np.array([100.0, 1e3, 1e4])
    _, found = netc.ac(ckt, freqs, outputs=["v(2)"])
    s = 2j * np.pi * freqs  # 5k in series, 22.5k in parallel with 10 nF
    assert found["v(2)"] == pytest.approx(1 / (1 + 5e3 * (1 / 22.5e3 + s * 10e-9)), rel=1e-12)


@needs_ngspice
@pytest.mark.ngspice
def test_ac_resistance_agrees_with_ngspice_in_op_and_ac():
    ckt = netc.parse(AC_DECK)
    assert netc.operating_point(ckt)["v(2)"] == pytest.approx(ngspice.run_op(AC_DECK, ["v(2)"])["v(2)"], rel=1e-9)
    freqs, theirs = ngspice.run_ac(AC_DECK, ["v(2)"], ("dec", 5, 100.0, 1e5))
    _, ours = netc.ac(ckt, freqs, outputs=["v(2)"])
    assert ours["v(2)"] == pytest.approx(theirs["v(2)"], rel=1e-9)


def test_an_equal_ac_resistance_is_no_ac_resistance():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 0 10k ac=5k m=2 scale=0.5\nR2 1 0 1k ac=1k\n")
    assert ckt.element("R1").resistance == 2500.0 and ckt.element("R1").ac_resistance == 1250.0
    assert ckt.element("R2").ac_resistance is None and len(ckt.warnings) == 1


@pytest.mark.parametrize(
    "card, column, message",
    [
        ("R1 1 0 1k temp=50", 1, "R1: temp= and dtemp= change nothing without tc1=, tc2= or tce="),
        ("R1 1 0 1k tc1=1m temp=50 dtemp=3", 1, "R1: temp= is given, so dtemp= is ignored"),
    ],
)
def test_parameters_that_change_nothing_are_warned_where_they_are(card, column, message):
    [warning] = netc.parse(f"t\nV1 1 0 1\n{card}\n").warnings
    assert (warning.span.line, warning.span.column) == (3, column) and warning.message.startswith(message)


def test_noisy_zero_is_read_without_a_warning_for_the_noise_analysis():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 0 1k noisy=0\nR2 1 0 1k noisy=1\n")
    assert not ckt.warnings and ckt.element("R1").noisy is False and ckt.element("R2").noisy is True


@pytest.mark.parametrize("card", ["R1 1 0 1k m=0", "R1 1 0 1k m=-2", "R1 1 0 1k scale=0"])
def test_a_multiplier_that_leaves_no_resistance_is_an_error_at_the_card(card):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(f"t\nV1 1 0 1\n{card}\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (3, 1)


def test_parameters_are_evaluated_per_instance():
    text = "t\nV1 1 0 1\nX1 1 0 r n=2\nX2 1 0 r n=4\n.subckt r a b n=1\nR1 a b 1k m={n} tc1=0.01 dtemp=10\n.ends\n"
    ckt = netc.parse(text)
    assert ckt.element("X1.R1").resistance == pytest.approx(550.0) and ckt.element("X2.R1").resistance == pytest.approx(
        275.0
    )


def test_the_spice_export_writes_the_resistances_and_reads_back_the_same():
    ckt = netc.parse(AC_DECK)
    exported = circuit_spice(ckt)
    assert "R2 2 0 7500.0 AC=22500.0" in exported
    again = netc.parse(exported)
    assert [(e.name, e.value) for e in again.elements] == [(e.name, e.value) for e in ckt.elements]
    assert again.element("R2").ac_resistance == 22500.0
