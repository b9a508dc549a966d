"""How long the netlist front end takes on big flat netlists (prints figures, asserts nothing).

    python bench/bench_parse.py                 # 10^5 and 10^6 elements
    python bench/bench_parse.py --sizes 100000  # just one size

For each size an RC ladder (one source, then R and C cards alternating, an
``.ac`` and a ``.tran`` line) is written to a temporary folder and read in a
fresh process, the way a user meets it:
``python -c "import netc; netc.load(PATH)"`` and ``netc check PATH``. Wall
time, the child's CPU time and its peak resident memory are printed (medians
of the repeats), with the machine's load average, since other work on the
machine inflates wall time. A big deck's plain cards stay columns until the
circuit's elements are read (`netc.netlist.element_store`), so ``netc.load``
is also timed with ``circuit.elements`` read after it: the read plus the
making of every element object, what a compile pays first.

With ``--per-card`` the same reading is timed again with the block reading
of `netc.netlist.bulk` turned off (every card through the per-card path), in
the same run, so that the two compare under the same load.

Then, in this process, the cost per card of the two ways a card is read:
`netc.netlist.fastpath` (plain cards) and the lark grammar with its Transformer
(every other card); the grammar's cost per card is what would make a
flat netlist of plain cards slow without the fast path.

Why a fast path: measured while designing the front end on this machine,
lark (LALR, contextual lexer) takes about 85 us per card parsed one card at
a time and about 100 us per card (69 us without positions) when the whole
file is one parse with a file-level rule: either way a 10^5-card netlist
costs 8 to 10 s in lark alone. Per-card parsing was kept (errors stay
per card, several per run) and plain cards skip lark.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_ladder(path: str, elements: int) -> None:
    """An RC ladder of ``elements`` elements: V1, then R and C cards alternating."""
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(f"RC ladder of {elements} elements\nV1 n0 0 DC 0 AC 1\n")
        for k in range((elements - 1) // 2):
            handle.write(f"R{k} n{k} n{k + 1} 1k\nC{k} n{k + 1} 0 1n\n")
        if (elements - 1) % 2:
            handle.write("Rend n0 0 1meg\n")
        handle.write(".ac dec 10 1 1meg\n.tran 1u 1m\n.end\n")


def timed_process(command: list[str], repeats: int) -> tuple[float, float, float]:
    """Median wall time, median CPU time (user + system) [s] and median peak RSS [MiB] of ``command`` over ``repeats`` runs."""
    walls, cpus, peaks = [], [], []
    env = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    for _ in range(repeats):
        start = time.perf_counter()
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, cwd=ROOT, env=env)
        _, status, usage = os.wait4(child.pid, 0)  # this child's own resource use
        walls.append(time.perf_counter() - start)
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode:
            raise subprocess.CalledProcessError(child.returncode, command)
        cpus.append(usage.ru_utime + usage.ru_stime)
        peaks.append(usage.ru_maxrss / 1024)  # KiB on Linux
    return statistics.median(walls), statistics.median(cpus), statistics.median(peaks)


def per_card_costs(count: int = 2000) -> tuple[float, float]:
    """Microseconds per card through the fast path and through the grammar and Transformer."""
    sys.path.insert(0, ROOT)
    from netc.netlist.fastpath import fast_elements
    from netc.netlist.preprocess import Card
    from netc.netlist.syntax import grammar, parse_card

    grammar()  # built (or loaded from lark's cache) before timing
    cards = [Card(f"R{k} n{k} n{k + 1} 1k", "bench.cir", k + 2, 1) for k in range(count)]
    start = time.process_time()
    fast_elements(cards)
    fast = (time.process_time() - start) / count * 1e6
    diagnostics: list = []
    start = time.process_time()
    for card in cards:
        parse_card(card, diagnostics)
    slow = (time.process_time() - start) / count * 1e6
    return fast, slow


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100_000, 1_000_000])
    parser.add_argument("--repeats", type=int, default=3, help="runs per measurement")
    parser.add_argument("--per-card", action="store_true", help="also time netc.load with the block reading off")
    args = parser.parse_args()
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}")
    with tempfile.TemporaryDirectory() as folder:
        for size in args.sizes:
            path = os.path.join(folder, f"ladder_{size}.cir")
            write_ladder(path, size)
            load = timed_process([sys.executable, "-c", f"import netc; netc.load({path!r})"], args.repeats)
            made = timed_process([sys.executable, "-c", f"import netc; netc.load({path!r}).elements"], args.repeats)
            check = timed_process([sys.executable, "-m", "netc", "check", path], args.repeats)
            megabytes = os.path.getsize(path) / 2**20
            if args.per_card:
                off = "import netc, netc.netlist.bulk as bulk; bulk.MIN_LINES = 2**62; "
                cards = timed_process([sys.executable, "-c", f"{off}netc.load({path!r})"], args.repeats)
                print(f"{size:>9} elements, per-card path: netc.load {cards[0]:6.2f} s wall, {cards[1]:6.2f} s CPU, "
                      f"peak {cards[2]:5.0f} MiB", flush=True)  # fmt: skip
            print(f"{size:>9} elements ({megabytes:.1f} MB): netc.load {load[0]:6.2f} s wall, {load[1]:6.2f} s CPU, "
                  f"peak {load[2]:5.0f} MiB;  netc check {check[0]:6.2f} s wall, {check[1]:6.2f} s CPU, "
                  f"peak {check[2]:5.0f} MiB", flush=True)  # fmt: skip
            print(f"{'':>9} then circuit.elements read: {made[0]:6.2f} s wall, {made[1]:6.2f} s CPU, peak {made[2]:5.0f} MiB",
                  flush=True)  # fmt: skip
    fast, slow = per_card_costs()
    print(f"per card: fast path {fast:.1f} us, grammar + Transformer {slow:.1f} us (x{slow / fast:.0f});"
          f" 10^5 cards through the grammar alone would take {slow * 1e5 / 1e6:.1f} s")  # fmt: skip
    print(f"load average now {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
