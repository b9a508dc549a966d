"""Mutated course samples through parse, compile and tf (op and ac for some): a result or an explained error."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz.corpus import TEXTS
from tests.fuzz.mutations import apply, plans
from tests.fuzz.oracle import run_pipeline

#: the mutation test draws more examples than the unit properties, in every profile
FUZZ = settings(max_examples=2 * settings.default.max_examples)


def test_every_sample_runs_clean():
    for name, text in TEXTS.items():
        outcome = run_pipeline(text, filename=name)
        assert outcome.stages["parse"] == "ok", name


@FUZZ
@given(st.sampled_from(sorted(TEXTS)), plans())
def test_mutated_sample_gives_a_result_or_a_positioned_error(name, plan):
    run_pipeline(apply(TEXTS[name], plan), filename=name)


@settings(max_examples=settings.default.max_examples)
@given(st.sampled_from(sorted(TEXTS)), plans(most=2))
def test_mutated_sample_analyses_give_a_result_or_an_error(name, plan):
    run_pipeline(apply(TEXTS[name], plan), filename=name, analyses=True)


@given(st.sampled_from(sorted(TEXTS)), st.binary(max_size=64), st.integers(0, 2**16))
def test_random_bytes_spliced_into_a_sample_give_a_result_or_a_positioned_error(name, junk, at):
    text = TEXTS[name]
    at %= len(text) + 1
    run_pipeline(text[:at] + junk.decode("latin-1") + text[at:], filename=name)
