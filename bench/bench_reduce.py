"""``netc reduce`` on RC ladders, RC meshes and an RLC line: time, memory and error, whole process.

Prints, for each circuit, the MNA size, the reduced order and method, the
wall time of ``netc reduce FILE --order N --format json`` as a fresh process
(min, median and max of the repeats), its peak memory, the error netc
measured (max |H - Hr| over the peak |H|, DC to 100 x the dominant pole),
an independent check of that error, whether the reduced model is passive,
and the load average; asserts nothing. Run:

    python bench/bench_reduce.py               # ladders of 10^3..10^5 sections, 50x50 and 100x100 meshes, an RLC line
    python bench/bench_reduce.py --quick       # the smaller ones only
    python bench/bench_reduce.py --order 20 --repeat 5

The RLC line runs twice: from DC to 100 x its dominant pole, and over
``--band "0 100k"``.

The independent check, max |H - Hr| over the peak |H| again: for a ladder,
H from the product of its sections' chain matrices (a closed form) at 400
frequencies and DC; for the others, ngspice's ``ac`` at 12 frequencies
across netc's grid and one a thousand times below it, for the peak (when
ngspice is installed). The target (issue 22): a 10^4-
section ladder and a 100 x 100 mesh to <= 30 states within 1e-4 of the peak
in <= 5 s.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.bench_ac import load, measured  # noqa: E402
from bench.ladders import rc_ladder, rlc_ladder  # noqa: E402
from tests.support import ngspice  # noqa: E402

#: the ladders' element values (bench.ladders' defaults)
R, C = 1e3, 1e-9


def rc_mesh(rows: int, cols: int, *, r: float = 1e3, c: float = 1e-12) -> str:
    """R between neighbours, C to ground, driven at corner n0_0 through 100 Ohm; the output is the far corner."""
    cards = ["V1 in 0 DC 0 AC 1", "Rs in n0_0 100"]
    count = 0
    for i in range(rows):
        for j in range(cols):
            if j + 1 < cols:
                count += 1
                cards.append(f"R{count} n{i}_{j} n{i}_{j + 1} {r:g}")
            if i + 1 < rows:
                count += 1
                cards.append(f"R{count} n{i}_{j} n{i + 1}_{j} {r:g}")
            cards.append(f"C{i}_{j} n{i}_{j} 0 {c:g}")
    return "\n".join([f"RC mesh {rows}x{cols}", *cards, f".save v(n{rows - 1}_{cols - 1})", ".end", ""])


def ladder_response(sections: int, freqs: np.ndarray) -> np.ndarray:
    """v(n_sections) / V1 of the open RC ladder: 1 / T[0, 0] of the product of [[1 + sRC, R], [sC, 1]]."""
    s = 2j * np.pi * np.asarray(freqs, dtype=float)
    section = np.empty((s.size, 2, 2), dtype=complex)
    section[:, 0, 0], section[:, 0, 1], section[:, 1, 0], section[:, 1, 1] = 1 + s * R * C, R, s * C, 1
    chain, power, k = np.broadcast_to(np.eye(2, dtype=complex), section.shape).copy(), section, sections
    while k:
        if k & 1:
            chain = chain @ power
        power, k = power @ power, k >> 1
    return 1.0 / chain[:, 0, 0]


def reduced_response(data: dict, freqs: np.ndarray) -> np.ndarray:
    """The reduced model's H(j 2 pi f) from its JSON, first input to first output."""
    A, B, Cm, D = (np.array(data[k], dtype=float) for k in "ABCD")
    n = A.shape[0]
    return np.array([(Cm @ np.linalg.solve(2j * np.pi * f * np.eye(n) - A, B) + D)[0, 0] for f in freqs])


