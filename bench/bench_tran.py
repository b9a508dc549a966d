"""Transient analysis: netc against ngspice on an RLC ladder and on cascaded Sallen-Key stages.

Prints times, accuracies and ratios; asserts nothing. Run:

    python bench/bench_tran.py            # 20 000-section ladder, 200 Sallen-Key stages
    python bench/bench_tran.py --quick    # 2 000 sections, 50 stages

Targets (issue 5), whole process, median of ``--repeat`` runs, 1000 output
points: the RLC ladder (netc's sparse Radau IIA path) >= 5x faster than
ngspice; the Sallen-Key cascade (a compiled state-space model of two
states a stage, integrated exactly) >= 20x faster. Accuracy: the same
Radau IIA settings on a 30-section ladder, and the exact path on a 20-stage
cascade, against tight ngspice runs (reltol 1e-6, steps <= tstep/1000),
as a fraction of full scale (target 2e-3). ngspice runs with its default
options, keeping only the output vector (``.save``). The load average is
printed beside the times: other work on the machine slows both programs,
not always alike.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.bench_ac import netc_run  # noqa: E402
from bench.ladders import rlc_ladder, sallen_key_cascade  # noqa: E402
from tests.support import ngspice  # noqa: E402

LADDER_TRAN = (1e-6, 1e-3)  # tstep, tstop: 1000 points over the line's 632 us delay and beyond
SALLEN_KEY_TRAN = (1e-4, 0.1)


def speed(name: str, text: str, output: str, tran: tuple[float, float], repeat: int, folder: Path) -> None:
    path = folder / f"{name}.cir"
    path.write_text(text)
    tstep, tstop = tran
    arguments = [
        "tran",
        str(path),
        "--output",
        output,
        "--tstep",
        repr(tstep),
        "--tstop",
        repr(tstop),
        "--format",
        "csv",
    ]
    seconds, peak = netc_run(arguments, repeat=repeat)
    analysis = [f".tran {tstep!r} {tstop!r}", f".save {output}"]
    reference = ngspice.timed(path, analysis, repeat=repeat) if ngspice.available() else float("nan")
    load = " ".join(f"{v:.1f}" for v in os.getloadavg())
    print(f"  {name:28s} {seconds:8.2f}s {peak:9.0f} {reference:9.2f}s {reference / seconds:8.2f}x   {load}")


def accuracy(name: str, model, text: str, output: str, tran: tuple[float, float]) -> None:
    """Max |netc - tight ngspice| over full scale, on ngspice's grid."""
    from netc.solvers.transient import transient

    tstep, tstop = tran
    time, reference = ngspice.run_tran(text, [output], tstep, tstop, tmax=tstep / 1000)
    _, ours = transient(model, tstep=tstep, tstop=tstop)
    expected = reference[output]
    error = np.abs(ours[output][: expected.size] - expected).max() / np.abs(expected).max()
    print(f"  {name:44s} {error:9.1e} of full scale")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller circuits")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    import netc
    from netc.compiler import build_descriptor

    sections, stages = (2_000, 50) if args.quick else (20_000, 200)
    print(f"Transient, 1000 points, whole process, median of {args.repeat} (ratio = ngspice time / netc time)")
    print(
        f"  {'circuit':28s} {'netc':>9s} {'peak MiB':>9s} {'ngspice':>10s} {'ratio':>9s}   load average (1, 5, 15 min)"
    )
    with tempfile.TemporaryDirectory(prefix="netc-bench-") as folder:
        speed(
            f"RLC ladder x{sections}", rlc_ladder(sections), f"v(n{sections})", LADDER_TRAN, args.repeat, Path(folder)
        )
        speed(
            f"Sallen-Key x{stages}",
            sallen_key_cascade(stages),
            f"v(o{stages - 1})",
            SALLEN_KEY_TRAN,
            args.repeat,
            Path(folder),
        )
    if not ngspice.available():
        return
    print("Accuracy against tight ngspice runs")
    ladder = rlc_ladder(30)
    accuracy(
        "RLC ladder x30, Radau IIA (the large-circuit path)",
        build_descriptor(netc.parse(ladder), outputs=["v(n30)"]),
        ladder,
        "v(n30)",
        (1e-7, 3e-5),
    )
    cascade = sallen_key_cascade(20, pulse="PULSE(0 1 0 10u 10u 2m 4m)")
    accuracy(
        "Sallen-Key x20, exact hold (the state-space path)",
        netc.compile(netc.parse(cascade), outputs=["v(o19)"]),
        cascade,
        "v(o19)",
        (1e-5, 1e-2),
    )


if __name__ == "__main__":
    main()
