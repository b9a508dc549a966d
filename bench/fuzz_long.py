"""The long fuzzing profile: thousands of mutated netlists, a summary of what became of them.

    python bench/fuzz_long.py                        # 3000 mutations through parse, compile, tf
    python bench/fuzz_long.py --count 20000 --analyses --seed 7   # more, with op and ac too
    python bench/fuzz_long.py --cli                  # 300 through `netc compile` as separate processes
    python bench/fuzz_long.py --atheris -- -atheris_runs=100000   # coverage-guided front end (needs atheris)

The mutations and the rules are the CI fuzz tests' (``tests/fuzz``): the
course samples mutated by `tests.fuzz.mutations`, each run checked by
`tests.fuzz.oracle` (a result, or a NetcError whose errors point at real
places of the text; a CLI run exits 0 with output or 1 with an error on
standard error, never a traceback or an internal error). Every run has a
deadline (``--timeout``, 10 s); a run past it counts as a hang. Failures
are written to ``--save`` (default ``bench/results/fuzz``) as netlists with
the plan that made them, and the script exits 1 when there was any.

For hypothesis's own long profile instead: ``HYPOTHESIS_PROFILE=long pytest tests/fuzz``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
import traceback
import warnings
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.fuzz.corpus import mutated_samples  # noqa: E402
from tests.fuzz.oracle import Hang, check_cli, run_pipeline  # noqa: E402


def _save(folder: Path, number: int, name: str, plan, text: str, problem: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"failure_{number:05d}_{name}"
    path.write_text(text, encoding="utf-8")
    path.with_suffix(".txt").write_text(f"sample: {name}\nplan: {plan!r}\n\n{problem}\n", encoding="utf-8")
    return path


def in_process(args) -> int:
    """Mutations through the library, in this process; returns the number of failures."""
    outcomes: Counter = Counter()
    failures = 0
    started = time.perf_counter()
    for number, (name, plan, text) in enumerate(mutated_samples(args.count, seed=args.seed, most=args.steps)):
        try:
            outcome = run_pipeline(text, filename=name, analyses=args.analyses, timeout=args.timeout)
            outcomes[outcome.summary] += 1
        except Hang as exc:
            outcomes["HANG"] += 1
            failures += 1
            print(f"hang: {_save(args.save, number, name, plan, text, str(exc))}")
        except Exception as exc:  # noqa: BLE001 - every other exception is what we are looking for
            outcomes["CRASH" if not isinstance(exc, AssertionError) else "BAD DIAGNOSTIC"] += 1
            failures += 1
            print(
                f"{type(exc).__name__}: {exc!s:.120}\n    {_save(args.save, number, name, plan, text, traceback.format_exc())}"
            )
    elapsed = time.perf_counter() - started
    print(f"\n{args.count} mutations (seed {args.seed}) in {elapsed:.1f} s: furthest stage reached and how it ended")
    for key, count in sorted(outcomes.items(), key=lambda item: -item[1]):
        print(f"  {count:7d}  {key}")
    return failures


def through_cli(args) -> int:
    """Mutations through ``netc compile`` as separate processes, counted by exit status; returns the failures."""
    folder = args.save / "cli"
    folder.mkdir(parents=True, exist_ok=True)
    by_status: Counter = Counter()
    kinds: Counter = Counter()
    failures = 0
    slowest = 0.0
    for number, (name, plan, text) in enumerate(mutated_samples(args.count, seed=args.seed, most=args.steps)):
        path = folder / f"m{number:05d}_{name}"
        path.write_text(text, encoding="utf-8")
        started = time.perf_counter()
        try:
            run = subprocess.run([sys.executable, "-m", "netc", "compile", str(path)], capture_output=True, text=True,
                                 timeout=args.timeout, stdin=subprocess.DEVNULL, cwd=ROOT)  # fmt: skip
        except subprocess.TimeoutExpired:
            by_status["timeout"] += 1
            failures += 1
            print(f"timeout: {_save(args.save, number, name, plan, text, 'netc compile went past the deadline')}")
            continue
        slowest = max(slowest, time.perf_counter() - started)
        by_status[run.returncode] += 1
        try:
            kinds[check_cli(run.returncode, run.stdout, run.stderr)] += 1
            path.unlink()
        except AssertionError as exc:
            failures += 1
            problem = f"{exc}\n--- standard error ---\n{run.stderr}"
            print(f"bad run: {_save(args.save, number, name, plan, text, problem)}")
    print(f"\n{args.count} mutated netlists through `netc compile` (seed {args.seed}), slowest run {slowest:.1f} s")
    for status, count in sorted(by_status.items(), key=str):
        print(f"  exit {status}: {count}")
    for kind, count in sorted(kinds.items()):
        print(f"  {kind}: {count}")
    return failures


def with_atheris(args, rest: list[str]) -> int:
    """Coverage-guided fuzzing of the front end: any exception but a NetlistError stops it with a crash file."""
    try:
        import atheris
    except ModuleNotFoundError:
        print("atheris is not installed: pip install atheris", file=sys.stderr)
        return 2
    with atheris.instrument_imports():
        import netc
        from netc.netlist.diagnostics import NetlistError

    def one_input(data: bytes) -> None:
        try:
            netc.parse(data.decode("utf-8", errors="replace"), filename="atheris.cir")
        except NetlistError:
            pass

    seeds = args.save / "atheris_corpus"
    seeds.mkdir(parents=True, exist_ok=True)
    for sample in (ROOT / "samples").glob("*.cir"):
        (seeds / sample.name).write_bytes(sample.read_bytes())
    atheris.Setup([sys.argv[0], *rest, str(seeds)], one_input)
    atheris.Fuzz()
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    rest = argv[argv.index("--") + 1 :] if "--" in argv else []
    argv = argv[: argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--count", type=int, help="mutations to run (default 3000; 300 with --cli)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--steps", type=int, default=4, help="most mutation steps per netlist")
    parser.add_argument("--analyses", action="store_true", help="run op and ac as well as compile and tf")
    parser.add_argument("--timeout", type=float, default=10.0, help="deadline of one run [s]")
    parser.add_argument("--cli", action="store_true", help="run `netc compile` as a separate process per netlist")
    parser.add_argument("--atheris", action="store_true", help="coverage-guided fuzzing of the front end; "
                        "arguments after -- go to libFuzzer")  # fmt: skip
    parser.add_argument("--save", type=Path, default=ROOT / "bench" / "results" / "fuzz", help="where failures go")
    args = parser.parse_args(argv)
    if args.atheris:
        return with_atheris(args, rest)
    args.count = args.count or (300 if args.cli else 3000)
    warnings.simplefilter("ignore")  # numpy's overflow warnings on extreme values are expected here
    os.environ.setdefault("PYTHONWARNINGS", "ignore")
    failures = through_cli(args) if args.cli else in_process(args)
    print(f"\n{failures} failure(s)" + (f"; reproducers in {args.save}" if failures else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
