"""Independent-source cards as ngspice 39 reads them: DC values beside waveforms, and the parts netc ignores."""

import pytest

import netc

from .ngspice_probe import device_values, needs_ngspice

# Each source drives 1k to ground; ngspice 39 (`op`) gives the voltages of DC_VALUES.
SOURCES = """v1 1 0 DC 0 PWL(0 0.9 2e-3 2)
v2 2 0 PWL(0 0.9 2e-3 2)
v3 3 0 0 PWL(0 0.9 2e-3 2)
v4 4 0 SIN(0.5 1 1k 1m 0 90)
v5 5 0 dc 0 SIN(0.5 1 1k 1m 0 90)
v6 6 0 PULSE(0.3 1 1m)
v7 7 0 EXP(0.2 1 1m)
v8 8 0 PWL(1m 0.7 2e-3 2)
""" + "".join(f"R{k} {k} 0 1k\n" for k in range(1, 9))
#: an explicit DC value, 0 included, is the DC value; without one it is the waveform at t = 0
DC_VALUES = {"v(1)": 0.0, "v(2)": 0.9, "v(3)": 0.0, "v(4)": 1.5, "v(5)": 0.0, "v(6)": 0.3, "v(7)": 0.2, "v(8)": 0.7}


def test_an_explicit_dc_0_beside_a_waveform_is_the_operating_point():
    # issue 16, item 4: `DC 0 PWL(0 0.9 ...)` gave 0.9 in netc op, 0 in ngspice
    found = netc.operating_point(netc.parse("t\n" + SOURCES))
    assert {signal: found[signal] for signal in DC_VALUES} == pytest.approx(DC_VALUES, abs=1e-15)


def test_the_dc_value_is_written_into_the_source_record():
    ckt = netc.parse("t\n" + SOURCES)
    assert [ckt.element(f"v{k}").dc for k in range(1, 9)] == pytest.approx(list(DC_VALUES.values()), abs=1e-15)


@needs_ngspice
@pytest.mark.ngspice
def test_dc_values_beside_waveforms_agree_with_ngspice():
    assert device_values(SOURCES, list(DC_VALUES)) == pytest.approx(DC_VALUES, abs=1e-12)


def test_a_source_record_without_a_dc_value_takes_its_waveform_at_t0():
    from netc.netlist.elements import VoltageSource
    from netc.netlist.waveforms import Pulse

    assert VoltageSource("V1", "1", "0", waveform=Pulse(0.3, 1.0)).dc == 0.3
    assert VoltageSource("V1", "1", "0", dc=0.0, waveform=Pulse(0.3, 1.0)).dc == 0.0
    assert VoltageSource("V1", "1", "0").dc == 0.0
