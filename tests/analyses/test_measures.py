"""``.meas`` cards for tran, ac and dc, against ``ngspice -b`` on decks written here (to 1e-4)."""

from __future__ import annotations

import json
import math
import re

import pytest

import netc
from netc.netlist.measures import LAST, Condition
from netc.netlist.signals import Signal
from tests.cli.running import run
from tests.support import ngspice

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

# a 1 kHz sine into an RC low-pass (tau = 0.1 ms); ngspice's steps held at 0.1 us so both sample finely.
# AVG takes the samples in its window as they are (no interpolation at the ends), so its window is
# chosen where either grid's samples give the same mean to 1e-4: a mean of 2 (v(3)), ends off the grids.
TRAN = """meas tran
V1 1 0 SIN(0 1 1k)
R1 1 2 1k
C1 2 0 0.1u
V2 3 0 SIN(2 1 1k)
R3 3 0 1k
.tran 0.1u 3m 0 0.1u
.meas tran vmax MAX v(2) FROM=1m TO=3m
.meas tran vmin MIN v(2)
.meas tran vpp PP v(2) FROM=0.5m
.meas tran vavg AVG v(3) FROM=0.25m TO=2.2m
.meas tran vrms RMS v(2) FROM=0.5m TO=2.2m
.meas tran vint INTEG v(2) FROM=0.5m TO=2.2m
.meas tran rise2 WHEN v(2)=0.3 RISE=2
.meas tran fall1 WHEN v(2)=0.3 FALL=1
.meas tran cross3 WHEN v(2)=0.1 CROSS=3
.meas tran crosslast WHEN v(2)=0.1 CROSS=LAST
.meas tran late WHEN v(2)=0.3 TD=1.5m RISE=1
.meas tran both WHEN v(2)=v(1) FALL=1
.meas tran found FIND v(1) WHEN v(2)=0.3 RISE=2
.meas tran at FIND v(2) AT=1.234m
.meas tran delay TRIG v(1) VAL=0.5 RISE=1 TARG v(2) VAL=0.5 RISE=1
.meas tran delay2 TRIG v(1) VAL=0 TD=1m FALL=1 TARG v(2) VAL=0 TD=1m FALL=1
.meas tran fromat TRIG AT=1m TARG v(2) VAL=0.2 RISE=1
.meas tran never WHEN v(2)=5
.end
"""
AC = """meas ac
V1 1 0 DC 0 AC 1
R1 1 2 1k
C1 2 0 1u
.ac dec 10 10 100k
.meas ac p1 FIND vp(2) AT=159.15
.meas ac p2 MAX vp(2)
.meas ac p3 WHEN vp(2)=-0.5
.meas ac m1 FIND vm(2) AT=159.15
.meas ac m2 AVG vdb(2) FROM=110 TO=900
.meas ac m3 INTEG vm(2) FROM=100 TO=1k
.meas ac m4 PP vr(2)
.meas ac m5 FIND v(2) WHEN vdb(2)=-3
.meas ac f3db WHEN vdb(2)=-3.0103
.meas ac twice param='f3db*2'
.end
"""
DC = """meas dc
V1 1 0 0
R1 1 2 1k
R2 2 0 3k
I1 0 2 1m
.dc V1 0 5 0.25
.meas dc f1 FIND v(2) AT=2.6
.meas dc w1 WHEN v(2)=2
.meas dc x1 MAX i(V1)
.meas dc a1 AVG v(2) FROM=1 TO=4
.meas dc i1 INTEG v(2) FROM=1 TO=4
.meas dc r1 RMS v(2)
.end
"""

