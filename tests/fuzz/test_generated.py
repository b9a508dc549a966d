"""Netlists written from the grammar: valid ones are accepted, broken ones get positioned errors."""

from __future__ import annotations

from hypothesis import given

import netc
from tests.fuzz.netlists import broken_netlists, valid_netlists
from tests.fuzz.oracle import run_pipeline


@given(valid_netlists())
def test_generated_valid_netlist_is_accepted_and_compiles_or_says_why(text):
    outcome = run_pipeline(text, filename="gen.cir", analyses=True)
    assert outcome.stages["parse"] == "ok", [d.format() for d in outcome.diagnostics]
    assert all(d.severity == "warning" for d in netc.parse(text).diagnostics)


@given(broken_netlists())
def test_generated_broken_netlist_gives_a_result_or_a_positioned_error(text):
    run_pipeline(text, filename="gen.cir")
