"""summary.csv says what a reader scans for first: title, order, poles, DC gain, stability, warnings, first error.

Regression: the rows held only the status, the timing and the error, and a
title's control bytes (an ANSI escape) went raw into the CSV. The expected
values are the decks' closed forms: an RC low-pass has one pole at -1/(RC)
and H(0) = 1; a current source into a capacitor integrates (a pole at 0,
H(0) infinite, marginally stable).
"""

from __future__ import annotations

import csv
import warnings

import pytest

from netc.batch import run_batch
from netc.batch.job import analyse
from netc.batch.summary import sanitized
from netc.batch.tasks import Task

DECKS = {
    "rc.cir": "RC low-pass\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n.print ac v(2)\n",
    "integrator.cir": "integrator\nI1 0 1 AC 1\nC1 1 0 1u\nR9 1 3 1\n.print ac v(1)\n",  # R9 dangles: a warning
    "escape.cir": "\x1b[31mred title\nV1 1 0 AC 1\nR1 1 2 1k\nR2 2 0 3k\n",
    "divider_pair.cir": "pair\nV1 1 0 AC 1\nR1 1 2 1k\nR2 2 0 3k\n.print ac v(1) v(2)\n",
    "broken.cir": "broken\nV1 1 0 1\nR1 1 2 x\n",
}


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    root = tmp_path_factory.mktemp("decks")
    for name, text in DECKS.items():
        (root / name).write_text(text)
    out = root / "out"
    run_batch([str(root)], str(out), jobs=1, analyses=("compile", "tf"))
    text = (out / "summary.csv").read_text()
    with open(out / "summary.csv", newline="") as stream:
        rows = {r["netlist"].rpartition("/")[2]: r for r in csv.DictReader(stream)}
    return text, rows


def test_rows_carry_title_order_poles_dc_gain_and_stability(table):
    _, rows = table
    rc = rows["rc.cir"]
    assert (rc["title"], rc["order"], rc["stability"], rc["warnings"]) == ("RC low-pass", "1", "stable", "0")
    assert float(rc["poles"]) == pytest.approx(-1 / (1e3 * 1e-6), rel=1e-9)
    assert float(rc["dc_gain"]) == pytest.approx(1.0, rel=1e-9)
    integrator = rows["integrator.cir"]
    assert (integrator["poles"], integrator["dc_gain"], integrator["stability"]) == ("0", "inf", "marginally stable")
    assert integrator["warnings"] == "1"


def test_several_transfer_functions_give_one_dc_gain_each(table):
    _, rows = table
    pair = rows["divider_pair.cir"]
    assert pair["order"] == "0" and pair["poles"] == ""
    gains = dict(entry.split("=") for entry in pair["dc_gain"].split("; "))
    assert float(gains["v(1)/V1"]) == pytest.approx(1.0) and float(gains["v(2)/V1"]) == pytest.approx(0.75)


def test_a_broken_netlist_has_its_first_error_and_empty_results(table):
    _, rows = table
    broken = rows["broken.cir"]
    assert broken["status"] == "error" and "undefined parameter 'x'" in broken["error"]
    assert broken["title"] == broken["order"] == broken["poles"] == broken["stability"] == ""


def test_no_control_byte_reaches_the_csv(table):
    text, rows = table
    assert "\x1b" not in text
    assert rows["escape.cir"]["title"] == "\\x1b[31mred title"
    assert sanitized("a\tb\x7fc\u00e9") == "a\\x09b\\x7fc\u00e9"  # printable non-ASCII stays


def test_the_worker_records_warnings_without_issuing_them(tmp_path):
    # the API issues NetcWarning; a batch worker has the warning in its result document, and must not
    # also print it to the worker's standard error
    deck = tmp_path / "zero.cir"
    deck.write_text("zero C\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\nC2 2 0 0\n.print ac v(2)\n")  # C2: a warning
    task = Task(0, str(deck), str(deck), "zero.cir.json", None, str(tmp_path))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        outcome = analyse(task, ("compile", "tf"))
    assert (outcome.row["status"], outcome.row["failed"], outcome.row["order"]) == ("ok", [], 1)
    assert "zero capacitance" in outcome.text
