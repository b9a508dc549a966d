"""Device noise at the operating point: diode, BJT, MOSFET and JFET generators against a closed form and ngspice 39.

Regression: the noise of a circuit with devices was that of its small-signal
circuit's resistors alone (each series resistance under its own name, ``D1.rs``,
and no shot, channel or flicker noise): a diode biased by a current came out
five times too quiet. The decks are the project's own; ngspice runs them at
tight tolerances, so that both operating points agree to far below the 1e-6
the spectra are held to.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import netc
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

K, Q, KELVIN = 1.38064852e-23, 1.6021766208e-19, 273.15  # ngspice's Boltzmann constant, electron charge, 0 C
TIGHT = ".options reltol=1e-9 vntol=1e-12 abstol=1e-15"

DIODE = """diode biased by a current
I1 0 1 DC 1m AC 1
D1 1 0 dmod area=2 m=3
R1 1 0 10k
.model dmod D(IS=1e-14 RS=10 KF=1e-16 AF=1.2 CJO=1p)
.noise v(1) I1 dec 5 10 1meg 1
"""
COMMON_EMITTER = """common-emitter amplifier
VCC vcc 0 DC 12
VIN in 0 DC 0 AC 1
RS in b1 600
C1 b1 b 10u
R1 vcc b 47k
R2 b 0 10k
Q1 c b e qmod area=2
RC vcc c 4.7k
RE e 0 1k
CE e 0 100u
.model qmod NPN(IS=1e-15 BF=150 VAF=80 RB=120 IRB=1e-4 RBM=15 RC=4 RE=1.5 CJE=20p CJC=8p TF=0.4n KF=2e-15 AF=1.25)
.noise v(c) VIN dec 5 10 10meg 1
"""
COMMON_SOURCE = """CMOS common-source stage with a PMOS load
VDD vdd 0 DC 5
VIN in 0 DC 1.2 AC 1
M1 out in 0 0 nmod W=20u L=2u m=2
M2 out pb vdd vdd pmod W=40u L=2u
VPB pb 0 DC 3.6
.model nmod NMOS(VTO=0.7 KP=110u GAMMA=0.4 LAMBDA=0.04 PHI=0.7 TOX=2e-8 LD=0.1u RD=20 RS=10 CGSO=0.3n CGDO=0.3n
+ CBD=5f CBS=5f KF=3e-26 AF=1.2)
.model pmod PMOS(VTO=-0.8 KP=40u GAMMA=0.5 LAMBDA=0.05 PHI=0.7 RD=30 RS=30 CGDO=0.3n KF=1e-26)
.noise v(out) VIN dec 5 10 100meg 1
"""
JFET = """JFET common-source stage
VDD vdd 0 DC 15
VIN in 0 DC 0 AC 1
RG in g 1meg
J1 d g s jmod area=1.5 m=2
RD vdd d 3.3k
RS s 0 470
CS s 0 47u
.model jmod NJF(VTO=-2 BETA=1.3m LAMBDA=0.01 RD=15 RS=12 CGS=3p CGD=1.5p IS=1e-14 KF=5e-17 AF=1.1)
.noise v(d) VIN dec 5 1 10meg 1
"""
DECKS = {"diode": DIODE, "common emitter": COMMON_EMITTER, "cmos common source": COMMON_SOURCE, "jfet": JFET}


def test_a_diode_without_series_resistance_has_shot_and_flicker_noise_across_its_junction():
    text = "d\nI1 0 1 DC 1m AC 1\nD1 1 0 dmod\nR1 1 0 10k\n.model dmod D(IS=1e-14 KF=1e-16 AF=1.2)\n"
    circuit = netc.parse(text + TIGHT + "\n.noise v(1) I1 dec 1 10 1k\n")
    op = netc.operating_point(circuit)
    result = netc.noise(circuit)
    assert set(result.contributions) == {"D1", "R1"}
    current, g = op["@d1[id]"], op["@d1[gd]"]
    impedance = 1 / (g + 1 / 10e3)  # no capacitance: the junction's conductance beside R1 at every frequency
    for f, d1, r1 in zip(result.freq, result.contributions["D1"], result.contributions["R1"]):
        assert d1 == pytest.approx((2 * Q * current + 1e-16 * current**1.2 / f) * impedance**2, rel=1e-12)
        assert r1 == pytest.approx(4 * K * (27 + KELVIN) / 10e3 * impedance**2, rel=1e-12)


def test_a_series_resistance_is_its_devices_noise_not_a_resistors():
    circuit = netc.parse(DIODE.replace("area=2 m=3", "") + TIGHT + "\n")
    result = netc.noise(circuit)
    assert set(result.contributions) == {"D1", "R1"}  # not D1.rs
    quiet = netc.noise(netc.parse(DIODE.replace("area=2 m=3", "").replace("RS=10", "RS=0") + TIGHT + "\n"))
    assert np.all(result.contributions["D1"] > quiet.contributions["D1"])


@pytest.mark.ngspice
@needs_ngspice
@pytest.mark.parametrize("name", DECKS)
def test_spectra_contributions_and_totals_match_ngspice(name):
    text = DECKS[name]
    lines = text.strip().splitlines()
    card = next(line for line in lines if line.lower().startswith(".noise"))
    cards = [line for line in lines[1:] if line is not card] + [TIGHT]
    run = ngspice.run_deck("noise deck", cards, [card[1:], "setplot noise1"])
    assert run.failure is None, run.stderr
    (_, totals), (_, spectra) = run.plots[-2], run.plots[-1]
    result = netc.noise(netc.parse(text + TIGHT + "\n"))
    np.testing.assert_allclose(result.freq, spectra["frequency"], rtol=1e-12)
    np.testing.assert_allclose(result.onoise, spectra["onoise_spectrum"], rtol=1e-6)
    np.testing.assert_allclose(result.inoise, spectra["inoise_spectrum"], rtol=1e-6)

    def total(key: str) -> float:
        (value,) = [v[0] for k, v in totals.items() if k in (f"v({key})", f"i({key})")]
        return value

    for element, density in result.contributions.items():
        np.testing.assert_allclose(np.sqrt(density), spectra[f"onoise_{element.lower()}"], rtol=1e-6)
        assert result.contribution_totals[element] == pytest.approx(total(f"onoise_total_{element.lower()}"), rel=1e-6)
    assert result.onoise_total == pytest.approx(total("onoise_total"), rel=1e-6)
    assert result.inoise_total == pytest.approx(total("inoise_total"), rel=1e-6)
    devices = {e.name for e in netc.parse(text).elements if e.kind in ("diode", "bjt", "mosfet", "jfet")}
    assert devices <= set(result.contributions) and all(math.isfinite(t) for t in result.contribution_totals.values())
