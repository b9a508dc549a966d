"""The non-linear transient's semantics: closed forms, charge conservation, .ic and uic, breakpoints, errors."""

from __future__ import annotations

import numpy as np
import pytest

import netc
from netc.netlist.diagnostics import CircuitError
from netc.solvers.ntran import simulate
from netc.solvers.timegrid import output_grid

TIGHT = ".options reltol=1e-9 abstol=1e-14 vntol=1e-10\n"
DIODE = ".model dm d(is=1e-14 cjo=10p)\n"


def _run(text: str, *, tstep: float, tstop: float, uic: bool = False, outputs=None):
    circuit = netc.parse(text)
    grid = output_grid(tstep, tstop)
    return simulate(circuit, grid=grid, tstep=tstep, tstop=tstop, tmax=tstep, uic=uic, outputs=outputs)


@pytest.mark.parametrize("method", ["trap", "gear"])
def test_reverse_biased_diode_leaves_an_rc_charging_as_its_closed_form(method):
    """Behind a reverse-biased diode (IS = 1e-14: 1e-14 A) an RC charges as 1 - exp(-t / RC)."""
    text = (
        f"rc\nV1 1 0 PULSE(0 1 0 1n 1n 1 2)\nR1 1 2 1k\nC1 2 0 1u\nD1 0 2 dm\n{DIODE}{TIGHT}.options method={method}\n"
    )
    time, y, _ = _run(text, tstep=1e-4, tstop=5e-3, outputs=["v(2)"])
    # the ramp of 1 ns shifts the response by 0.5 ns: exp(-(t - 0.5n) / RC) to 1e-6
    expected = np.where(time > 0, 1 - np.exp(-(time - 0.5e-9) / 1e-3), 0.0)
    assert np.max(np.abs(y["v(2)"] - expected)) <= 2e-5


def test_charge_is_conserved_on_a_capacitive_loop():
    """C1 discharges through D1 into C2, nothing else: C1 v(a) + C2 v(b) stays at its start to rounding."""
    text = f"loop\nC1 a 0 1u IC=5\nD1 a b dm\nC2 b 0 2u IC=0\n{DIODE}"
    time, y, trajectory = _run(text, tstep=1e-6, tstop=2e-4, uic=True, outputs=["v(a)", "v(b)"])
    total = 1e-6 * y["v(a)"] + 2e-6 * y["v(b)"]
    # t = 0 is the circuit held at the state by 1e10 S ties, which D1 at 5 V forward (1e70 A) overpowers; the
    # charges are the state's all the same
    assert np.max(np.abs(total[1:] - 5e-6)) <= 1e-12 * 5e-6 * len(trajectory.times)
    assert y["v(a)"][-1] - y["v(b)"][-1] < 0.7  # the diode stops conducting near its knee


def test_uic_starts_from_ic_and_capacitor_ic():
    text = f"uic\nR1 a 0 1k\nC1 a 0 1u IC=3\nD1 a 0 dm\nC2 b 0 1u\nR2 b 0 1k\n.ic v(b)=2\n{DIODE}"
    time, y, _ = _run(text, tstep=1e-5, tstop=1e-4, uic=True, outputs=["v(a)", "v(b)"])
    assert y["v(b)"][0] == pytest.approx(2.0, abs=1e-12)  # held by 1e10 S against R2's 2 mA
    # C2 = 1 uF discharges through 1 kohm: 2 exp(-t / 1 ms)
    assert y["v(b)"][-1] == pytest.approx(2 * np.exp(-0.1), rel=1e-3)
    assert 0.55 < y["v(a)"][1] < 3.0  # C1 starts from its IC=, the diode pulls it down fast


def test_uic_t0_is_the_capacitor_ic_through_a_behavioural_source():
    """C1 (IC=1) discharges through a B source of 1 mS: t = 0 shows the IC=, then exp(-t / 1 ms) (F6)."""
    text = f"bdis\nC1 x 0 1u IC=1\nB1 x 0 I=v(x)*1m\n{TIGHT}"
    time, y, _ = _run(text, tstep=1e-4, tstop=2e-3, uic=True, outputs=["v(x)"])
    assert y["v(x)"][0] == pytest.approx(1.0, abs=1e-12)  # 1 mA against the 1e10 S tie
    assert np.max(np.abs(y["v(x)"] - np.exp(-time / 1e-3))) <= 5e-6


def test_uic_starts_a_forward_biased_junction_where_the_state_puts_it():
    """C1 charged to 1 V (IC=) across a diode: t = 0 is 1 V (560 A against the 1e10 S tie), and the first step
    converges (Newton from uic's zeros climbed the junction one limited step at a time and gave up, F7); a
    supply node shows its source's voltage at t = 0, not uic's zero."""
    text = "ddis\nVS s 0 2\nRS s 0 1k\nC1 x 0 1u IC=1\nR1 x 0 1k\nD1 x 0 dd\n.model dd d(is=1e-14)\n"
    time, y, trajectory = _run(text, tstep=1e-4, tstop=2e-3, uic=True, outputs=["v(x)", "v(s)"])
    assert y["v(x)"][0] == pytest.approx(1.0, abs=1e-7)
    assert y["v(s)"][0] == 2.0
    assert 0.55 < y["v(x)"][1] < 0.62  # down to the diode's knee (ngspice 39: 0.5836 at 0.1 ms)


