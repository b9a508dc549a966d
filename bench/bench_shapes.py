"""AC and transient of large linear circuits of several shapes: netc against ngspice, side by side.

Prints, for every case, the wall and CPU times of both programs (whole
process, median of ``--repeat`` runs), their ratios and the load average;
then the accuracy of each shape on a smaller instance against ngspice (AC,
relative, within 240 dB of the peak) and against a tight ngspice run
(transient, at several outputs, each as a fraction of its own full scale), and
for the busy lines against their exact response too (``tests.support.uniform_line``:
the chain matrix in s and a Fourier-series inverse Laplace transform, summed to
200 MHz, which leaves about 2e-5 of the driven end's full scale of its own error
there and 1e-7 past it). Asserts nothing. Run:

    python bench/bench_shapes.py                  # the sizes of issue 22
    python bench/bench_shapes.py --quick          # about ten times smaller
    python bench/bench_shapes.py --only mesh --repeat 1
    python bench/bench_shapes.py --only AC --in-process   # the AC solve alone against a per-frequency LU
    python bench/bench_shapes.py --exact --only line      # the busy lines at full size against their exact response

The shapes: an RLC line matched at both ends whose wave reaches the far end
at a tenth of the run (``bench.shapes.busy_line``), square RC meshes driven
at a corner, Sallen-Key cascades (``bench.ladders``) and sparse random RLC
networks with controlled sources. The sources differ from case to case
(PULSE, SIN, PWL, a step at t = 0); the line runs under the first three. Both programs read the same netlist file,
which holds the analysis line and a ``.save`` of the output; ngspice runs
with its default options. Targets (issue 22): each ratio >= 10, the
1000-stage cascade's transient >= 60, measured once (``--only "Sallen-Key tran SIN"
--repeat 1 --timeout 900 --no-accuracy``, load 2.3-4.0): netc 2.2 s, ngspice
stopped unfinished at the 900 s timeout (11 min of CPU), so above 400 times. The line AC (20 000 sections, 1001
frequencies), measured once (``--only AC --repeat 1 --no-accuracy``, load 1.8): netc 0.73 s, ngspice 5.09 s, 7.0
times (CPU 6.2), below the target: about 0.35 s of netc's time is imports, 0.3 s reading and assembling and 0.2 s
the chain's elimination (``netc.solvers.frontal``), half of that its pivot check. Since the assembly reads the plain
cards as columns (no element objects made), load + ``netc.ac`` in one process takes 0.55-0.61 s of CPU where it took
0.68-0.73 s (median of 5, load 2.7); whole process (``--repeat 5``) 0.88 s, ngspice 5.36 s, 6.1 times, at load 2.5. Since the blocks'
node words are numbered once for the topology check and the assembly, load 0.19 -> 0.14-0.15 s and
descriptor 0.17 -> 0.10-0.11 s of CPU in one process; ``--only AC --repeat 3 --no-accuracy`` at load 4.9-7.1
(the machine shared by four benchmarking agents): netc 1.64 s, ngspice 32.8 s, whole-process CPU ratio 8.8
(the wall ratio, 20, counts ngspice's long run starved by the load more than netc's short one). The rest
of netc's CPU there: about 0.5 s of imports, of which numpy, scipy.sparse and SciPy's csgraph (which pulls
scipy.linalg in) about 0.35 s, all needed by the chain's path, and 0.25 s the AC solve. The rest of the AC set
in the same conditions (load 3.5-9.7): mesh 100 netc 14.6 s, ngspice 472 s (32 times, CPU 25); mesh 50 netc
3.9 s, ngspice 11.1 s (2.9, CPU 2.7); network netc 7.9 s, ngspice 20.6 s (2.6, CPU 2.7), both below the
target and unchanged by the numbering (netc's output and CPU time the same before and after); the cascade
netc about 1.35 s, ngspice's first run stopped unfinished after 12 min (6 min of CPU). Since a wide sparse system
whose factors are cheap (the network) is factored on one fill pattern found once, all points in compiled passes
(``netc.solvers.pattern_lu``), ``--only AC --repeat 3`` at load 7-12.6 (the cascade's ngspice stopped after 6.5 min):
line netc 4.79 s, ngspice 34.3 s (7.2, CPU 5.8); mesh 100 11.2 s, ngspice 300 s (27, CPU 31); mesh 50 2.78 s,
ngspice 4.67 s (1.7, CPU 1.9), the meshes on the projection sweep as before; and ``--only "network AC" --repeat 3``
at load 7.0: netc 6.83 s, ngspice 20.9 s (3.1, CPU 3.1; it was 2.4, CPU 2.1, at load 1.5), within 5e-14 of ngspice
at 100 nodes (and 1.1e-13 at 2000 to 10 000 nodes, in a scratch comparison). Neither reaches 10 whole process: in
one process at load ~9, the network's 2.1-2.2 s of CPU are numpy and scipy 0.3 s, netc's modules 0.08, reading
0.32-0.33, the descriptor 0.07 and AC 1.3-1.4 (numba's import and first kernel call about 0.55, the pattern's LU of
the 81 points 0.53-0.58, the condensation, orderings and output map the rest); mesh 50's 0.73-0.76 s: imports
0.38, reading 0.03, the AC sweep 0.31-0.33, where ten times ngspice's 1.6 s at load 1.8 leaves 0.16 s, less than
the imports alone. The machine's other work slows both
programs, not always alike: the CPU-time ratio is printed beside the wall
one (netc may use more than one core for AC, so its CPU time can exceed its
wall time).
"""

