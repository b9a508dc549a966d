"""Crashes found by fuzzing in compiler/ and solvers/ code (FINDINGS.md), kept as regression tests.

Each test states what should happen (a result, or a NetcError explaining
why there is none); an open finding is a strict xfail, which fails once the
finding is fixed and tells to remove the mark. The big ones
run in a separate process under an address-space limit and a timeout, so
that the crash cannot take the machine's memory with it.
"""

from __future__ import annotations

import resource
import subprocess
import sys

import pytest

import netc
from tests.fuzz.oracle import check_cli, run_pipeline

#: address space allowed to the child processes [bytes]
MEMORY = 3 * 2**29


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def netc_command(tmp_path, text: str, *args: str, timeout: float = 180.0) -> str:
    """Run ``netc ARGS FILE`` on ``text`` in a child process with bounded memory; check it ended as DESIGN.md says."""
    path = tmp_path / "finding.cir"
    path.write_text(text)
    run = subprocess.run([sys.executable, "-m", "netc", args[0], str(path), *args[1:]], capture_output=True,
                         text=True, timeout=timeout, stdin=subprocess.DEVNULL, preexec_fn=_limit_memory)  # fmt: skip
    return check_cli(run.returncode, run.stdout, run.stderr)


def test_tiny_resistance_gives_a_model_or_a_circuit_error():
    run_pipeline("tiny resistance\nV1 1 0 1\nR1 1 2 1e-300\nC1 2 0 1n\n")


def test_tiny_coupling_gives_a_model_or_a_circuit_error():
    run_pipeline("tiny coupling\nR1 1 0 -1k\nR2 2 0 0.2\nL1 1 3 -1p\nL2 2 3 27\nK1 L1 L2 1e-307\n")


def test_extreme_gains_give_a_model_or_a_circuit_error():
    run_pipeline(
        "extreme gains\nV1 1 0 1\nH2 o2 0 V1 1e30\nR2 o2 1 1k\nH4 o4 0 V1 1e-200\nR4 o4 2 1e-300\nC7 2 1 1e300\n"
    )


def ladder(sections: int) -> str:
    return "RC ladder\nV1 1 0 AC 1\n" + "".join(
        f"R{k} {k} {k + 1} 1k\nC{k} {k + 1} 0 1n\n" for k in range(1, sections + 1)
    )


def test_transfer_function_of_a_15000_state_ladder_is_a_result_or_an_error(tmp_path):
    assert netc_command(tmp_path, ladder(15000), "tf", "--output", "v(15001)") in ("result", "positioned error")


def test_ac_sweep_of_1e17_points_per_decade_is_refused(tmp_path):
    text = "rc\nV1 1 0 AC 1\nR1 1 2 1k\nC1 2 0 1u\n"
    assert netc_command(tmp_path, text, "ac", "--sweep", "dec 100000000000000000 1 10", timeout=60) != "result"


def test_the_dense_path_refuses_a_big_circuit_the_sparse_path_cannot_reduce(monkeypatch):
    from netc.compiler import compile as compile_module

    monkeypatch.setattr(compile_module, "reduce_dense", lambda *a, **k: pytest.fail("the dense reduction was tried"))
    # 4500 sections, each a capacitor across the series resistor: capacitor loops through ground everywhere,
    # one coupled block larger than the sparse reduction's largest (4000 unknowns)
    cards = "".join(f"R{k} {k} {k + 1} 1k\nC{k} {k + 1} 0 1n\nCa{k} {k} {k + 1} 1n\n" for k in range(1, 4500))
    circuit = netc.parse("capacitor loops\nV1 1 0 AC 1\n" + cards)
    with pytest.raises(netc.CircuitError) as caught:
        netc.compile(circuit)
    [diagnostic] = caught.value.errors
    assert "has no sparse state-space reduction" in diagnostic.message and "--form descriptor" in diagnostic.hint
