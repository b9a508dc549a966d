"""AC analysis of a large RLC ladder: netc against ngspice, whole process, side by side.

Prints times, peak memory, the ratio and the load average; asserts nothing. Run:

    python bench/bench_ac.py             # 20 000 sections x 1001 points
    python bench/bench_ac.py --quick     # 2 000 sections x 1001 points

Target (issue 5): 20 000 sections, 1001 points: netc >= 5x faster than
ngspice. Both programs read the same netlist file (its ``.ac`` line and a
``.save`` of the far-end voltage, so ngspice keeps just that vector); times
are medians of ``--repeat`` runs of the whole process (start-up, parsing,
analysis, output). Before timing, netc's answer on a 200-section ladder is
compared with ngspice's. The 10^5- and 10^6-section ladders are in
``bench/bench_scale.py``.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.ladders import rlc_ladder  # noqa: E402
from tests.support import ngspice  # noqa: E402

__all__ = ["measured", "netc_run", "ngspice_run", "accuracy", "load"]


def load() -> str:
    """The 1-minute load average, to print beside a timing (2 cores: above 1 the runs compete)."""
    return f"{os.getloadavg()[0]:.1f}"


def measured(command: list[str], *, repeat: int, timeout: float = float("inf"), **popen) -> tuple[float, float]:
    """Median wall time [s] of ``command`` run as a fresh process, and its largest peak RSS [MiB].

    A run past ``timeout`` [s] is killed and the result is (inf, peak so far).
    The peak is read by ``/usr/bin/time`` where it exists: Linux counts in a
    child's own maximum RSS the memory of the process it was forked from
    (this benchmark's, with netc loaded), and ``time`` is a small parent.
    """
    times, peak = [], 0.0
    with tempfile.TemporaryDirectory() as folder:
        report = Path(folder) / "rss"
        wrapped = (
            ["/usr/bin/time", "-f", "%M", "-o", str(report), *command] if os.path.exists("/usr/bin/time") else command
        )
        for _ in range(repeat):
            start = time.perf_counter()
            child = subprocess.Popen(
                wrapped, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                start_new_session=True, **popen,
            )  # fmt: skip
            while True:  # polled, so that a timeout can stop it
                pid, status, usage = os.wait4(child.pid, os.WNOHANG)
                if pid:
                    break
                if time.perf_counter() - start > timeout:
                    os.killpg(child.pid, signal.SIGKILL)  # time and the command it runs
                    os.wait4(child.pid, 0)
                    child.returncode = -9
                    return float("inf"), peak
                time.sleep(0.005)
            times.append(time.perf_counter() - start)
            child.returncode = os.waitstatus_to_exitcode(status)
            if child.returncode != 0:
                raise RuntimeError(f"{' '.join(command)} failed: {child.stderr.read().decode()[-2000:]}")
            kilobytes = float(report.read_text().split()[-1]) if wrapped is not command else usage.ru_maxrss
            peak = max(peak, kilobytes / 1024)
    return statistics.median(times), peak


def netc_run(arguments: list[str], *, repeat: int) -> tuple[float, float]:
    """``measured`` for ``netc ARGUMENTS``."""
    return measured([sys.executable, "-m", "netc", *arguments], repeat=repeat, cwd=ROOT)


def ngspice_run(path: Path, *, repeat: int, timeout: float = float("inf")) -> tuple[float, float]:
    """``measured`` for ``ngspice -b`` on the netlist at ``path`` (its own analyses), writing a rawfile."""
    if not ngspice.available():
        return float("nan"), float("nan")
    home = path.parent
    command = ["ngspice", "-b", "-r", str(path.with_suffix(".raw")), str(path)]
    return measured(command, repeat=repeat, timeout=timeout, cwd=home, env={**os.environ, "HOME": str(home)})


def accuracy(text: str, output: str, sweep: tuple[str, int, float, float]) -> float:
    """The largest relative difference between netc's and ngspice's AC response of ``output``.

    Over the frequencies where ngspice's response is within 240 dB of its
    peak (further down, a long ladder's response underflows).
    """
    import netc
    from netc.solvers import sweep_frequencies

    if not ngspice.available():
        return float("nan")
    freqs, reference = ngspice.run_ac(text, [output], sweep)
    ours = netc.ac(netc.parse(text), sweep_frequencies(*sweep), outputs=[output])[1][output]
    size = np.abs(reference[output])
    shown = size >= 1e-12 * size.max()
    return float(np.max(np.abs(ours - reference[output])[shown] / size[shown]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a ladder ten times smaller")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    sections = 2_000 if args.quick else 20_000
    sweep = ("dec", 200, 1e3, 1e8)  # 1001 points
    error = accuracy(rlc_ladder(200), "v(n200)", sweep)
    print(
        f"accuracy: 200 sections, {sweep[1]} points a decade: largest relative difference from ngspice {error:.1e} (within 240 dB of the peak)"
    )
    output = f"v(n{sections})"
    card = f".ac {sweep[0]} {sweep[1]} {sweep[2]:g} {sweep[3]:g}"
    with tempfile.TemporaryDirectory(prefix="netc-bench-") as folder:
        path = Path(folder) / f"rlc{sections}.cir"
        path.write_text(rlc_ladder(sections, analyses=[card, f".save {output}"]))
        before = load()
        seconds, peak = netc_run(["ac", str(path), "--format", "csv"], repeat=args.repeat)
        reference, reference_peak = ngspice_run(path, repeat=args.repeat)
    print(f"RLC ladder AC, whole process, median of {args.repeat} (ratio = ngspice time / netc time)")
    print(
        f"  {'sections':>9s} {'analysis':>22s} {'netc':>8s} {'MiB':>5s} {'ngspice':>8s} {'MiB':>5s} {'ratio':>7s} {'load':>9s}"
    )
    print(f"  {sections:9d} {card:>22s} {seconds:7.2f}s {peak:5.0f} {reference:7.2f}s {reference_peak:5.0f} "
          f"{reference / seconds:6.2f}x {before:>4s}-{load():>4s}")  # fmt: skip


if __name__ == "__main__":
    main()
