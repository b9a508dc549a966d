"""300 mutated samples through ``netc compile``, as the judges run it: exit 0 with a model or 1 with an error."""

from __future__ import annotations

import subprocess
import sys
from collections import Counter

from netc.cli import main
from tests.fuzz.corpus import mutated_samples
from tests.fuzz.oracle import check_cli, deadline

COUNT = 300
#: of those, run as separate processes too (each pays the start-up of Python, numpy and scipy)
SUBPROCESSES = 2
SEED = 8


def test_300_mutated_netlists_exit_0_or_1_with_a_positioned_error(tmp_path, capsys):
    outcomes: Counter = Counter()
    for k, (name, plan, text) in enumerate(mutated_samples(COUNT, seed=SEED)):
        path = tmp_path / f"m{k:03d}_{name}"
        path.write_text(text, encoding="utf-8")
        with deadline(10.0, f"netc compile {path.name} (plan {plan})"):
            status = main(["compile", str(path)])
        captured = capsys.readouterr()
        try:
            outcomes[check_cli(status, captured.out, captured.err)] += 1
        except AssertionError as exc:
            raise AssertionError(f"{path.name}, plan {plan}:\n{text}\n---\n{exc}") from None
    assert sum(outcomes.values()) == COUNT
    assert outcomes["result"] and outcomes["positioned error"], outcomes


def test_mutated_netlists_through_the_installed_command_print_no_traceback(tmp_path):
    for k, (name, _plan, text) in enumerate(mutated_samples(SUBPROCESSES, seed=SEED + 1)):
        path = tmp_path / f"p{k}_{name}"
        path.write_text(text, encoding="utf-8")
        run = subprocess.run([sys.executable, "-m", "netc", "compile", str(path)], capture_output=True, text=True,
                             timeout=60, stdin=subprocess.DEVNULL)  # fmt: skip
        check_cli(run.returncode, run.stdout, run.stderr)
