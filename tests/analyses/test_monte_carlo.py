"""Monte Carlo: agauss, gauss, aunif and unif with ngspice's meaning, --runs N --seed S, statistics and yield."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.stats

import netc
from tests.cli.running import run

DECK = """mc
.param shared={agauss(1k, 100, 2)}
V1 1 0 1
R1 1 2 {shared}
R2 2 0 {shared}
R3 1 3 {gauss(1k, 0.1, 1)}
R4 3 0 {aunif(1k, 100)}
R5 1 4 {unif(2k, 0.2)}
R6 4 0 1k
.dc V1 0 1 1
.meas dc half FIND v(2) AT=1
.meas dc r4 FIND v(3) AT=1
"""


def test_without_runs_each_function_gives_its_nominal_value():
    ckt = netc.parse(DECK)
    assert [ckt.element(f"R{k}").resistance for k in range(1, 6)] == [1e3, 1e3, 1e3, 1e3, 2e3]


def test_over_ten_thousand_runs_the_samples_follow_the_distributions():
    deck = netc.deck(text=DECK)
    runs = [[c.element(f"R{k}").resistance for k in (1, 2, 3, 4, 5)] for c in netc.monte_carlo(deck, 10_000, seed=11)]
    r1, r2, r3, r4, r5 = np.array(runs).T
    assert np.array_equal(r1, r2)  # one .param, drawn once per run, shared by its users
    # agauss(1k, 100, 2): N(1000, 50); gauss(1k, 0.1, 1): N(1000, 100);
    # aunif(1k, 100): U(900, 1100); unif(2k, 0.2): U(1600, 2400)
    tests = [(r1, scipy.stats.norm(1000, 50)), (r3, scipy.stats.norm(1000, 100)),
             (r4, scipy.stats.uniform(900, 200)), (r5, scipy.stats.uniform(1600, 800))]  # fmt: skip
    for sample, law in tests:
        assert scipy.stats.kstest(sample, law.cdf).pvalue > 1e-3
        assert sample.mean() == pytest.approx(law.mean(), abs=4 * law.std() / 100)
        assert sample.std(ddof=1) == pytest.approx(law.std(), rel=0.03)
    assert r4.min() >= 900 and r4.max() <= 1100 and r5.min() >= 1600 and r5.max() <= 2400


def test_the_same_seed_gives_the_same_runs_and_another_seed_others(capsys, tmp_path):
    path = tmp_path / "mc.cir"
    path.write_text(DECK)
    outputs = []
    for seed in (3, 3, 4):
        status, out, _ = run(capsys, "op", path, "--runs", "5", "--seed", str(seed), "--format", "json")
        assert status == 0
        outputs.append(json.loads(out))
    assert outputs[0] == outputs[1] and outputs[0]["runs"] != outputs[2]["runs"]
    assert outputs[0]["seed"] == 3 and len(outputs[0]["runs"]) == 5


def test_a_run_equals_the_deck_built_with_its_draws(capsys, tmp_path):
    path = tmp_path / "mc.cir"
    path.write_text(DECK)
    status, out, _ = run(capsys, "op", path, "--runs", "2", "--seed", "9", "--format", "json")
    deck = netc.deck(text=DECK)
    for k, result in enumerate(json.loads(out)["runs"]):
        assert result == netc.operating_point(deck.monte_carlo(k, 9))


def test_statistics_and_yield_of_the_measurements(capsys, tmp_path):
    path = tmp_path / "mc.cir"
    path.write_text(DECK)
    status, out, _ = run(capsys, "dc", path, "--runs", "50", "--seed", "1", "--format", "json",
                         "--limit", "r4=0.48:0.52", "--limit", "half=:1")  # fmt: skip
    data = json.loads(out)
    values = [r["measurements"]["r4"] for r in data["runs"]]
    figures = data["statistics"]["r4"]
    assert figures["mean"] == pytest.approx(np.mean(values), rel=1e-12)
    assert figures["std"] == pytest.approx(np.std(values, ddof=1), rel=1e-12)
    assert (figures["min"], figures["max"], figures["count"]) == (min(values), max(values), 50)
    assert data["statistics"]["half"]["mean"] == pytest.approx(0.5, rel=1e-12)  # R1 = R2 in every run
    assert data["yield"] == sum(0.48 <= v <= 0.52 for v in values) / 50


@pytest.mark.parametrize(
    "argv", [["--runs", "0"], ["--runs", "2", "--param", "R6=1k,2k"], ["--runs", "2", "--limit", "x"]]
)
def test_monte_carlo_misuse_is_refused(capsys, tmp_path, argv):
    path = tmp_path / "mc.cir"
    path.write_text(DECK)
    with pytest.raises(SystemExit) as exited:
        run(capsys, "op", path, *argv)
    assert exited.value.code == 2


def test_a_zero_sigma_in_a_run_is_a_positioned_error():
    deck = netc.deck(text="mc\nV1 1 0 1\nR1 1 0 {agauss(1k, 100, 0)}\n")
    with pytest.raises(netc.NetlistError, match=r"agauss\(1000, 100, 0\) is undefined") as caught:
        deck.monte_carlo(0, 1)
    assert caught.value.diagnostics[0].span.line == 3
