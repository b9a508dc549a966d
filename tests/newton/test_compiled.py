"""The compiled operating-point iteration (`netc.solvers.newton.compiled`) against the Python one (`iterate`).

Both run ngspice's search on the same system; the compiled one must land on
the same operating point (1e-12 relative: a dense system's iterates are the
same to the last bit, a sparse one's factors differ by rounding), by the
same strategy, or fail with the same error. The circuits are random
networks of resistors, supplies and devices of every kind, plus ones made to
need GMIN stepping (``itl1=3``), SPICE3's stepping, source stepping, OFF
devices and ``.nodeset``.
"""

import numpy as np
import pytest

import netc
from netc.compiler.nonlinear import build_system
from netc.solvers.newton import imbalance, operating_point
from netc.solvers.newton.compiled import CompiledIteration, newton_iteration
from netc.solvers.newton.linear import LinearSolver

from ..nonlinear.decks import DECKS, FLIPFLOP, chain

MODELS = """
.model dd D(IS=1e-14 RS=2 N=1.05)
.model qn NPN(IS=1e-16 BF=120 VAF=60 RB=80 RC=10 RE=1 ISE=1e-14 NE=1.5)
.model qp PNP(IS=5e-17 BF=80 VAF=40 RB=100 RC=15 RE=2)
.model nm NMOS(LEVEL=1 VTO=0.7 KP=110u LAMBDA=0.04 GAMMA=0.45 PHI=0.7 RD=10 RS=10)
.model pm PMOS(LEVEL=1 VTO=-0.8 KP=40u LAMBDA=0.05 GAMMA=0.5 PHI=0.75)
.model jn NJF(VTO=-2 BETA=1.3m LAMBDA=0.02 RD=5 RS=5)
.model jp PJF(VTO=1.5 BETA=0.8m LAMBDA=0.01)
"""
STEPPING = ["", ".options itl1=3", ".options itl1=3 gminsteps=4", ".options itl1=3 gminsteps=0",
            ".options itl1=3 gminsteps=0 srcsteps=5"]  # fmt: skip
#: too few iterations for the dynamic stepping (true gmin stepping), or for every strategy (the error)
STARVED = [".options itl1=3 itl2=4", ".options itl1=2 itl2=5 srcsteps=0"]


def random_circuit(seed: int) -> str:
    """A connected network of 4 to 9 nodes: two supplies, a resistor tree and a ring, and 2 to 6 devices."""
    rng = np.random.default_rng(seed)
    nodes = int(rng.integers(4, 10))
    names = ["0"] + [f"n{k}" for k in range(1, nodes)]
    cards = [f"random circuit {seed}", f"V1 n1 0 {rng.uniform(1, 12):.3g}", f"V2 n2 0 {rng.uniform(-8, 8):.3g}"]
    for k in range(3, nodes):  # every node joined to an earlier one, and a resistor around each
        cards.append(f"RT{k} n{k} {names[int(rng.integers(0, k))]} {10 ** rng.uniform(2, 5):.3g}")
        other = names[(k + int(rng.integers(1, nodes))) % nodes]  # any node but n{k}
        cards.append(f"RL{k} n{k} {other} {10 ** rng.uniform(2, 5):.3g}")
    for k in range(int(rng.integers(2, 7))):
        pick = lambda: names[int(rng.integers(0, nodes))]  # noqa: E731
        kind = rng.choice(["D", "Q", "M", "J"])
        if kind == "D":
            cards.append(f"D{k} {pick()} {pick()} dd")
        elif kind == "Q":
            cards.append(f"Q{k} {pick()} {pick()} {pick()} {rng.choice(['qn', 'qp'])}")
        elif kind == "M":
            model = rng.choice(["nm", "pm"])
            cards.append(f"M{k} {pick()} {pick()} {pick()} {'0' if model == 'nm' else 'n1'} {model} w=10u l=1u")
        else:
            cards.append(f"J{k} {pick()} {pick()} {pick()} {rng.choice(['jn', 'jp'])}")
    return "\n".join(cards) + MODELS


def both(text: str):
    """The operating point by the Python and the compiled iteration: each a `BiasPoint` or the error's text."""
    system = build_system(netc.parse(text))
    found = []
    for compiled in (False, True):
        try:
            found.append(operating_point(system, compiled=compiled))
        except netc.CircuitError as error:
            found.append(str(error))
    return system, found


