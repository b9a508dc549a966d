"""The corpus check's own instruments, on decks and numbers written here: they run without the corpus.

Error measures and the model's responses against closed forms; ngspice's
reading against the circuits' closed forms; netc's stages, the contract and
the parallel runner on small cases (with ngspice and netc replaced where the
point is what the runner does with a slow, dying or failing check).
"""

from __future__ import annotations

import os
import re
import time
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse as sp

import netc
from tests.support import ngspice

from . import agreement, check, parallel
from .check import COMPILED, NOT_CHECKED, TIMED_OUT, DeckReport, violations
from .decks import corpus_folder, deck_paths
from .netc_run import CRASHED, OK, REFUSED, Stage, run_netc
from .reference import DEFAULT_SWEEP, INVALID, LINEAR, NONLINEAR, Reference, run_reference

needs_ngspice = pytest.mark.skipif(not ngspice.available(), reason="ngspice is not installed")

RC = """rc low-pass
V1 in 0 DC 1 AC 1
R1 in out 1k
C1 out 0 1u
.ac dec 10 1 1meg
.tran 1u 1m
.print tran v(out)
.end
"""


def _deck(tmp_path, text: str, name: str = "deck.cir"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _rc_lowpass(freqs):
    """1 / (1 + j 2 pi f R C) with R C = 1 ms."""
    return 1 / (1 + 2j * np.pi * np.asarray(freqs) * 1e-3)


# -- error measures ------------------------------------------------------------------


def test_op_error_is_relative_with_a_floor_at_a_millionth_of_the_kind_peak():
    want = {"v(1)": 10.0, "v(2)": 0.0, "i(v1)": -1e-3}
    got = {"v(1)": 10.0 * (1 + 1e-9), "v(2)": 1e-6, "i(v1)": -1e-3 * (1 + 2e-12)}
    worst = agreement.op_error(got, want)
    assert worst.signal == "v(2)" and worst.compared == 3
    assert worst.error == pytest.approx((1e-6 - 1e-15) / (1e-6 * 10.0), rel=1e-12)
    assert agreement.op_error({"v(1)": 10.0 * (1 + 1e-9)}, {"v(1)": 10.0}).error == pytest.approx(1e-9, rel=1e-5)


def test_differences_below_a_femto_unit_do_not_count():
    # no current flows at DC: ngspice's currents are 0 or rounding, netc's rounding too
    want = {"v(1)": 5.0, "i(l1)": 0.0, "i(l2)": 1.1e-16}
    got = {"v(1)": 5.0, "i(l1)": 3e-16, "i(l2)": 7e-17}
    assert agreement.op_error(got, want).error == 0.0


def test_response_error_is_relative_above_a_millionth_of_the_signals_own_peak():
    freqs = np.array([1.0, 10.0, 100.0])
    want = {"v(1)": np.array([1.0, 1e-3, 1e-9])}
    got = {"v(1)": np.array([1.0, 1e-3 * (1 + 1e-8), 1e-9 + 1e-12])}
    worst = agreement.response_error(got, want, freqs)
    assert (worst.signal, worst.freq) == ("v(1)", 100.0)
    assert worst.error == pytest.approx((1e-12 - 1e-15) / 1e-6, rel=1e-9)


def test_a_signal_a_million_times_below_its_kin_is_measured_against_their_peak():
    freqs = np.array([1.0, 2.0])
    want = {"v(1)": np.array([1e6, 1e6]), "v(2)": np.array([1e-7, 0.0])}
    got = {"v(1)": want["v(1)"], "v(2)": np.array([1e-7 + 1e-9, 1e-9])}
    worst = agreement.response_error(got, want, freqs)
    # the peak of v(2) counts as 1e-6 * 1e6 = 1, so its floor is 1e-6
    assert worst.signal == "v(2)" and worst.error == pytest.approx((1e-9 - 1e-15) / 1e-6, rel=1e-9)


def test_an_error_within_the_amount_held_counts_only_beyond_it():
    freqs, want = np.array([1.0, 2.0]), {"v(1)": np.array([1.0, 1.0]), "v(2)": np.array([1e-9, 1e-9])}
    got = {"v(1)": np.array([1.0, 1.0]), "v(2)": np.array([1e-9 + 3e-11, 1e-9 - 5e-11])}
    held = {"v(2)": 4e-11}
    worst = agreement.response_error(got, want, freqs, held)
    assert worst.signal == "v(2)" and worst.freq == 2.0
    assert worst.error == pytest.approx((5e-11 - 4e-11 - 1e-15) / 1e-9, rel=1e-6)  # beyond the 4e-11 held
    assert agreement.op_error({"v(2)": 1e-9 + 3e-11}, {"v(1)": 1.0, "v(2)": 1e-9}, held).error == 0.0


def test_the_amounts_held_are_the_bounds_compiles_warnings_print_and_no_others():
    from tests.compiler.test_resolution import FAINT_WIDER, WIDER

    faint = netc.compile(netc.parse(FAINT_WIDER), outputs=["v(z)", "v(o)"])  # "holds the DC gain of v(z) ..."
    assert agreement.printed_dc_bounds(faint, np.array([2.0])) == {"v(z)": pytest.approx(2 * 6e-10)}
    zero = netc.compile(netc.parse(WIDER), outputs=["v(z)", "v(o)"])  # "cannot resolve the DC gain of v(z) ..."
    (warning,) = [d for d in zero.diagnostics if "DC gain" in d.message]
    printed = float(re.search(r"v\(z\) from V1 \(the model's \S+ \+- ([0-9.e+-]+?),", warning.message)[1])
    assert agreement.printed_dc_bounds(zero, np.array([1j])) == {"v(z)": printed}
    assert agreement.printed_dc_bounds(netc.compile(netc.parse(RC)), np.array([1.0])) == {}  # no such warning


def test_non_finite_model_values_are_left_out_of_the_comparison():
    freqs = np.array([0.0, 1.0])
    worst = agreement.response_error({"v(1)": np.array([np.nan, 0.5])}, {"v(1)": np.array([1.0, 0.5])}, freqs)
    assert worst.error == 0.0 and worst.compared == 1


def _rc_model(sparse: bool):
    a, b = np.array([[-1e3]]), np.array([[1e3]])
    A, B = (sp.csr_array(a), sp.csr_array(b)) if sparse else (a, b)
    return SimpleNamespace(A=A, B=B, C=np.array([[1.0]]), D=np.array([[0.0]]), states=("v_C1",), outputs=("v(out)",))


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_the_models_response_is_the_rc_lowpass_closed_form(sparse):
    freqs = np.array([0.0, 1.0, 159.15494309189535, 1e6])
    response = agreement.model_response(_rc_model(sparse), np.array([2.0 * np.exp(0.5j)]), freqs)
    np.testing.assert_allclose(response["v(out)"], 2.0 * np.exp(0.5j) * _rc_lowpass(freqs), rtol=1e-14)
    assert agreement.model_dc(_rc_model(sparse), np.array([3.0])) == {"v(out)": pytest.approx(3.0, rel=1e-15)}


@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_a_pole_at_the_origin_has_no_dc_gain_and_no_response_at_0_hz(sparse):
    model = _rc_model(sparse)
    model.A = sp.csr_array((1, 1)) if sparse else np.zeros((1, 1))  # an integrator: v' = 1000 u
    with pytest.raises(np.linalg.LinAlgError):
        agreement.model_dc(model, np.array([1.0]))
    response = agreement.model_response(model, np.array([1.0]), np.array([0.0, 1.0]))["v(out)"]
    assert np.isnan(response[0]) and response[1] == pytest.approx(1e3 / (2j * np.pi), rel=1e-14)


def test_the_model_is_sampled_at_both_ends_of_a_long_sweep():
    assert list(agreement.sample(5)) == [0, 1, 2, 3, 4]
    chosen = agreement.sample(5000)
    assert len(chosen) == agreement.MODEL_POINTS and chosen[0] == 0 and chosen[-1] == 4999


# -- ngspice's reading -----------------------------------------------------------------


@needs_ngspice
def test_the_reference_of_an_rc_lowpass_is_its_closed_form(tmp_path):
    reference = run_reference(_deck(tmp_path, RC), timeout=60)
    assert reference.kind == LINEAR and reference.devices == {"v", "r", "c"} and reference.own_sweep
    assert reference.op == {"v(in)": 1.0, "v(out)": 1.0, "i(v1)": 0.0}
    assert len(reference.freqs) == 61 and reference.freqs[-1] == pytest.approx(1e6)
    np.testing.assert_allclose(reference.ac["v(out)"], _rc_lowpass(reference.freqs), rtol=1e-12)
    # i(v1) flows from + through V1 to -: minus the current into R1
    np.testing.assert_allclose(reference.ac["i(v1)"], -(1 - _rc_lowpass(reference.freqs)) / 1e3, rtol=1e-9)


@needs_ngspice
def test_a_deck_without_an_ac_card_is_swept_from_1_hz_to_1_ghz(tmp_path):
    reference = run_reference(_deck(tmp_path, RC.replace(".ac dec 10 1 1meg\n", "")), timeout=60)
    assert not reference.own_sweep and DEFAULT_SWEEP == ".ac dec 10 1 1g"
    assert len(reference.freqs) == 91 and reference.freqs[0] == 1.0 and reference.freqs[-1] == pytest.approx(1e9)


@needs_ngspice
def test_currents_inside_an_instance_are_named_as_netc_names_them(tmp_path):
    text = "nested\n.subckt cell a b\nVs a m 0\nLs m b 1m\n.ends\nV1 1 0 DC 2\nX1 1 2 cell\nR1 2 0 1k\n.end\n"
    reference = run_reference(_deck(tmp_path, text), timeout=60)
    assert reference.op["i(x1.vs)"] == pytest.approx(2e-3) and reference.op["i(x1.ls)"] == pytest.approx(2e-3)
    assert reference.op["v(x1.m)"] == pytest.approx(2.0)


@needs_ngspice
@pytest.mark.parametrize(
    "card, device",
    [("D1 out 0 dmod\n.model dmod d", "diode"), ("E1 out 0 value={2*v(in)}", "behavioural source")],
    ids=["diode", "E VALUE= (a B source to ngspice)"],
)
def test_a_deck_with_other_devices_is_non_linear(tmp_path, card, device):
    text = f"non-linear\nV1 in 0 DC 1\nR1 in out 1k\n{card}\nR2 out 0 1k\n.end\n"
    reference = run_reference(_deck(tmp_path, text), timeout=60)
    assert reference.kind == NONLINEAR and reference.other_devices == [device]


@needs_ngspice
def test_a_deck_ngspice_cannot_read_is_invalid(tmp_path):
    reference = run_reference(_deck(tmp_path, "ahkab\nV1 1 0 type=vdc vdc=1\nR1 1 0 1k\n.end\n"), timeout=60)
    assert reference.kind == INVALID and reference.failure and reference.op == {}


@needs_ngspice
def test_a_node_without_a_dc_path_has_no_op_but_an_ac_reference(tmp_path):
    reference = run_reference(_deck(tmp_path, "floating\nI1 0 1 DC 0 AC 1\nC1 1 0 1u\n.end\n"), timeout=60)
    assert reference.kind == LINEAR and "singular" in reference.op_failure and reference.op == {}
    np.testing.assert_allclose(reference.ac["v(1)"], 1 / (2j * np.pi * reference.freqs * 1e-6), rtol=1e-12)


@needs_ngspice
def test_a_single_node_deck_has_no_copy_named_v_all(tmp_path):
    reference = run_reference(_deck(tmp_path, "one node\nI1 0 1 DC 1m\nR1 1 0 1k\n.end\n"), timeout=60)
    assert reference.op == {"v(1)": pytest.approx(1.0)}


# -- netc's stages -------------------------------------------------------------------------


def test_a_refusal_keeps_netcs_first_error_and_its_position(tmp_path):
    path = _deck(tmp_path, "switch\nV1 1 0 1\nS1 1 0 1 0 smod\n.model smod sw\n.end\n")  # a kind netc refuses
    run = run_netc(path, ["v(1)"], np.array([1.0]))
    assert run.circuit is None and list(run.stages) == ["load"]
    stage = run.stages["load"]
    assert stage.status == REFUSED and stage.positioned and stage.message.startswith(f"{path}:3:1: error: ")


def test_a_crash_is_recorded_with_its_exception(tmp_path, monkeypatch):
    def broken(circuit):
        raise ZeroDivisionError("no")

    monkeypatch.setattr("netc.operating_point", broken)
    monkeypatch.setattr("netc.compiler.compile_model", lambda circuit, outputs: broken(circuit))
    run = run_netc(_deck(tmp_path, RC), ["v(out)"], np.array([1.0]))
    assert run.stages["op"] == Stage(CRASHED, "ZeroDivisionError: no", False, run.stages["op"].seconds)
    # the innermost frame in netc's own code says where: here netc.compile, which called the broken function
    assert re.fullmatch(r"ZeroDivisionError: no \(netc/api\.py:\d+ in compile\)", run.stages["compile"].message)
    assert run.stages["ac"].status == OK


def test_a_current_netc_cannot_give_as_an_output_leaves_the_model_to_the_voltages(tmp_path):
    # a capacitor straight across V1: i(V1) carries C dV1/dt, which (A, B, C, D) cannot express
    path = _deck(tmp_path, "cap across source\nV1 1 0 AC 1\nC1 1 0 1u\nR1 1 2 1k\nC2 2 0 1u\n.end\n")
    run = run_netc(path, ["v(1)", "v(2)", "i(v1)"], np.array([1.0]))
    assert run.model.outputs == ("v(1)", "v(2)") and "currents left out" in run.model_notes[0]
    assert set(run.ac) == {"v(1)", "v(2)", "i(v1)"}


# -- the contract ------------------------------------------------------------------------


def _report(kind=LINEAR, outcome=COMPILED, **fields) -> DeckReport:
    stages = {"load": Stage(OK), "op": Stage(OK), "compile": Stage(OK), "ac": Stage(OK)}
    return DeckReport("deck.cir", kind, outcome, **{"stages": stages, **fields})


def test_a_linear_deck_within_every_tolerance_meets_the_contract():
    errors = {name: agreement.Worst(tolerance / 2, "v(1)") for name, tolerance in check.TOLERANCES.items()}
    assert violations(_report(errors=errors, seconds=1.0)) == []


def test_an_error_past_its_tolerance_breaks_the_contract():
    found = violations(_report(errors={"op": agreement.Worst(1e-6, "v(2)")}))
    assert found == ["op error 1.0e-06 (v(2)) exceeds 1e-09"]


@pytest.mark.parametrize(
    "report, expected",
    [
        (_report(INVALID, COMPILED), "netc compiled a deck it should refuse"),
        (_report(INVALID, REFUSED, message="error: no position"), "refused without a FILE:LINE:COL position"),
        (_report(LINEAR, REFUSED, message="x:1:1: error: no", positioned=True), "netc refused a linear deck"),
        (_report(op_failure="singular matrix"), "netc has an operating point where ngspice has none"),
        (_report(outcome=CRASHED, message="ValueError: x"), "netc crashed: ValueError: x"),
        (_report(outcome=TIMED_OUT, message="still in netc compile"), "netc timed out"),
        (_report(seconds=61.0), "netc took 61 s"),
        (_report(missing=("v(7)",)), "netc has no v(7)"),
        (_report(outcome=NOT_CHECKED, message="ngspice did not finish"), "the check itself failed"),
    ],
    ids=[
        "invalid compiled",
        "unpositioned",
        "linear refused",
        "op where none",
        "crash",
        "timeout",
        "slow",
        "missing",
        "not checked",
    ],
)
def test_the_contract_names_each_way_of_breaking_it(report, expected):
    assert any(problem.startswith(expected) for problem in violations(report)), violations(report)


def test_refusing_a_deck_of_another_kind_with_a_position_meets_the_contract():
    assert violations(_report(NONLINEAR, REFUSED, message="d.cir:3:1: error: diode", positioned=True)) == []


def test_a_non_linear_deck_meets_the_contract_compiled_or_refused_with_a_position():
    assert violations(_report(NONLINEAR, COMPILED, devices=("diode",))) == []
    found = violations(_report(NONLINEAR, REFUSED, message="error: no position"))
    assert found and found[0].startswith("refused without a FILE:LINE:COL position")


# -- the parallel runner ---------------------------------------------------------------------


def _stub_reference(path, *, timeout):
    return Reference(None, frozenset("rv"), op={"v(1)": 1.0}, freqs=np.array([1.0]), ac={"v(1)": np.ones(1, complex)})


def test_a_deck_past_netcs_deadline_is_reported_timed_out(tmp_path, monkeypatch):
    def slow(path, signals, freqs, *, report):
        report("load")
        time.sleep(60)

    monkeypatch.setattr(check, "run_reference", _stub_reference)
    monkeypatch.setattr(check, "run_netc", slow)
    start = time.monotonic()
    (report,) = parallel.check_all([_deck(tmp_path, RC)], jobs=1, netc_seconds=0.5)
    assert report.outcome == TIMED_OUT and "still in netc load" in report.message and report.kind == LINEAR
    assert time.monotonic() - start < 30


def test_a_check_that_dies_is_reported_crashed_and_one_that_fails_not_checked(tmp_path, monkeypatch):
    def dies(path, signals, freqs, *, report):
        os._exit(3)

    def fails(path, *, timeout):
        raise RuntimeError("no ngspice today")

    decks = [_deck(tmp_path, RC, "a.cir"), _deck(tmp_path, RC, "b.cir")]
    monkeypatch.setattr(check, "run_netc", dies)
    monkeypatch.setattr(check, "run_reference", _stub_reference)
    (died,) = parallel.check_all(decks[:1], jobs=1)
    monkeypatch.setattr(check, "run_reference", fails)
    (failed,) = parallel.check_all(decks[1:], jobs=1)
    assert died.outcome == CRASHED and "died without a report" in died.message
    assert failed.outcome == NOT_CHECKED and "RuntimeError: no ngspice today" in failed.message


@needs_ngspice
def test_an_rc_lowpass_checked_end_to_end_meets_the_contract(tmp_path):
    reports = list(parallel.check_all([_deck(tmp_path, RC, "rc.cir"), _deck(tmp_path, RC, "rc2.cir")], jobs=2))
    assert sorted(r.deck for r in reports) == ["rc.cir", "rc2.cir"]
    for report in reports:
        assert report.outcome == COMPILED and violations(report) == []
        assert set(report.errors) == {"op", "ac", "model", "model dc"}
        assert all(worst.error < 1e-12 for worst in report.errors.values()), report.errors


# -- the corpus folder ------------------------------------------------------------------------


def test_the_corpus_folder_is_netc_corpus_when_set_and_none_when_empty(tmp_path, monkeypatch):
    for name in ("b.sp", "a.cir", "SOURCES.md", "notes.txt", "c.ckt"):
        (tmp_path / name).write_text("x\n")
    monkeypatch.setenv("NETC_CORPUS", str(tmp_path))
    assert corpus_folder() == tmp_path
    assert [p.name for p in deck_paths()] == ["a.cir", "b.sp", "c.ckt"]
    monkeypatch.setenv("NETC_CORPUS", "")
    assert corpus_folder() is None and deck_paths() == []