def check(kind: str, sections: int, text: str, data: dict) -> str:
    """An error measured without netc's reference solvers: the ladder's closed form, else ngspice."""
    grid = data["grid"]
    freqs = np.concatenate([[0.0], np.geomspace(grid["fmin"], grid["fmax"], 400 if kind == "ladder" else 12)])
    if kind == "ladder":
        full = ladder_response(sections, freqs)
    else:
        if not ngspice.available():
            return "no ngspice"
        output = data["outputs"][0]
        freqs[0] = grid["fmin"] / 1e3  # ngspice's ac starts above DC: near it, for the peak
        try:
            _, responses = ngspice.run_ac(text, [output], freqs, timeout=600)
        except ngspice.NgspiceError as exc:
            return f"ngspice failed: {str(exc).splitlines()[0][:40]}"
        full = responses[output]
    error = np.abs(reduced_response(data, freqs) - full).max() / np.abs(full).max()
    return f"{error:.1e} ({'chain matrix' if kind == 'ladder' else 'ngspice'})"


def case(name: str, kind: str, sections: int, text: str, folder: Path, args, extra: tuple[str, ...] = ()) -> None:
    path, out = folder / f"{name}.cir", folder / f"{name}.json"
    path.write_text(text)
    before = load()
    runs = [
        measured([sys.executable, "-m", "netc", "reduce", str(path), "--order", str(args.order), "--format", "json",
                  "-o", str(out), *extra], repeat=1, cwd=ROOT)
        for _ in range(args.repeat)
    ]  # fmt: skip
    times = sorted(t for t, _ in runs)
    peak = max(p for _, p in runs)
    data = json.loads(out.read_text())
    passive = data["passivity"]["passive"]
    print(
        f"  {name:>14s} {data['full_model']['unknowns']:8d} {data['order']:5d} {data['method']:>7s} "
        f"{times[0]:6.2f} {statistics.median(times):6.2f} {times[-1]:6.2f} {peak:6.0f} "
        f"{data['error']:9.1e}  {check(kind, sections, text, data):>24s}  {str(passive):>7s} {before:>4s}-{load():>4s}",
        flush=True,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only the smaller circuits")
    parser.add_argument("--order", type=int, default=30, help="the reduced order (default 30)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each (min, median and max are shown)")
    args = parser.parse_args()
    ladders = (1_000, 10_000) if args.quick else (1_000, 10_000, 100_000)
    meshes = (50,) if args.quick else (50, 100)
    line = 200 if args.quick else 1000
    print(f"netc reduce FILE --order {args.order} --format json, whole process, {args.repeat} runs each")
    print(
        f"  {'circuit':>14s} {'unknowns':>8s} {'order':>5s} {'method':>7s} {'min':>6s} {'median':>6s} {'max':>6s} "
        f"{'MiB':>6s} {'error':>9s}  {'independent check':>24s}  {'passive':>7s} {'load':>9s}"
    )
    with tempfile.TemporaryDirectory(prefix="netc-reduce-") as name:
        folder = Path(name)
        for sections in ladders:
            case(
                f"rc ladder {sections:g}".replace(" ", "_"),
                "ladder",
                sections,
                rc_ladder(sections, analyses=[f".save v(n{sections})"]),
                folder,
                args,
            )
        for size in meshes:
            case(f"rc_mesh_{size}x{size}", "mesh", size, rc_mesh(size, size), folder, args)
        text = rlc_ladder(line, analyses=[f".save v(n{line})"])
        case(f"rlc_line_{line}", "line", line, text, folder, args)
        case(f"rlc_line_{line}_100k", "line", line, text, folder, args, ("--band", "0 100k"))
    print(f"(passive: the reduced model's passivity as netc states it. The RLC line is a lossy LC ladder of "
          f"{math.sqrt(1e-6 / 1e-9):.1f} Ohm: its response up to 100 x its dominant pole has a resonance every "
          f"{1 / (2 * line * math.sqrt(1e-6 * 1e-9)) / 1e3:.0f} kHz and needs far more states; _100k is the same line with --band \"0 100k\")")  # fmt: skip


if __name__ == "__main__":
    main()