from __future__ import annotations

import argparse
import importlib
import os
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.ladders import sallen_key_cascade  # noqa: E402
from bench.shapes import busy_line, line_delay, random_network, rc_mesh  # noqa: E402
from tests.support import ngspice, uniform_line  # noqa: E402


@dataclass(frozen=True)
class Case:
    """One benchmark: a netlist text builder (size -> text without analyses), its output and its analysis."""

    name: str
    build: object  # callable: (size, analyses) -> netlist text
    output: str
    analysis: (
        tuple  # ("ac", variation, points, fstart, fstop), ("tran", tstep, tstop) or ("line",): 1000 points, 10 delays
    )
    size: int
    quick: int
    small: int  # the size the accuracy is measured on
    exact: object = None  # for a busy line: () -> (U(s), u(t)) of its source, for its exact response

    @property
    def probes(self) -> tuple[str, ...]:
        """The outputs the transient accuracy is measured at: the case's output, and the first and middle
        instances of its node name (templates on {n}, {last} and {half}), each against its own full scale."""
        stem = self.output.split("{")[0]
        if "_" in self.output:  # a mesh corner: the driven corner and the middle of the grid
            return ("v(x0_0)", "v(x{half}_{half})", self.output)
        return (f"{stem}0)", f"{stem}{{half}})", self.output)


def _line(source: str):
    return lambda n, analyses: busy_line(n, source=source, analyses=analyses)


def _mesh(source: str):
    return lambda n, analyses: rc_mesh(n, source=source, analyses=analyses)


def _network(source: str):
    return lambda n, analyses: random_network(n, source=source, analyses=analyses)


def _cascade(pulse: str):
    return lambda n, analyses: sallen_key_cascade(n, pulse=pulse, analyses=analyses)


def _analysis(case: Case, n: int) -> tuple:
    if case.analysis[0] == "line":
        stop = 10 * line_delay(n)
        return ("tran", stop / 1000, stop)
    return case.analysis


def _card(analysis: tuple) -> str:
    if analysis[0] == "ac":
        return f".ac {analysis[1]} {analysis[2]} {analysis[3]!r} {analysis[4]!r}"
    return f".tran {analysis[1]!r} {analysis[2]!r}"