def test_uic_t0_lets_the_source_win_over_an_inductor_its_current_source_drives():
    """I1 drives L1 (no IC=, so 0 A in uic's state) in series with R1 || D1: Kirchhoff's current law fixes
    i(L1) at 1 mA at once, so t = 0 shows 1 mA and v(a) = v(b) at the operating point of R1 || D1 under 1 mA
    (the tie holding i(L1) at 0 against the source showed v(a) = 1e7 V); then ngspice's run (v(a) = v(b)
    after its first step's L di/dt)."""
    text = "lsrc\nI1 0 a 1m\nL1 a b 1m\nR1 b 0 1k\nD1 b 0 dd\n.model dd d(is=1e-14)\n"
    time, y, _ = _run(text, tstep=1e-6, tstop=2e-5, uic=True, outputs=["v(a)", "v(b)", "i(L1)"])
    knee = netc.operating_point(netc.parse("knee\nI1 0 b 1m\nR1 b 0 1k\nD1 b 0 dd\n.model dd d(is=1e-14)\n"))["v(b)"]
    assert y["i(L1)"][0] == pytest.approx(1e-3, rel=1e-9)
    assert y["v(a)"][0] == pytest.approx(knee, abs=1e-9) and y["v(b)"][0] == pytest.approx(knee, abs=1e-9)
    assert np.max(np.abs(y["v(a)"] - knee)) <= 1e-6


def test_uic_t0_lets_a_voltage_source_win_over_a_capacitor_ic_across_it():
    """C1's IC=2 across V1 = 1 V: the source wins (as in ngspice, whose first step is 1 V), and i(V1) at t = 0
    is the current R1 and D1 draw, not the 1e10 S tie's 1e10 A against the source."""
    text = "csrc\nV1 a 0 1\nC1 a 0 1u IC=2\nR1 a b 1k\nD1 b 0 dd\n.model dd d(is=1e-14)\n"
    time, y, _ = _run(text, tstep=1e-6, tstop=2e-5, uic=True, outputs=["v(a)", "v(b)", "i(V1)"])
    free = netc.operating_point(netc.parse(text.replace("C1 a 0 1u IC=2\n", "")))
    assert y["v(a)"][0] == 1.0
    assert y["i(V1)"][0] == pytest.approx(free["i(V1)"], rel=1e-9)
    assert y["v(b)"][0] == pytest.approx(free["v(b)"], abs=1e-9)
    assert np.max(np.abs(y["i(V1)"][1:] - free["i(V1)"])) <= 1e-9


def test_ic_is_held_for_the_operating_point_then_released():
    """Without uic, .ic holds v(2) at 0.2 V in the operating point; then C1 charges towards the diode's drop."""
    text = f"held\nV1 1 0 5\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 1u\n.ic v(2)=0.2\n{DIODE}{TIGHT}"
    time, y, _ = _run(text, tstep=1e-5, tstop=2e-3, outputs=["v(2)"])
    assert y["v(2)"][0] == pytest.approx(0.2, abs=1e-8)
    free = netc.operating_point(netc.parse(text.replace(".ic v(2)=0.2\n", "")))["v(2)"]
    assert y["v(2)"][-1] == pytest.approx(free, abs=1e-6)


def test_steps_land_on_every_source_corner():
    text = f"pwl\nV1 1 0 PWL(0 0 0.37m 1 0.81m -1 1.3m 0)\nR1 1 2 1k\nD1 2 0 dm\n{DIODE}"
    _, _, trajectory = _run(text, tstep=1e-4, tstop=2e-3)
    for corner in (0.37e-3, 0.81e-3, 1.3e-3):
        assert np.min(np.abs(np.array(trajectory.times) - corner)) <= 1e-15


def test_a_step_that_cannot_converge_is_an_error_naming_the_time_and_unknowns():
    text = f"stuck\nV1 1 0 PULSE(0 5 0 1u)\nR1 1 2 1k\nD1 2 0 dm\nC1 2 0 1n\n.options itl4=1\n{DIODE}"
    with pytest.raises(CircuitError) as found:
        _run(text, tstep=1e-6, tstop=1e-5)
    message = str(found.value)
    assert "does not converge at t = " in message and "v(2)" in message and "hint" in message.lower()


def test_an_unknown_method_is_refused_at_its_card():
    with pytest.raises(CircuitError, match="method=trap and method=gear") as caught:
        netc.transient(netc.parse(f"m\nV1 1 0 1\nR1 1 2 1k\nD1 2 0 dm\n.options method=euler\n.tran 1u 1m\n{DIODE}"))
    span = caught.value.diagnostics[0].span
    assert (span.line, span.column) == (5, 10)  # the option itself, not the netlist's first line


def test_a_device_current_output_is_refused_by_name():
    with pytest.raises(CircuitError, match="does not report the current of D1"):
        netc.transient(netc.parse(f"d\nV1 1 0 1\nR1 1 2 1k\nD1 2 0 dm\n.tran 1u 1m\n{DIODE}"), outputs=["i(D1)"])


def test_netc_tran_dispatches_only_non_linear_circuits(monkeypatch):
    """A linear circuit keeps the linear path: the non-linear one is never entered."""
    import netc.solvers.ntran as ntran

    def refuse(*args, **kwargs):
        raise AssertionError("the non-linear transient ran on a linear circuit")

    monkeypatch.setattr(ntran, "transient", refuse)
    time, y = netc.transient(netc.parse("rc\nV1 1 0 1\nR1 1 2 1k\nC1 2 0 1u\n.tran 1m 2m\n"), outputs=["v(2)"])
    assert y["v(2)"][-1] == pytest.approx(1.0)
    with pytest.raises(AssertionError, match="non-linear transient ran"):
        netc.transient(netc.parse(f"d\nV1 1 0 1\nR1 1 2 1k\nD1 2 0 dm\n.tran 1u 1m\n{DIODE}".replace("d\n", "x\n", 1)))
