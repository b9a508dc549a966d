"""The operating point as ngspice's ``CKTop`` finds it: plain Newton, then GMIN stepping, then source stepping.

Plain Newton runs first (ITL1 iterations). If it fails, GMIN stepping
(``gminsteps``: 1, ngspice's default, is Gillespie's dynamic stepping from a
diagonal conductance of 1e-3 S down to GMIN, the step adapted to how fast
each level converges, and where that fails ngspice 39's "true" stepping, the
same schedule on the devices' own GMIN; more is SPICE3's fixed decades) and then source
stepping (``srcsteps``: 1 is Gillespie's adaptive ramp of every independent
source from 0, starting at 0.1 % with its own GMIN steps at zero supply; more
is SPICE3's equal steps) take over, each run bounded by ITL2 iterations,
with ngspice's schedules. Every limit is an iteration count, so a failure
is reproducible and bounded in time.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from netc.compiler.nonlinear.system import NonlinearSystem

from .compiled import newton_iteration
from .iteration import INITFLOAT, INITJCT, Outcome, State
from .linear import LinearSolver

__all__ = ["Attempt", "Search", "search"]

#: one Newton run: ``run(state, mode=, limit=, factor=, diagonal=, gmin=)`` -> `Outcome` (`newton_iteration`)
Run = Callable[..., Outcome]
_GMIN_START = 1e-2  # ngspice's OldGmin: the dynamic stepping starts at 1e-2 / gminfactor
_GMIN_FACTOR = 10.0  # ngspice's CKTgminFactor
_FACTOR_FLOOR = 1.00005  # the gmin schedules give up when their factor is this close to 1


@dataclass
class Attempt:
    """One strategy tried: its name, whether it converged, how far it got, and its last run's outcome."""

    name: str
    converged: bool
    reached: str
    iterations: int
    last: Outcome | None = None


@dataclass
class Search:
    """What `search` found: the converged state (or the last one), and every strategy tried, in order."""

    state: State
    attempts: list[Attempt] = field(default_factory=list)

    @property
    def converged(self) -> bool:
        return bool(self.attempts) and self.attempts[-1].converged

    @property
    def iterations(self) -> int:
        return sum(a.iterations for a in self.attempts)


def search(system: NonlinearSystem, *, solver: LinearSolver, compiled: bool = True) -> Search:
    """Run ngspice's strategies in order until one converges (see the module docstring).

    Each run is `netc.solvers.newton.compiled.newton_iteration`'s: compiled
    where it can be (and ``compiled``), else the Python iteration.
    """
    options = system.options
    run = newton_iteration(system, solver, compiled=compiled)
    state = State.first(system)
    outcome = run(state, mode=INITJCT, limit=options.itl1)
    count = f"{outcome.iterations} iteration{'s' if outcome.iterations != 1 else ''}"
    found = Search(state, [Attempt("Newton", outcome.converged, count, outcome.iterations, outcome)])
    if outcome.converged:
        return found
    if options.gminsteps >= 1:
        method = _dynamic_gmin if options.gminsteps == 1 else _spice3_gmin
        attempt, state = method(system, state, outcome.mode, run)
        found.attempts.append(attempt)
        found.state = state
        if attempt.converged:
            return found
        if options.gminsteps == 1:
            attempt, state = _true_gmin(system, run)
            found.attempts.append(attempt)
            found.state = state
            if attempt.converged:
                return found
    if options.srcsteps >= 1:
        method = _gillespie_source if options.srcsteps == 1 else _spice3_source
        attempt, state = method(system, run)
        found.attempts.append(attempt)
        found.state = state
    return found


def _dynamic_gmin(system: NonlinearSystem, _: State, __: str, run: Run) -> tuple[Attempt, State]:
    """ngspice's ``dynamic_gmin``: a diagonal conductance from 1e-3 S to GMIN, faster where the levels converge fast."""
    return _gillespie_gmin(system, run, name="dynamic gmin stepping", junctions=False)


def _true_gmin(system: NonlinearSystem, run: Run) -> tuple[Attempt, State]:
    """ngspice's ``new_gmin`` ("true gmin stepping"): the same schedule on the devices' own GMIN.

    The conductance across every junction (and a BJT's or JFET's other
    GMIN terms) goes from 1e-3 S down to GMIN, with no conductance from the
    nodes to ground: each level is a circuit of the same devices made leakier,
    so the iterates follow the devices' own curves down to the answer.
    """
    return _gillespie_gmin(system, run, name="true gmin stepping", junctions=True)


