"""The hypothesis profiles of tests/conftest.py: the default run is reproducible, the random one replayable.

Each test runs pytest in a subprocess, in a temporary folder, on a small
property test written there, with tests/conftest.py loaded as a plugin
(``-p``), and reads what the test drew from its output. (Hypothesis keeps
its example database in ``.hypothesis/examples`` under the folder it runs in.)
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

DRAWS = """
from hypothesis import given, settings, strategies as st

drawn = []


@given(st.integers())
def test_draw(x):
    drawn.append(x)


def test_show():
    print("PROFILE", settings.get_current_profile_name(), settings.default.derandomize, settings.default.database)
    print("DRAWN", drawn[:20])
"""


def _pytest(tmp_path: Path, *args: str, **environment: str) -> subprocess.CompletedProcess:
    (tmp_path / "test_draws.py").write_text(DRAWS)
    env = {k: v for k, v in os.environ.items() if k not in ("CI", "HYPOTHESIS_PROFILE")}
    env.update(environment, PYTHONPATH=str(ROOT))
    command = [sys.executable, "-m", "pytest", "-p", "tests.conftest", "-p", "no:cacheprovider", "-s", "-q"]
    return subprocess.run(
        [*command, *args, str(tmp_path / "test_draws.py")],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def _drawn(run: subprocess.CompletedProcess) -> str:
    assert run.returncode == 0, run.stdout + run.stderr
    return re.search(r"^DRAWN (.*)$", run.stdout, re.MULTILINE)[1]


def test_the_default_profile_is_derandomized_without_a_database_whatever_the_environment(tmp_path):
    developer, ci = _pytest(tmp_path), _pytest(tmp_path, CI="1")
    assert "PROFILE deterministic True None" in developer.stdout
    assert _drawn(developer) == _drawn(ci)
    assert not (tmp_path / ".hypothesis" / "examples").exists()


def test_the_random_profile_prints_its_seed_and_the_seed_replays_the_examples(tmp_path):
    first = _pytest(tmp_path, HYPOTHESIS_PROFILE="random")
    seed = re.search(r"hypothesis profile 'random', seed (\d+); replay with", first.stdout)[1]
    assert f"HYPOTHESIS_PROFILE=random python -m pytest --hypothesis-seed={seed}" in first.stdout
    assert "PROFILE random False None" in first.stdout
    replay = _pytest(tmp_path, f"--hypothesis-seed={seed}", HYPOTHESIS_PROFILE="random")
    assert _drawn(replay) == _drawn(first)
    other = _pytest(tmp_path, f"--hypothesis-seed={int(seed) + 1}", HYPOTHESIS_PROFILE="random")
    assert _drawn(other) != _drawn(first)


def test_an_unknown_profile_is_a_usage_error_naming_the_known_ones(tmp_path):
    run = _pytest(tmp_path, HYPOTHESIS_PROFILE="fast")
    assert run.returncode == 4
    assert "HYPOTHESIS_PROFILE='fast': use one of deterministic, ci, random, dev, long" in run.stderr