def cases(quick: bool) -> list[Case]:
    """Every case; sizes and output names depend on the size, so outputs are templates on {n} and {last}."""
    return [
        Case("line AC", _line("DC 0 AC 1"), "v(n{n})", ("ac", "dec", 200, 1e3, 1e8), 20_000, 2_000, 200),
        Case(
            "line tran PULSE",
            _line("DC 0 PULSE(0 1 0 20n 20n 1 2)"),
            "v(n{n})",
            ("line",),
            20_000,
            2_000,
            100,
            lambda: uniform_line.pulse_source(1.0, 20e-9, 1.0, 20e-9, 2.0, 1),
        ),
        Case(
            "line tran SIN",
            _line("DC 0 SIN(0 1 200k)"),
            "v(n{n})",
            ("line",),
            20_000,
            2_000,
            100,
            lambda: uniform_line.sine_source(1.0, 200e3),
        ),
        Case(
            "line tran PWL",
            _line("DC 0 PWL(0 0 20n 1 1u 1 1.02u -0.5)"),
            "v(n{n})",
            ("line",),
            20_000,
            2_000,
            100,
            lambda: uniform_line.pwl_source([0, 20e-9, 1e-6, 1.02e-6], [0, 1, 1, -0.5]),
        ),
        Case("mesh AC", _mesh("DC 0 AC 1"), "v(x{last}_{last})", ("ac", "dec", 20, 1e3, 1e8), 100, 30, 10),
        Case("mesh AC", _mesh("DC 0 AC 1"), "v(x{last}_{last})", ("ac", "dec", 20, 1e3, 1e8), 50, 20, 10),
        Case(
            "mesh tran PWL",
            _mesh("DC 0 PWL(0 0 1n 1 2u 1 2.5u -0.5)"),
            "v(x{last}_{last})",
            ("tran", 5e-9, 5e-6),
            50,
            20,
            10,
        ),  # fmt: skip
        Case(
            "mesh tran step",
            _mesh("DC 0 PULSE(0 1 0 0 0 1 2)"),
            "v(x{last}_{last})",
            ("tran", 20e-9, 20e-6),
            100,
            30,
            10,
        ),
        Case(
            "Sallen-Key AC",
            _cascade("PULSE(0 1 0 10u 10u 20m 40m)"),
            "v(o{last})",
            ("ac", "dec", 50, 1.0, 1e5),
            1000,
            100,
            20,
        ),  # fmt: skip
        Case(
            "Sallen-Key tran PULSE",
            _cascade("PULSE(0 1 0 10u 10u 20m 40m)"),
            "v(o{last})",
            ("tran", 1e-4, 0.1),
            200,
            50,
            20,
        ),  # fmt: skip
        Case("Sallen-Key tran SIN", _cascade("SIN(0 1 500)"), "v(o{last})", ("tran", 1e-4, 0.1), 1000, 100, 20),
        Case("network AC", _network("DC 0 AC 1"), "v(k{last})", ("ac", "dec", 20, 1e6, 1e10), 5000, 500, 100),
        Case("network tran SIN", _network("DC 0 SIN(0 1 100meg)"), "v(k{last})", ("tran", 1e-10, 1e-7), 5000, 500, 100),
    ]


