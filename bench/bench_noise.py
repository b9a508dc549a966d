"""Noise analysis of a 10^4-section RC ladder: netc's noise against its own AC sweep, and against ngspice's ``.noise``.

Prints times, ratios and the load average; asserts nothing. Run:

    python bench/bench_noise.py            # 10 000 sections, 101 frequencies
    python bench/bench_noise.py --quick    # 1 000 sections

Target (issue 19): the noise spectrum (every resistor's contribution, the
output and input-referred densities and the totals) at 101 frequencies no
slower than twice the AC sweep of the same circuit at the same frequencies.
Both are timed in-process on the circuit read once (medians of ``--repeat``
runs, after one warm-up run each), in wall time and in CPU time, which
other processes on a loaded machine disturb less; ngspice's ``.noise``
and ``netc noise --format json`` are timed as whole processes on the same
netlist file, wall and CPU (user + system) time. ``netc`` runs as an
installed package does, from cached bytecode: the child's environment
drops ``PYTHONDONTWRITEBYTECODE`` and one run warms the cache. Before
timing, netc's totals are compared with ngspice's on the ladder.
"""

from __future__ import annotations

import argparse
import os
import resource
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


def median_time(function, *, repeat: int) -> tuple[float, float]:
    """Median wall and CPU times [s] of ``function()`` over ``repeat`` runs, after one run not counted."""
    function()
    walls, cpus = [], []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        function()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus)


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _process_time(command: list[str], *, repeat: int) -> tuple[float, float]:
    """Median wall and CPU times [s] of a whole process, after one run not counted (which caches its bytecode)."""
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONDONTWRITEBYTECODE"}
    walls, cpus = [], []
    for k in range(repeat + 1):
        start, cpu = time.perf_counter(), _children_cpu()
        subprocess.run(
            command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=environment
        )
        if k:
            walls.append(time.perf_counter() - start)
            cpus.append(_children_cpu() - cpu)
    return statistics.median(walls), statistics.median(cpus)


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
    load = " ".join(f"{value:.1f}" for value in os.getloadavg())
    print(f"RC ladder, {sections} sections, {freqs.size} frequencies; load average {load} on {os.cpu_count()} cores")

    ac, ac_cpu = median_time(lambda: netc.ac(circuit, freqs, outputs=[output]), repeat=args.repeat)
    noise, noise_cpu = median_time(lambda: netc.noise(circuit), repeat=args.repeat)
    print(f"in-process wall: netc ac {ac:.3f} s, netc noise {noise:.3f} s, noise / ac = {noise / ac:.2f} (target <= 2)")
    print(
        f"in-process CPU:  netc ac {ac_cpu:.3f} s, netc noise {noise_cpu:.3f} s, noise / ac = {noise_cpu / ac_cpu:.2f}"
    )

    with tempfile.TemporaryDirectory(prefix="netc-bench-noise-") as tmp:
        path = Path(tmp) / "ladder.cir"
        path.write_text(text)
        whole, whole_cpu = _process_time(
            [sys.executable, "-m", "netc", "noise", str(path), "--format", "json"], repeat=3
        )
        print(f"whole process: netc noise {whole:.3f} s wall, {whole_cpu:.3f} s CPU", end="")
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
            cpu = _children_cpu()
            spice = ngspice.timed(path, [card], repeat=3)
            spice_cpu = (_children_cpu() - cpu) / 3
            print(
                f"whole process: ngspice .noise {spice:.3f} s wall, {spice_cpu:.3f} s CPU (mean); "
                f"netc / ngspice = {whole / spice:.2f} wall, {whole_cpu / spice_cpu:.2f} CPU"
            )
        else:
            print("; ngspice not installed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