def _gillespie_gmin(system: NonlinearSystem, run: Run, *, name: str, junctions: bool):
    """Gillespie's adaptive gmin schedule, on the node diagonal or (``junctions``) on the devices' GMIN.

    From 1e-2 / 10 down to GMIN: after a level converges in at most a quarter
    of ITL2 iterations the factor grows (up to 10), after more than three
    quarters it shrinks; a level that fails is retried from the last
    converged one with a factor's fourth root, until the factor is 1.00005.
    Then plain Newton at GMIN from where the levels got.
    """
    options = system.options
    state, mode = State.zero(system), INITJCT
    factor, old, target = _GMIN_FACTOR, _GMIN_START, max(options.gmin, 0.0)
    level = old / factor
    saved, iterations, success, last = state.copy(), 0, False, None
    while True:
        stepped = {"gmin": level} if junctions else {"diagonal": level}
        last = run(state, mode=mode, limit=options.itl2, **stepped)
        iterations += last.iterations
        mode = last.mode
        if last.converged:
            mode = INITFLOAT
            if level <= target:
                success = True
                break
            saved = state.copy()
            if last.iterations <= options.itl2 // 4:
                factor = min(factor * math.sqrt(factor), _GMIN_FACTOR)
            if last.iterations > 3 * options.itl2 // 4:
                factor = max(math.sqrt(factor), _FACTOR_FLOOR)
            old = level
            if level < factor * target:
                factor, level = level / target, target
            else:
                level /= factor
        elif factor < _FACTOR_FLOOR:
            break
        else:
            factor = math.sqrt(math.sqrt(factor))
            level = old / factor
            state = saved.copy()
    reached = f"gmin {level:.3g} S" if not success else f"gmin {target:.3g} S"
    final = run(state, mode=mode, limit=options.itl1)
    iterations += final.iterations
    return Attempt(name, final.converged, reached, iterations, final), state


def _spice3_gmin(system: NonlinearSystem, state: State, mode: str, run: Run) -> tuple[Attempt, State]:
    """SPICE3's gmin stepping: ``gminsteps`` decades down to GMIN, from where plain Newton stopped."""
    options = system.options
    diagonal = options.gmin * _GMIN_FACTOR**options.gminsteps
    mode, iterations, reached = INITJCT, 0, ""
    for _ in range(options.gminsteps + 1):
        last = run(state, mode=mode, limit=options.itl2, diagonal=diagonal)
        iterations += last.iterations
        if not last.converged:
            reached = f"gmin {diagonal:.3g} S"
            break
        diagonal /= _GMIN_FACTOR
        mode = INITFLOAT
    final = run(state, mode=mode, limit=options.itl1)
    iterations += final.iterations
    return Attempt("gmin stepping", final.converged, reached or f"gmin {options.gmin:.3g} S", iterations, final), state


def _gillespie_source(system: NonlinearSystem, run: Run) -> tuple[Attempt, State]:
    """ngspice's ``gillespie_src``: the sources ramped from 0 in steps that grow while they converge fast."""
    options = system.options
    state, mode = State.zero(system), INITJCT
    last = run(state, mode=mode, limit=options.itl2, factor=0.0)
    iterations, mode = last.iterations, last.mode
    if not last.converged:  # GMIN steps at zero supply: 1e10 GMIN down to GMIN
        diagonal = options.gmin * 1e10
        for _ in range(11):
            last = run(state, mode=mode, limit=options.itl2, factor=0.0, diagonal=diagonal)
            iterations += last.iterations
            mode = last.mode
            if not last.converged:
                break
            diagonal /= 10
            mode = INITFLOAT
    converged_at, step = 0.0, 0.001
    if last.converged:
        saved, factor = state.copy(), step
        while True:
            last = run(state, mode=mode, limit=options.itl2, factor=factor)
            iterations += last.iterations
            mode = INITFLOAT
            if last.converged:
                converged_at, saved = factor, state.copy()
                factor = converged_at + step
                if last.iterations <= options.itl2 // 4:
                    step *= 1.5
                if last.iterations > 3 * options.itl2 // 4:
                    step *= 0.5
            else:
                if factor - converged_at < 1e-8:
                    break
                step = min(step / 10, 0.01)
                factor, state = converged_at, saved.copy()
            factor = min(factor, 1.0)
            if not (step >= 1e-7 and converged_at < 1):
                break
    success = converged_at == 1
    reached = f"{100 * converged_at:.4g} % of the sources"
    return Attempt("source stepping", success, reached, iterations, last), state


def _spice3_source(system: NonlinearSystem, run: Run) -> tuple[Attempt, State]:
    """SPICE3's source stepping: ``srcsteps`` equal steps of every source from 0."""
    options = system.options
    state, mode, iterations, reached = State.zero(system), INITJCT, 0, 1.0
    last = None
    for k in range(options.srcsteps + 1):
        factor = k / options.srcsteps
        last = run(state, mode=mode, limit=options.itl2, factor=factor)
        iterations += last.iterations
        mode = INITFLOAT
        if not last.converged:
            reached = factor
            break
    converged = last is not None and last.converged
    done = 1.0 if converged else max(reached - 1 / options.srcsteps, 0.0)
    return Attempt("source stepping", converged, f"{100 * done:.4g} % of the sources", iterations, last), state