def _output(case: Case, n: int, template: str | None = None) -> str:
    return (case.output if template is None else template).format(n=n, last=n - 1, half=n // 2)


def measured(command: list[str], *, repeat: int, timeout: float, **popen) -> tuple[list[float], list[float]]:
    """Wall and CPU (user + system) times [s] of ``repeat`` runs of ``command`` as a fresh process.

    A run past ``timeout`` [s] is killed and counted as infinitely long.
    """
    walls, cpus = [], []
    for _ in range(repeat):
        start = time.perf_counter()
        child = subprocess.Popen(
            command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, **popen
        )
        while True:
            pid, status, usage = os.wait4(child.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() - start > timeout:
                child.kill()
                os.wait4(child.pid, 0)
                return walls + [float("inf")], cpus + [float("inf")]
            time.sleep(0.005)
        walls.append(time.perf_counter() - start)
        cpus.append(usage.ru_utime + usage.ru_stime)
        if os.waitstatus_to_exitcode(status) != 0:
            raise RuntimeError(f"{' '.join(command)} failed: {child.stderr.read().decode()[-2000:]}")
    return walls, cpus


def _netc_command(case: Case, path: Path, n: int) -> list[str]:
    analysis = _analysis(case, n)
    if analysis[0] == "ac":
        return [sys.executable, "-m", "netc", "ac", str(path), "--format", "csv"]
    return [sys.executable, "-m", "netc", "tran", str(path), "--output", _output(case, n), "--tstep",
            repr(analysis[1]), "--tstop", repr(analysis[2]), "--format", "csv"]  # fmt: skip


def _range(values: list[float]) -> str:
    return f"{statistics.median(values):7.2f}s [{min(values):.2f}-{max(values):.2f}]"


def speed(case: Case, n: int, folder: Path, args) -> None:
    analyses = [_card(_analysis(case, n)), f".save {_output(case, n)}"]
    path = folder / f"{case.name.replace(' ', '_')}_{n}.cir"
    path.write_text(case.build(n, analyses))
    before = os.getloadavg()[0]
    walls, cpus = measured(_netc_command(case, path, n), repeat=args.repeat, timeout=args.timeout, cwd=ROOT)
    if ngspice.available():
        env = {**os.environ, "HOME": str(folder)}
        command = ["ngspice", "-b", "-r", str(path.with_suffix(".raw")), str(path)]
        ng_walls, ng_cpus = measured(command, repeat=args.repeat, timeout=args.timeout, cwd=folder, env=env)
    else:
        ng_walls = ng_cpus = [float("nan")]
    ratio = statistics.median(ng_walls) / statistics.median(walls)
    cpu_ratio = statistics.median(ng_cpus) / statistics.median(cpus)
    ratios = sorted(a / b for a, b in zip(ng_walls, walls))
    print(f"  {case.name:22s} {n:6d}  netc {_range(walls)}  ngspice {_range(ng_walls)}  ratio {ratio:6.1f}x "
          f"[{ratios[0]:.1f}-{ratios[-1]:.1f}]  cpu ratio {cpu_ratio:6.1f}x  load {before:.1f}-{os.getloadavg()[0]:.1f}",
          flush=True)  # fmt: skip


def accuracy(case: Case) -> None:
    """netc against ngspice on the small instance: AC relative error, transient error over full scale."""
    import netc

    n = case.small
    output = _output(case, n)
    analysis = _analysis(case, n)
    text = case.build(n, [])
    if analysis[0] == "ac":
        from netc.solvers import sweep_frequencies

        sweep = analysis[1:]
        _, reference = ngspice.run_ac(text, [output], sweep)
        ours = netc.ac(netc.parse(text), sweep_frequencies(*sweep), outputs=[output])[1][output]
        size = np.abs(reference[output])
        shown = size >= 1e-12 * size.max()
        error = float(np.max(np.abs(ours - reference[output])[shown] / size[shown]))
        print(f"  {case.name:22s} {n:6d}  largest relative difference from ngspice {error:.1e}", flush=True)
        return
    from netc.solvers.transient import transient

    tstep, tstop = analysis[1:]
    probes = list(dict.fromkeys(_output(case, n, probe) for probe in case.probes))
    _, reference = ngspice.run_tran(text, probes, tstep, tstop, tmax=tstep / 1000)
    model = netc.compile(netc.parse(text), outputs=probes) if "Sallen" in case.name else None
    if model is None:
        from netc.compiler import build_descriptor

        model = build_descriptor(netc.parse(text), outputs=probes)
    _, ours = transient(model, tstep=tstep, tstop=tstop)
    errors = []
    for probe in probes:  # each output against its own full scale, max |v| over the run
        expected = reference[probe]
        full = np.abs(expected).max()
        errors.append(f"{probe} {np.abs(ours[probe][: expected.size] - expected).max() / full:.1e} (of {full:.1e})")
    print(f"  {case.name:22s} {n:6d}  largest difference from a tight ngspice run, of each output's full scale: "
          f"{', '.join(errors)}", flush=True)  # fmt: skip
    if case.exact is not None:
        against = _exact_errors(case, n, probes, ours, analysis, ngspice=reference)
        print(f"  {case.name:22s} {n:6d}  against the exact response: {against}", flush=True)


def _exact_errors(case: Case, n: int, probes: list[str], ours: dict, analysis: tuple, **others) -> str:
    """Each probe's largest difference from the line's exact response, of that response's full scale: netc's
    and, named in ``others``, other runs' (dicts over the same probes and grid)."""
    tstep, tstop = analysis[1:]
    nodes = [int(probe[3:-1]) for probe in probes]  # v(nK)

    def transfer(s):
        z0 = float(f"{(1e-6 / 1e-9) ** 0.5:.6g}")  # busy_line's defaults, as its cards write them
        return uniform_line.line_transfer(s, n, nodes, r=0.05, l=1e-6, c=1e-9, rs=z0, rload=z0)

    points = ours[probes[0]].size
    at_infinity = np.array([1.0 if k == 0 else 0.0 for k in nodes])  # n0's only path onward is an inductor
    exact = uniform_line.line_response(transfer, at_infinity, case.exact(), tstep, points, span=4 * tstop,
                                       top=2 * np.pi * 2e8)  # fmt: skip
    runs = {"netc": ours, **others}
    return "; ".join(
        f"{name} " + ", ".join(f"{p} {np.abs(run[p][:points] - exact[i][: run[p].size]).max() / np.abs(exact[i]).max():.1e}"
                               for i, p in enumerate(probes))
        for name, run in runs.items()
    )  # fmt: skip


def exact_accuracy(case: Case, n: int) -> None:
    """netc's transient of a busy line at size n against the line's exact response (``tests.support.uniform_line``)."""
    import netc
    from netc.compiler import build_descriptor
    from netc.solvers.transient import transient

    analysis = _analysis(case, n)
    probes = list(dict.fromkeys(_output(case, n, probe) for probe in case.probes))
    model = build_descriptor(netc.parse(case.build(n, [])), outputs=probes)
    before, start = os.getloadavg()[0], time.process_time()
    _, ours = transient(model, tstep=analysis[1], tstop=analysis[2])
    seconds = time.process_time() - start
    print(f"  {case.name:22s} {n:6d}  netc ({seconds:.1f} s CPU, load {before:.1f}) against the exact response, "
          f"of each output's full scale: {_exact_errors(case, n, probes, ours, analysis)}", flush=True)  # fmt: skip


def in_process(case: Case, n: int) -> None:
    """netc's AC solve of the compiled descriptor against its own per-frequency LU, in this process.

    Both solve the same descriptor at the same frequencies with
    ``netc.solvers.ac``; the reference with the projection sweep switched
    off, so that every frequency of a wide sparse system takes its own
    pivoting LU (SuperLU, on the threads ``ac`` uses). Narrow systems take the
    same path both times. Prints both times, their ratio and the largest
    relative difference (floored at 160 dB below the peak, as the sweep's
    tolerance is).
    """
    import netc
    from netc.compiler import build_descriptor
    from netc.solvers import sweep_frequencies

    solver = importlib.import_module("netc.solvers.ac")
    output = _output(case, n)
    desc = build_descriptor(netc.parse(case.build(n, [])), outputs=[output])
    freqs = sweep_frequencies(*case.analysis[1:])
    before = os.getloadavg()[0]
    start = time.perf_counter()
    ours = solver.ac(desc, freqs)[1][output]
    seconds = time.perf_counter() - start
    sweep_points = solver._SWEEP_POINTS
    solver._SWEEP_POINTS = sys.maxsize  # the sweep off: a LU per frequency
    try:
        start = time.perf_counter()
        reference = solver.ac(desc, freqs)[1][output]
        direct = time.perf_counter() - start
    finally:
        solver._SWEEP_POINTS = sweep_points
    size = np.abs(reference)
    scale = np.maximum(size, 1e-8 * size.max())
    error = float(np.max(np.abs(ours - reference) / scale))
    print(f"  {case.name:22s} {n:6d}  netc.solvers.ac {seconds:7.2f}s  LU per frequency {direct:7.2f}s  "
          f"ratio {direct / seconds:5.1f}x  largest relative difference {error:.1e}  load {before:.1f}-"
          f"{os.getloadavg()[0]:.1f}", flush=True)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="circuits about ten times smaller")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", default="", help="run only the cases whose name contains this (case-insensitive)")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds before a run is stopped")
    parser.add_argument("--no-accuracy", action="store_true", help="skip the accuracy checks")
    parser.add_argument(
        "--exact", action="store_true", help="only the busy lines' transients at full size against their exact response"
    )
    parser.add_argument(
        "--in-process", action="store_true", help="time only the AC solves, in process, against a LU per frequency"
    )
    args = parser.parse_args()
    chosen = [c for c in cases(args.quick) if args.only.lower() in c.name.lower()]
    if args.exact:
        print("Busy lines against their exact response (chain matrix, Fourier-series inverse Laplace)")
        for case in chosen:
            if case.exact is not None:
                exact_accuracy(case, case.quick if args.quick else case.size)
        return
    if args.in_process:
        print("AC solve in process (descriptor compiled; ratio = LU per frequency / netc)")
        for case in chosen:
            if case.analysis[0] == "ac":
                in_process(case, case.quick if args.quick else case.size)
        return
    print(f"{os.cpu_count()} CPUs; whole process, median of {args.repeat} [range]; ratio = ngspice / netc")
    if os.environ.get("PYTHONDONTWRITEBYTECODE"):  # an installed netc has its bytecode; a run here may not
        print("PYTHONDONTWRITEBYTECODE is set: without cached bytecode every netc run compiles its own modules")
    with tempfile.TemporaryDirectory(prefix="netc-shapes-") as folder:
        for case in chosen:
            speed(case, case.quick if args.quick else case.size, Path(folder), args)
    if args.no_accuracy or not ngspice.available():
        return
    print("Accuracy on smaller instances")
    for case in chosen:
        accuracy(case)


if __name__ == "__main__":
    main()