# a nested sweep is measured over every outer value in turn (ngspice keeps it as one vector whose scale
# jumps back to the inner start): CROSS counts again in each inner sweep, RISE and FALL go on; a diode
# makes the path non-linear, and the tight options hold both operating points far below 1e-4
NESTED = """meas nested dc
V1 1 0 0
V2 4 0 0
R1 1 2 1k
D1 2 0 dmod
R2 2 4 2k
.model dmod D(IS=1e-14)
.options reltol=1e-9 vntol=1e-12 abstol=1e-15
.dc V1 0 5 0.25 V2 0 2 0.5
.meas dc w1 WHEN v(2)=0.6 CROSS=1
.meas dc w2 WHEN v(2)=0.6 CROSS=2
.meas dc r3 WHEN v(2)=0.6 RISE=3
.meas dc r5 WHEN v(2)=0.6 RISE=5
.meas dc f1 WHEN v(2)=0.6 FALL=1
.meas dc rl WHEN v(2)=0.6 RISE=LAST
.meas dc cl WHEN v(2)=0.6 CROSS=LAST
.meas dc fw FIND i(V1) WHEN v(2)=0.65 RISE=3
.meas dc tt TRIG v(2) VAL=0.3 RISE=2 TARG v(2) VAL=0.65 RISE=2
.meas dc top MAX v(2)
.meas dc mean AVG v(2)
.meas dc area INTEG v(2)
.meas dc rms RMS v(2)
.meas dc win MAX i(V1) FROM=1 TO=4
.meas dc f2 FIND v(2) AT=2.6
.end
"""
# a sweep from negative values: its crossings there count (TD is no cut-off in dc)
NEGATIVE = """meas negative dc
V1 1 0 0
R1 1 2 1k
R2 2 0 1k
.dc V1 -2 2 0.25
.meas dc w1 WHEN v(2)=-0.5
.meas dc w2 WHEN v(2)=0.25 CROSS=1
.end
"""


def test_a_nested_sweep_is_measured_over_every_outer_value():
    text = "n\nV1 1 0 0\nV2 3 0 0\nR1 1 2 1k\nR2 2 3 1k\n.dc V1 0 1 0.5 V2 0 2 1\n"
    cards = [".meas dc top MAX v(2)", ".meas dc mean AVG v(2)", ".meas dc up WHEN v(2)=0.9", ".meas dc twice WHEN v(2)=0.9 CROSS=2",
             ".meas dc at FIND v(2) AT=0.75", ".meas dc area INTEG v(2)"]  # fmt: skip
    values = netc.measure(netc.parse(text + "\n".join(cards) + "\n"), "dc")
    # v(2) = (V1 + V2) / 2 over V1 = 0, 0.5, 1 at V2 = 0, then 1, then 2: the largest is (1 + 2) / 2
    assert values["top"] == pytest.approx(1.5, abs=1e-12)
    # trapezoids along the whole path, the jumps back from V1 = 1 to 0 included, over the span 1 - 0:
    # 0.25 + 0.75 + 1.25 (each inner sweep) - 0.5 - 1 (the jumps back at 0.5 and 1 V)
    assert values["mean"] == pytest.approx(0.75, abs=1e-12) and values["area"] == pytest.approx(0.75, abs=1e-12)
    assert values["up"] == pytest.approx(0.8, abs=1e-12)  # at V2 = 1: (V1 + 1) / 2 = 0.9
    assert math.isnan(values["twice"])  # one crossing in each inner sweep: CROSS counts again in each
    assert values["at"] == pytest.approx(0.375, abs=1e-12)  # the first V1 = 0.75, at V2 = 0


def _ngspice_measures(text: str, tmp_path) -> dict[str, float]:
    """Run the deck with ngspice -b and read its 'name = value' measurement lines (failed ones: NaN)."""
    deck = tmp_path / "deck.cir"
    deck.write_text(text)
    done = ngspice._execute(["ngspice", "-b", str(deck)], timeout=60, cwd=tmp_path, home=tmp_path)
    found = {m[1]: float(m[2]) for m in re.finditer(r"^(\w+)\s+=\s+(\S+)", done.stdout + done.stderr, re.M)}
    for failed in re.findall(r"^\s*\.meas \w+ (\w+) .* failed!", done.stdout + done.stderr, re.M):
        found[failed] = math.nan
    names = re.findall(r"^\.meas \w+ (\w+)", text, re.M)
    return {name: found[name] for name in names}


