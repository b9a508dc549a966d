"""How fast netc compiles: course circuits in-process, RC ladders whole-process, against ngspice.

Prints times, peak memory and ratios; asserts nothing. Run:

    python bench/bench_compile.py            # 10^4 and 10^5 sections
    python bench/bench_compile.py --quick    # 10^3 and 10^4

Targets (issues 3 and 4): a course circuit compiles in <= 10 ms and its
transfer functions take <= 5 ms in-process; a 10^4-section RC ladder
compiles in <= 1 s and 10^5 in <= 10 s whole-process; poles and zeros of a
500-state circuit in <= 2 s. ngspice has no state-space compiler: its
whole-process ``op`` on the same netlist is printed as the reference for
reading and setting up the circuit.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.ladders import rc_ladder  # noqa: E402
from tests.support import ngspice  # noqa: E402

CHILD = """
import resource, sys, time
start = time.perf_counter()
import netc
model = netc.compile(netc.load(sys.argv[1]), outputs=[sys.argv[2]])
elapsed = time.perf_counter() - start
print(elapsed, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, model.A.shape[0])
"""


def whole_process(path: Path, output: str, repeat: int) -> tuple[float, float, int]:
    """Median wall time [s] of a fresh `python` compiling the netlist, its peak RSS [MiB], and the order."""
    times, memory, order = [], 0.0, 0
    for _ in range(repeat):
        start = time.perf_counter()
        result = subprocess.run(
            [sys.executable, "-c", CHILD, str(path), output], capture_output=True, text=True, check=True
        )
        times.append(time.perf_counter() - start)
        _, rss, order = result.stdout.split()
        memory = max(memory, float(rss))
    return statistics.median(times), memory, int(order)


def load() -> str:
    """The load averages over 1, 5 and 15 minutes, printed beside each timing."""
    return "load " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def in_process(function, circuit, repeat: int = 50) -> float:
    """Median wall time [s] of ``function`` on a fresh copy of ``circuit`` each time
    (a circuit caches its own lookups: the copy makes every call do all the work)."""
    times = []
    for _ in range(repeat):
        fresh = dataclasses.replace(circuit)
        start = time.perf_counter()
        function(fresh)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def course_circuits() -> None:
    import netc

    print(f"course circuits, in-process, each from a freshly read circuit (median of 50; {load()})")
    print(f"  {'sample':44s} {'compile':>10s} {'tf':>10s}")
    for path in sorted((ROOT / "samples").glob("*.cir")):
        circuit = netc.load(path)
        try:
            compile_time = in_process(netc.compile, circuit)
            tf_time = in_process(netc.transfer_functions, circuit) if circuit.elements else float("nan")
        except netc.NetcError:
            continue
        print(f"  {path.stem:44s} {compile_time * 1e3:8.2f}ms {tf_time * 1e3:8.2f}ms")


def poles_and_zeros(states: int = 500) -> None:
    import netc

    circuit = netc.parse(rc_ladder(states))
    seconds = in_process(lambda c: netc.transfer_functions(c, outputs=[f"v(n{states})"]), circuit, repeat=3)
    print(f"\npoles and zeros of a {states}-state RC ladder, in-process (median of 3): {seconds:.3f} s ({load()})")


def ladders(sizes, repeat: int) -> None:
    print(f"\nRC ladders, whole process (median of {repeat} runs)")
    print(f"  {'sections':>9s} {'netc':>9s} {'peak MiB':>9s} {'ngspice op':>11s} {'ratio':>7s}")
    with tempfile.TemporaryDirectory() as folder:
        for n in sizes:
            path = Path(folder) / f"rc{n}.cir"
            path.write_text(rc_ladder(n))
            seconds, memory, order = whole_process(path, f"v(n{n})", repeat)
            reference = ngspice.timed(path, [".op"], repeat=repeat) if ngspice.available() else float("nan")
            print(
                f"  {n:9d} {seconds:8.2f}s {memory:9.0f} {reference:10.2f}s {seconds / reference:6.2f}x  ({order} states; {load()})"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller ladders")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    course_circuits()
    poles_and_zeros()
    ladders((1_000, 10_000) if args.quick else (10_000, 100_000), args.repeat)


if __name__ == "__main__":
    main()
