"""AC analysis of large RLC ladders: netc against ngspice, whole process, side by side.

Prints times, netc's peak memory and the ratios; asserts nothing. Run:

    python bench/bench_ac.py             # 20 000 sections x 1001 points, 10^5 sections x 101 points
    python bench/bench_ac.py --quick     # 2 000 sections x 1001 points, 10^4 x 101

Targets (issue 5): 20 000 sections, 1001 points: netc >= 5x faster than
ngspice; 10^5 sections, 101 points: netc <= 10 s and <= 1 GB peak RSS.
Both programs read the same netlist and report only the far-end voltage
(ngspice keeps just that vector: ``.save``); times are medians of
``--repeat`` runs of the whole process (start-up, parsing, analysis,
output).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.ladders import rlc_ladder  # noqa: E402
from tests.support import ngspice  # noqa: E402

__all__ = ["netc_run"]


def netc_run(arguments: list[str], *, repeat: int) -> tuple[float, float]:
    """Median wall time [s] of ``netc ARGUMENTS`` as a fresh process, and its largest peak RSS [MiB]."""
    times, peak = [], 0.0
    for _ in range(repeat):
        start = time.perf_counter()
        child = subprocess.Popen(
            [sys.executable, "-m", "netc.cli", *arguments],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            cwd=ROOT,
        )
        _, status, usage = os.wait4(child.pid, 0)
        times.append(time.perf_counter() - start)
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode != 0:
            raise RuntimeError(f"netc {' '.join(arguments)} failed: {child.stderr.read().decode()}")
        peak = max(peak, usage.ru_maxrss / 1024)
    return statistics.median(times), peak


def case(sections: int, sweep: str, repeat: int, folder: Path) -> None:
    output = f"v(n{sections})"
    path = folder / f"rlc{sections}.cir"
    path.write_text(rlc_ladder(sections))
    kind, points, fstart, fstop = sweep.split()
    seconds, peak = netc_run(["ac", str(path), "--output", output, "--sweep", sweep, "--format", "csv"], repeat=repeat)
    analysis = [f".ac {kind} {points} {fstart} {fstop}", f".save {output}"]
    reference = ngspice.timed(path, analysis, repeat=repeat) if ngspice.available() else float("nan")
    print(
        f"  {sections:9d} {sweep:>18s} {seconds:8.2f}s {peak:9.0f} {reference:9.2f}s {reference / seconds:8.2f}x"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="ladders ten times smaller")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    small, large = (2_000, 10_000) if args.quick else (20_000, 100_000)
    print(f"RLC ladder AC, whole process, median of {args.repeat} (ratio = ngspice time / netc time)")
    print(f"  {'sections':>9s} {'sweep':>18s} {'netc':>9s} {'peak MiB':>9s} {'ngspice':>10s} {'ratio':>9s}")
    with tempfile.TemporaryDirectory(prefix="netc-bench-") as folder:
        case(small, "dec 200 1k 100meg", args.repeat, Path(folder))  # 1001 points
        case(large, "dec 20 1k 100meg", args.repeat, Path(folder))  # 101 points


if __name__ == "__main__":
    main()
