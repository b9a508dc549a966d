"""Every command in the README runs, and prints what the README shows.

``console`` blocks hold ``$ command`` lines followed by their output (standard
output and standard error together); numbers are compared to 1e-9 relative,
the rest exactly. Commands run in a fresh folder that links to ``samples/``,
so files they write land there. The ``python`` block runs as written, and the
test command the README gives is the one ``.ci/run`` runs.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.S)


def _commands() -> list[tuple[str, str]]:
    found = []
    for block in _blocks("console"):
        for chunk in re.split(r"^\$ ", block, flags=re.M)[1:]:
            command, _, output = chunk.partition("\n")
            found.append((command, output))
    return found


def _same(got: str, expected: str) -> bool:
    got_lines, expected_lines = got.rstrip().splitlines(), expected.rstrip().splitlines()
    if len(got_lines) != len(expected_lines):
        return False
    for a, b in zip(got_lines, expected_lines):
        if NUMBER.sub("#", a).rstrip() != NUMBER.sub("#", b).rstrip():
            return False
        for x, y in zip(NUMBER.findall(a), NUMBER.findall(b)):
            if abs(float(x) - float(y)) > 1e-9 * max(abs(float(y)), 1e-300):
                return False
    return True


@pytest.fixture
def workdir(tmp_path):
    (tmp_path / "samples").symlink_to(ROOT / "samples")
    return tmp_path


@pytest.mark.parametrize("command, expected", _commands(), ids=[c for c, _ in _commands()])
def test_readme_command_prints_what_the_readme_shows(command, expected, workdir):
    argv = shlex.split(command)
    assert argv[0] == "netc"
    run = subprocess.run(
        [sys.executable, "-m", "netc", *argv[1:]],
        cwd=workdir,
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        timeout=300,
    )
    printed = run.stdout + run.stderr
    assert run.returncode == (1 if "error:" in expected else 0), printed
    if expected.strip():
        assert _same(printed, expected), f"README shows:\n{expected}\nnetc prints:\n{printed}"


def test_readme_python_example_runs(monkeypatch):
    monkeypatch.chdir(ROOT)
    (block,) = _blocks("python")
    exec(compile(block, "README.md", "exec"), {})


def test_readme_test_command_is_what_ci_runs():
    install, tests = (block.strip() for block in _blocks("")[:2])
    assert install.startswith("pip install -e . && netc compile samples/")
    assert tests == "pip install -e '.[dev]' && python -m pytest"
    assert tests in (ROOT / ".ci" / "run").read_text().splitlines()


def test_readme_samples_exist():
    for path in set(re.findall(r"samples/[\w.]+\.cir", README)):
        assert (ROOT / path).is_file(), path
