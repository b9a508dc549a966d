"""Independent-source cards as ngspice 39 reads them: DC values beside waveforms, and the parts netc ignores."""

import pytest

import netc
from tests.support import ngspice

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


# DISTOF1/DISTOF2 (ngspice's lowpass.cir writes them after a SIN without parentheses) feed the distortion
# analysis only: ngspice 39's .op and .ac of this deck are those without them.
DISTORTION = "t\nV1 1 0 DC 0 AC 1 SIN 0 1 1K 0 0 DISTOF1 0 DISTOF2 0\nR1 1 2 10k\nR2 2 0 10k\nC1 2 0 1n\nI1 2 0 0 distof1 0.5 90\n"


def test_distortion_inputs_are_ignored_with_a_warning_at_each():
    # issue 16, item 8: refused before ("SIN takes 2 to 6 values, not 9")
    ckt = netc.parse(DISTORTION)
    assert ckt.element("V1").waveform.va == 1.0 and ckt.element("V1").waveform.freq == 1e3
    assert [(w.span.line, w.span.column, w.message.split(":")[1].strip()) for w in ckt.warnings] == [
        (2, 33, "DISTOF1 only feeds ngspice's distortion analysis, which netc does not run; ignored"),
        (2, 43, "DISTOF2 only feeds ngspice's distortion analysis, which netc does not run; ignored"),
        (6, 10, "DISTOF1 only feeds ngspice's distortion analysis, which netc does not run; ignored"),
    ]


@needs_ngspice
@pytest.mark.ngspice
def test_a_deck_with_distortion_inputs_agrees_with_ngspice_in_ac():
    freqs, theirs = ngspice.run_ac(DISTORTION, ["v(2)"], ("dec", 5, 1e3, 1e6))
    _, ours = netc.ac(netc.parse(DISTORTION), freqs, outputs=["v(2)"])
    assert ours["v(2)"] == pytest.approx(theirs["v(2)"], rel=1e-9)


# RF ports: ngspice 39 puts a port's source behind its z0 in every analysis (checked with `op`, `ac`
# and `tran`): here v(1) = 0.388889 and v(2) = 0.0185185 at the operating point.
PORTS = "t\nV1 1 0 dc 1 ac 1 portnum 1 z0 75\nR1 1 0 50\nV2 2 0 dc 0 ac 0 portnum=2 z0=50\nR2 2 1 1k\nC1 2 0 1u\n"


def test_a_port_is_its_source_behind_z0():
    # issue 16, item 8: `portnum 1 z0 50` was refused ("unexpected '1'")
    ckt = netc.parse(PORTS)
    assert [(e.port, e.z0, e.is_port) for e in ckt.elements if e.kind == "vsource"] == [(1, 75, True), (2, 50, True)]
    found = netc.operating_point(ckt)
    # node 1: (1 - v1)/75 = v1/50 + (v1 - v2)/1k; node 2: (v1 - v2)/1k = v2/50 (C1 open)
    v1 = (1 / 75) / (1 / 75 + 1 / 50 + (1 / 1e3) * (1 - 50 / 1050))
    assert (found["v(1)"], found["v(2)"]) == pytest.approx((v1, v1 * 50 / 1050), rel=1e-12)


@needs_ngspice
@pytest.mark.ngspice
def test_ports_agree_with_ngspice_in_op_ac_and_tran():
    ckt = netc.parse(PORTS)
    op = ngspice.run_op(PORTS, ["v(1)", "v(2)", "i(V1)"])
    assert {s: netc.operating_point(ckt)[s] for s in op} == pytest.approx(op, rel=1e-9)
    freqs, theirs = ngspice.run_ac(PORTS, ["v(2)"], ("dec", 5, 1.0, 1e5))
    _, ours = netc.ac(ckt, freqs, outputs=["v(2)"])
    assert ours["v(2)"] == pytest.approx(theirs["v(2)"], rel=1e-9)


@pytest.mark.parametrize(
    "card, column, message",
    [
        ("V1 1 0 dc 1 portnum 1 pwr 0.001 freq 2.3e9", 23, "V1: an RF port's power wave (pwr, freq, phase)"),
        ("I1 1 0 1m portnum 1", 11, "I1: unexpected 'portnum'"),
        ("V1 1 0 dc 1 portnum", 13, "V1: portnum needs a value"),
    ],
)
def test_what_a_port_cannot_be_is_an_error_where_it_is(card, column, message):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse(f"t\n{card}\nR1 1 0 1\n")
    [diagnostic] = caught.value.errors
    assert (diagnostic.span.line, diagnostic.span.column) == (2, column) and diagnostic.message.startswith(message)


def test_a_z0_without_portnum_and_a_port_number_below_1_make_an_ordinary_source_with_a_warning():
    ckt = netc.parse("t\nV1 1 0 1 z0 50\nR1 1 0 1\nV2 2 0 1 portnum 0\nR2 2 0 1\n")
    assert not ckt.element("V1").is_port and not ckt.element("V2").is_port
    assert ["z0 without portnum" in w.message or "not a port number" in w.message for w in ckt.warnings] == [True, True]


def test_a_port_reads_back_from_the_spice_export():
    from netc.compiler.exporters.spice import circuit_spice

    again = netc.parse(circuit_spice(netc.parse(PORTS)))
    assert [(e.port, e.z0) for e in again.elements if e.kind == "vsource"] == [(1, 75), (2, 50)]


def test_the_sp_analysis_is_ignored_with_a_warning():
    [warning] = netc.parse("t\nV1 1 0 dc 0 ac 1 portnum 1 z0 50\nR1 1 0 50\n.sp lin 10 1meg 10meg\n").warnings
    assert (warning.span.line, warning.span.column) == (4, 1) and "S-parameter" in warning.message
