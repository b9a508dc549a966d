"""Noise analysis of a 10^4-section RC ladder: netc's noise against its own AC sweep, and against ngspice's ``.noise``.

Prints times, ratios and the load average; asserts nothing. Run:

    python bench/bench_noise.py            # 10 000 sections, 101 frequencies
    python bench/bench_noise.py --quick    # 1 000 sections

Target (issue 19): the noise spectrum (every resistor's contribution, the
output and input-referred densities and the totals) at 101 frequencies no
slower than twice the AC sweep of the same circuit at the same frequencies.
Both are timed in-process on the circuit read once (medians of ``--repeat``
runs, after one warm-up run each); ngspice's ``.noise`` and ``netc noise``
are timed as whole processes on the same netlist file. Before timing,
netc's totals are compared with ngspice's on the ladder.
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

import netc  # noqa: E402
from bench.ladders import rc_ladder  # noqa: E402
from netc.solvers.noise import noise_frequencies  # noqa: E402
from tests.support import ngspice  # noqa: E402

__all__ = ["median_time", "main"]


def median_time(function, *, repeat: int) -> float:
    """Median wall time [s] of ``function()`` over ``repeat`` runs, after one run not counted."""
    function()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _process_time(command: list[str], *, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="1 000 sections instead of 10 000")
    parser.add_argument("--repeat", type=int, default=5, help="timed runs per measurement (median)")
    args = parser.parse_args(argv)
    sections = 1_000 if args.quick else 10_000
    card = f".noise v(n{sections}) V1 dec 20 1 1e5"
    text = rc_ladder(sections, analyses=[card])
    circuit = netc.parse(text)
    freqs = noise_frequencies("dec", 20, 1, 1e5)
    output = f"v(n{sections})"
    print(f"RC ladder, {sections} sections, {freqs.size} frequencies; load average {os.getloadavg()[0]:.1f}")

    ac = median_time(lambda: netc.ac(circuit, freqs, outputs=[output]), repeat=args.repeat)
    noise = median_time(lambda: netc.noise(circuit), repeat=args.repeat)
    print(f"in-process: netc ac {ac:.3f} s, netc noise {noise:.3f} s, noise / ac = {noise / ac:.2f} (target <= 2)")

    with tempfile.TemporaryDirectory(prefix="netc-bench-noise-") as tmp:
        path = Path(tmp) / "ladder.cir"
        path.write_text(text)
        whole = _process_time([sys.executable, "-m", "netc", "noise", str(path), "--format", "json"], repeat=3)
        print(f"whole process: netc noise {whole:.3f} s", end="")
        if ngspice.available():
            result = netc.noise(circuit)
            run = ngspice.run_deck("ladder", text.splitlines()[1:-2], [card[1:]])
            totals = run.plots[-1][1] if run.plots else {}
            reference = totals.get("v(onoise_total)")
            if reference is not None:
                error = abs(result.onoise_total - reference[0]) / reference[0]
                print(
                    f"; onoise_total {result.onoise_total:.6e} V vs ngspice {reference[0]:.6e} V (rel. diff {error:.1e})"
                )
            spice = ngspice.timed(path, [card], repeat=3)
            print(f"whole process: ngspice .noise {spice:.3f} s, netc / ngspice = {whole / spice:.2f}")
        else:
            print("; ngspice not installed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
