"""Every deck of the public corpus meets the contract of tests/corpus/check.py against ngspice 39.

A linear deck compiles and agrees with ngspice (op, AC, the model's frequency
response and DC gain); any other deck is refused with a ``FILE:LINE:COL:``
message; none crashes or takes more than a minute. The corpus is found as
tests/corpus/decks.py says (``../shared/corpus``); without it, or without
ngspice, every test here is skipped. The selected decks are checked once per
session, in parallel, when the first test asks; each test asserts one deck.
"""

from __future__ import annotations

import pytest

from tests.support import ngspice

from .check import DeckReport, violations
from .decks import corpus_folder, deck_paths
from .parallel import check_all
from .table import details, line

#: decks that break the contract today, each with the fault in netc that breaks it (being fixed
#: elsewhere). They are xfail(strict=False): delete a deck's line when the fix for it lands.
KNOWN_FAULTS: dict[str, str] = {}

pytestmark = [pytest.mark.corpus, pytest.mark.ngspice]

DECKS = [path.name for path in deck_paths()] if ngspice.available() else []
_ABSENT = "ngspice is not installed" if not ngspice.available() else "no corpus (../shared/corpus)"


def _param(deck: str):
    marks = [pytest.mark.xfail(strict=False, reason=KNOWN_FAULTS[deck])] if deck in KNOWN_FAULTS else []
    return pytest.param(deck, marks=marks, id=deck)


@pytest.fixture(scope="session")
def corpus_reports(request) -> dict[str, DeckReport]:
    """The reports of every deck whose test this session runs, checked in parallel."""
    selected = {
        item.callspec.params["deck"]
        for item in request.session.items
        if getattr(item, "originalname", "") == "test_deck_meets_the_contract" and hasattr(item, "callspec")
    }
    folder = corpus_folder()
    return {report.deck: report for report in check_all([folder / deck for deck in sorted(selected)])}


@pytest.mark.parametrize(
    "deck", [_param(deck) for deck in DECKS] or [pytest.param(None, marks=pytest.mark.skip(reason=_ABSENT))]
)
def test_deck_meets_the_contract(deck, corpus_reports):
    report = corpus_reports[deck]
    assert not violations(report), "\n".join([line(report), *details(report)])


@pytest.mark.skipif(not DECKS, reason=_ABSENT)
def test_every_known_fault_names_a_deck_of_the_corpus():
    assert sorted(set(KNOWN_FAULTS) - set(DECKS)) == []