def assert_same(text: str) -> None:
    system, (python, compiled) = both(text)
    if isinstance(python, str):
        assert compiled == python
        return
    assert not isinstance(compiled, str), compiled
    assert compiled.strategy == python.strategy
    for name in system.unknowns:
        assert compiled[name] == pytest.approx(python[name], rel=1e-12, abs=1e-15), name


@pytest.mark.parametrize("options", STEPPING + STARVED)
@pytest.mark.parametrize("seed", range(12))
def test_random_device_circuits_have_the_same_operating_point(seed, options):
    assert_same(random_circuit(seed) + options + "\n")


def test_the_random_circuits_take_every_strategy_and_fail_too():
    found = set()
    for seed in range(4):
        for options in STEPPING + STARVED:
            _, (python, _) = both(random_circuit(seed) + options + "\n")
            found.add("error" if isinstance(python, str) else python.strategy)
    assert found == {"Newton", "dynamic gmin stepping", "true gmin stepping", "gmin stepping", "source stepping",
                     "error"}  # fmt: skip


@pytest.mark.parametrize("options", STEPPING)
@pytest.mark.parametrize("name", [n for n in DECKS if "behaviour" not in n and "poly" not in n])
def test_the_differential_decks_have_the_same_operating_point(name, options):
    assert_same(f"{name}\n{DECKS[name]}\n{options}\n")


def test_a_dense_system_takes_the_same_iterations():
    text = f"npn common emitter\n{DECKS['npn common emitter']}\n.options itl1=3 gminsteps=0\n"
    system = build_system(netc.parse(text))
    python, compiled = (operating_point(system, compiled=flag) for flag in (False, True))
    assert system.pattern.dense and python.strategy == "source stepping"
    assert compiled.iterations == python.iterations
    assert [compiled[n] for n in system.unknowns] == [python[n] for n in system.unknowns]


@pytest.mark.parametrize("extra", ["", ".nodeset v(c1)=5", ".nodeset v(c2)=5 v(b1)=0.7"])
@pytest.mark.parametrize("off", ["", "off"])
def test_off_devices_and_nodesets_are_held_alike(off, extra):
    assert_same(FLIPFLOP.format(off1=off, off2="") + extra + "\n")


def test_a_sparse_system_lands_on_the_same_point():
    system, (python, compiled) = both(chain(40))
    assert not system.pattern.dense
    assert compiled.strategy == python.strategy
    for name in system.unknowns:
        assert compiled[name] == pytest.approx(python[name], rel=1e-12, abs=1e-15), name


def test_a_circuit_that_does_not_converge_fails_alike():
    text = "latch\nVDD vdd 0 3.3\nM1 q qb 0 0 nm w=2u l=1u\nM2 q qb vdd vdd pm w=6u l=1u\nM3 qb q 0 0 nm w=2u l=1u\n"
    text += "M4 qb q vdd vdd pm w=6u l=1u\n.options itl1=2 itl2=2 gminsteps=0 srcsteps=0\n" + MODELS
    _, (python, compiled) = both(text)
    assert isinstance(python, str) and "did not converge" in python and "M" in python
    assert compiled == python


def test_the_compiled_iteration_runs_where_there_is_no_behavioural_source():
    plain = build_system(netc.parse(f"d\n{DECKS['npn common emitter']}\n"))
    behavioural = build_system(netc.parse(f"b\n{DECKS['behavioural sources']}\n"))
    assert isinstance(newton_iteration(plain, LinearSolver(plain.pattern)), CompiledIteration)
    assert not isinstance(newton_iteration(behavioural, LinearSolver(behavioural.pattern)), CompiledIteration)
    assert not isinstance(newton_iteration(plain, LinearSolver(plain.pattern), compiled=False), CompiledIteration)


@pytest.mark.parametrize("seed", range(6))
def test_a_homotopy_levels_balance_is_measured_alike(seed):
    system = build_system(netc.parse(random_circuit(seed)))
    compiled = CompiledIteration(system, LinearSolver(system.pattern))
    x = operating_point(system).unknowns
    rng = np.random.default_rng(seed)
    for factor, diagonal, gmin in [(1.0, 0.0, None), (0.3, 0.0, None), (1.0, 1e-4, None), (1.0, 0.0, 1e-5)]:
        near = x * (1 + 1e-3 * rng.standard_normal(x.size))
        python, _ = imbalance(system, near, relative=system.options.reltol, factor=factor, diagonal=diagonal,
                              gmin=gmin)  # fmt: skip
        ours = compiled.imbalance(near, factor=factor, diagonal=diagonal, gmin=gmin)
        assert ours == pytest.approx(python, rel=1e-12)
