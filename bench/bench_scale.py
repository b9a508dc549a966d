"""Circuits of 10^5-10^6 nodes: netc ac against ngspice on the same netlists, whole process, side by side.

Prints times, peak memory (each process's own maximum RSS), the ratios and
the load average; asserts nothing. Run:

    python bench/bench_scale.py                 # 10^5 RLC sections, 10^6 RC sections
    python bench/bench_scale.py --quick         # ten times smaller
    python bench/bench_scale.py --repeat 1 --ngspice-timeout 600

Targets (issue 7): RLC ladder of 10^5 sections, ``netc ac`` at 101 points
<= 10 s and <= 1 GB; RC ladder of 10^6 sections, parsed, compiled to the
sparse descriptor and solved at 101 points, goal <= 60 s and <= 2 GB. Each
netlist file holds its ``.ac`` line and a ``.save`` of the far-end voltage,
and both programs read that same file. ngspice takes minutes here: a run
past ``--ngspice-timeout`` is stopped and shown as ``>`` the timeout.
Before timing, netc's answers on a 300-section RLC and a 1000-section RC
ladder are compared with ngspice's.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.bench_ac import accuracy, load, netc_run, ngspice_run  # noqa: E402
from bench.ladders import rc_ladder, rlc_ladder  # noqa: E402

#: 101 points from 1 kHz to 100 MHz
SWEEP = ("dec", 20, 1e3, 1e8)
CARD = ".ac dec 20 1k 100meg"


def _analyses(sections: int) -> list[str]:
    return [CARD, f".save v(n{sections})"]


def case(name: str, text: str, sections: int, folder: Path, args) -> None:
    path = folder / f"{name}{sections}.cir"
    path.write_text(text)
    before = load()
    seconds, peak = netc_run(["ac", str(path), "--format", "csv"], repeat=args.repeat)
    reference, reference_peak = ngspice_run(path, repeat=args.ngspice_repeat, timeout=args.ngspice_timeout)
    shown = f">{args.ngspice_timeout:.0f}s" if reference == float("inf") else f"{reference:.2f}s"
    print(f"  {name:>4s} {sections:9d} {seconds:8.2f}s {peak:6.0f} {shown:>9s} {reference_peak:6.0f} "
          f"{reference / seconds:7.1f}x {before:>4s}-{load():>4s}", flush=True)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="ladders ten times smaller")
    parser.add_argument("--repeat", type=int, default=3, help="netc runs (the median is shown)")
    parser.add_argument("--ngspice-repeat", type=int, default=1, help="ngspice runs (it takes minutes here)")
    parser.add_argument("--ngspice-timeout", type=float, default=900.0, help="seconds before an ngspice run is stopped")
    args = parser.parse_args()
    rlc, rc = (10_000, 100_000) if args.quick else (100_000, 1_000_000)
    for text, output in ((rlc_ladder(300), "v(n300)"), (rc_ladder(1000), "v(n1000)")):
        print(f"accuracy: {text.splitlines()[0]}, {CARD}: largest relative difference from ngspice "
              f"{accuracy(text, output, SWEEP):.1e}")  # fmt: skip
    print(f"netc ac at {CARD}, whole process: median of {args.repeat} for netc, of {args.ngspice_repeat} for ngspice")
    print(
        f"  {'':>4s} {'sections':>9s} {'netc':>9s} {'MiB':>6s} {'ngspice':>9s} {'MiB':>6s} {'ratio':>8s} {'load':>9s}"
    )
    with tempfile.TemporaryDirectory(prefix="netc-scale-") as folder:
        case("rlc", rlc_ladder(rlc, analyses=_analyses(rlc)), rlc, Path(folder), args)
        case("rc", rc_ladder(rc, analyses=_analyses(rc)), rc, Path(folder), args)


if __name__ == "__main__":
    main()