@needs_ngspice
@pytest.mark.parametrize("text, analysis", [(TRAN, "tran"), (AC, "ac"), (DC, "dc"), (NESTED, "dc"), (NEGATIVE, "dc")])
def test_measurements_match_ngspice(text, analysis, tmp_path):
    theirs = _ngspice_measures(text, tmp_path)
    ours = netc.measure(netc.parse(text), analysis)
    assert set(ours) == set(theirs)
    for name, value in ours.items():
        if math.isnan(theirs[name]):
            assert math.isnan(value), name
        else:
            assert value == pytest.approx(theirs[name], rel=1e-4, abs=1e-9), name


def test_a_when_card_reads_as_ngspice_writes_it():
    (card,) = netc.parse("t\nV1 1 0 1\nR1 1 0 1k\n.meas tran t1 WHEN v(1) = 0.3 TD=1m CROSS=LAST\n").measures
    assert (card.analysis, card.name, card.kind) == ("tran", "t1", "when")
    assert card.condition == Condition(Signal("v", "1"), 0.3, None, None, 1e-3, "cross", LAST)


@pytest.mark.parametrize(
    "card, message",
    [(".meas tran", "write .meas"), (".meas noise x MAX v(1)", "write .meas"), (".meas tran x BOGUS v(1)", "unknown"),
     (".meas tran x MAX", "signal is missing"), (".meas tran x MAX v(1) FROM=x", "cannot read 'x'"),
     (".meas tran x TRIG v(1) VAL=1", "TARG"), (".meas tran x WHEN v(1)", "SIG=VALUE"),
     (".meas tran x FIND v(1)", "AT= or WHEN"), (".meas tran x WHEN v(1)=1 RISE=0", "at least 1"),
     (".meas tran x MAX w(1)", "cannot read the signal")],
)  # fmt: skip
def test_a_bad_meas_card_is_a_positioned_error(card, message):
    with pytest.raises(netc.NetlistError, match=re.escape(message)) as caught:
        netc.parse(f"t\nV1 1 0 1\nR1 1 0 1k\n{card}\n")
    assert caught.value.diagnostics[-1].span.line == 4


def test_a_meas_of_a_missing_node_is_a_positioned_error():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 0 1k\n.tran 1m 2m\n.meas tran x MAX v(nowhere)\n")
    with pytest.raises(netc.CircuitError, match="nowhere") as caught:
        netc.measure(ckt, "tran")
    assert caught.value.diagnostics[0].span.line == 5


def test_tran_json_and_text_carry_the_measurements(capsys, tmp_path):
    path = tmp_path / "m.cir"
    path.write_text(AC.replace(".end", ".tran 0.1m 1m\n.meas tran top MAX v(1)\n.end"))
    status, out, _ = run(capsys, "ac", path, "--format", "json", "--output", "v(2)")
    data = json.loads(out)
    assert status == 0 and list(data["measurements"])[:2] == ["p1", "p2"] and "top" not in data["measurements"]
    assert data["measurements"]["f3db"] == pytest.approx(1 / (2 * math.pi * 1e-3), rel=2e-3)  # linear in f
    status, out, _ = run(capsys, "tran", path)
    assert status == 0 and "Measurements for Transient Analysis" in out
    assert re.search(r"^top\s+=  0\.000000e\+00$", out, re.M)  # V1 has no transient value: DC 0


def test_each_step_is_measured(capsys, tmp_path):
    path = tmp_path / "m.cir"
    path.write_text(DC)
    status, out, _ = run(capsys, "dc", path, "--param", "R2=1k,3k", "--format", "json")
    steps = json.loads(out)["steps"]
    # v(2) at V1 = 2.6: (V1/R1 + 1m) R1 R2 / (R1 + R2)
    expected = [(2.6e-3 + 1e-3) * 1e3 * r2 / (1e3 + r2) for r2 in (1e3, 3e3)]
    assert [s["measurements"]["f1"] for s in steps] == pytest.approx(expected, rel=1e-12)


def test_a_param_measurement_netc_cannot_read_is_warned_and_dropped():
    ckt = netc.parse("t\nV1 1 0 AC 1\nR1 1 0 1k\n.meas ac ok param='1+2'\n.meas ac pick param='ddt(2)'\n")
    assert [card.name for card in ckt.measures] == ["ok"]
    assert ckt.warnings[0].span.line == 5 and "ignored" in ckt.warnings[0].message
