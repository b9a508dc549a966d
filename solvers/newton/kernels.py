"""Newton's iteration as compiled loops, for the operating point and for a transient's time points alike.

A Newton iteration limits and evaluates every device group, stamps its
companion model into the linear part's matrix, solves and tests
convergence. Each of those is a compiled kernel; what made an iteration
slow was the Python around them, a microsecond per call and per array
passed. Here the device dispatch (`limit_and_evaluate`, `limit`,
`evaluate`: the device modules' own kernels, called from here) and the
control voltages (`controls_into`) are written once, for both analyses;
`dc_newton` is the operating point's whole iteration in one call
(`netc.solvers.newton.iteration`'s arithmetic, operation for operation,
so that both give the same iterates to the last bit), and
`netc.solvers.ntran.kernels` builds a time point's iteration on the same
pieces.

Every group is described by the same tuples, so that numba types the
groups of any circuit as one homogeneous tuple it can index in a loop:

``group``
    ``(kind, table, nodes, plus, minus, current_ends, control_ends,
    charge_ends, slots, meyer, von_row, zero_currents, tested, first_guess,
    off, current_targets, charge_targets)``: the kind's code (`DIODE`...), its parameter table, the (N, R)
    unknown of each node role, the control branches' ends as two vectors,
    the (2, B), (2, K), (2, Q) node roles at each branch's ends, the
    (N, R, R) Jacobian slots, which charge branches are Meyer's, the row of
    ``von`` in its vectors (-1 for none), two constant arrays ((N, B) zeros
    and (N,) False), ngspice's first guess of the (N, K) controls, which
    instances are OFF, and where the stamps of the currents' and the charges'
    derivatives go (`netc.compiler.nonlinear.kernels.targets`).
``work``
    ``(last_v, last_von)``: the controls and ``von`` of the last evaluation,
    which the limiting steps from.
``out``
    ``(v, limited, current, conductance, small_signal, charge, capacitance,
    vectors, at, q, cap)``: the last evaluation (at the limited controls
    ``v``), the controls ``at`` of the iterate, and (a transient's) the
    charges ``q`` and capacitances ``cap`` the iteration stamped.
"""

from __future__ import annotations

import numpy as np

from netc.compiler.devices import bjt, diode, jfet, mos1
from netc.compiler.devices.compiled import inlined, kernel
from netc.compiler.nonlinear.kernels import settled, small_step, stamp
from netc.solvers.newton.linear import SOLVED, dense_solve
from netc.solvers.newton.refactor import factor_solve

__all__ = ["DIODE", "BJT", "MOSFET", "JFET", "KINDS", "NOT_CONVERGED", "REFACTOR_FAILED", "CANDIDATE",
           "FIRST_MATRIX",
           "controls_into", "limit_and_evaluate", "dc_load", "dc_newton", "dc_imbalance"]  # fmt: skip

DIODE, BJT, MOSFET, JFET = 0, 1, 2, 3
#: element kind -> its code in a group tuple
KINDS = {"diode": DIODE, "bjt": BJT, "mosfet": MOSFET, "jfet": JFET}
#: outcomes besides `dense_solve`'s: the iterations ran out, a sparse refactorization failed,
#: an operating point's iterate passed ngspice's tests (its caller tests the balance),
#: a sparse system has no pivot order yet (its caller orders the first matrix, returned in place of the iterate)
NOT_CONVERGED, REFACTOR_FAILED, CANDIDATE, FIRST_MATRIX = -1, -2, -3, -4
#: `dc_newton`'s modes, ngspice's (`netc.solvers.newton.iteration`)
INITJCT, INITFIX, INITFLOAT = 0, 1, 2
#: ngspice's conductance that holds a ``.nodeset`` node in a row with branch currents
_HOLD = 1e10


@kernel
def control_voltages_into(at, x, nodes, plus, minus):
    """``at[n, k] = x[nodes[n, plus[k]]] - x[nodes[n, minus[k]]]``, ground (-1) at 0 V, in place."""
    for n in range(nodes.shape[0]):
        for k in range(plus.shape[0]):
            a, b = nodes[n, plus[k]], nodes[n, minus[k]]
            at[n, k] = (x[a] if a >= 0 else 0.0) - (x[b] if b >= 0 else 0.0)


@inlined
def controls_into(groups, outs, x):
    """Every group's ``at``: its controls at the unknowns ``x``."""
    for g in range(len(groups)):
        control_voltages_into(outs[g][8], x, groups[g][2], groups[g][3], groups[g][4])


@inlined
def _clear_bjt(out):
    """Zero a BJT evaluation's arrays: its kernel writes only the entries that can be non-zero."""
    out[2][:] = 0.0
    out[3][:] = 0.0
    out[4][:] = 0.0
    out[5][:] = 0.0
    out[6][:] = 0.0


@inlined
def limit_and_evaluate(group, work, out, gmin):
    """Limit the step from ``work``'s controls to ``out``'s ``at`` and evaluate the group there (its kind's kernel),
    for a transient's Newton iteration: a MOSFET's ``small_signal`` and ``.op`` vectors but ``von`` are not written."""
    kind, table = group[0], group[1]
    last_v, last_von = work
    v, limited, current, conductance, small_signal, charge, capacitance, vectors, at = out[:9]
    if kind == DIODE:
        diode._limit_and_evaluate(table, at[:, 0], last_v[:, 0], gmin, v[:, 0], limited, current[:, 0],
                                  conductance[:, 0, 0], charge[:, 0], capacitance[:, 0, 0])  # fmt: skip
    elif kind == BJT:
        v[:] = at
        _clear_bjt(out)
        bjt._limit_and_evaluate(table, v, last_v, gmin, limited, current, conductance, small_signal, charge,
                                capacitance, vectors)  # fmt: skip
    elif kind == MOSFET:
        mos1._limit_and_evaluate(table, at, last_v, last_von, gmin, v, limited, current, conductance, small_signal,
                                 charge, capacitance, vectors, False)  # fmt: skip
    else:
        jfet._limit_and_evaluate(at, last_v, table, gmin, v, limited, current, conductance, charge, capacitance,
                                 vectors)  # fmt: skip


@inlined
def limit(group, work, out):
    """``out``'s ``v`` and ``limited``: the step from ``work``'s controls to ``out``'s ``at``, limited."""
    kind, table = group[0], group[1]
    last_v, last_von = work
    v, limited, at = out[0], out[1], out[8]
    if kind == DIODE:
        diode._limit_all(table, at[:, 0], last_v[:, 0], v[:, 0], limited)
    elif kind == BJT:
        v[:] = at
        bjt._limit_all(table, v, last_v, limited)
    elif kind == MOSFET:
        mos1._limits(table, at, last_v, last_von, v, limited)
    else:
        jfet._limits(at, last_v, table, v, limited)


@inlined
def evaluate(group, out, gmin):
    """``out``'s evaluation at its controls ``v`` (its kind's kernel)."""
    kind, table = group[0], group[1]
    v, current, conductance, small_signal, charge, capacitance, vectors = out[0], *out[2:8]
    if kind == DIODE:
        diode._evaluate_all(table, v[:, 0], gmin, current[:, 0], conductance[:, 0, 0], charge[:, 0],
                            capacitance[:, 0, 0])  # fmt: skip
    elif kind == BJT:
        _clear_bjt(out)
        bjt._evaluate_all(table, v, gmin, current, conductance, small_signal, charge, capacitance, vectors)
    elif kind == MOSFET:
        mos1._evaluations(table, v, gmin, current, conductance, small_signal, charge, capacitance, vectors, True)
    else:
        jfet._evaluations(v, table, gmin, current, conductance, charge, capacitance, vectors)


@inlined
def dc_load(groups, works, outs, base_data, base_rhs, gmin, first, held, diagonal, diagonal_slots):
    """One operating-point Newton system (`netc.solvers.newton.iteration`'s ``_load``): ``(data, rhs, limited)``.

    Every group at ngspice's first guess (``first``) or limited from its
    ``work`` to its ``at`` (the OFF instances then at zero when ``held``),
    evaluated there, its companion model stamped into copies of
    ``base_data`` and ``base_rhs``; then ``diagonal`` on ``diagonal_slots``
    (GMIN stepping). Each ``work`` becomes the evaluation's controls and ``von``.
    """
    data, rhs = base_data.copy(), base_rhs.copy()
    limited = False
    for g in range(len(groups)):
        group, out, work = groups[g], outs[g], works[g]
        v, flags = out[0], out[1]
        if first:
            v[:] = group[13]
            flags[:] = False
        else:
            limit(group, work, out)
            if held:
                off = group[14]
                for n in range(off.shape[0]):
                    if off[n]:
                        v[n, :] = 0.0
                        flags[n] = False
        evaluate(group, out, gmin)
        stamp(data, rhs, group[15], group[2], out[3], out[2], v, group[5], 1.0, group[11])
        for n in range(flags.shape[0]):
            limited = limited or flags[n]
        work[0][:] = v
        if group[10] >= 0:
            work[1][:] = out[7][group[10]]
    if diagonal != 0.0:
        for s in diagonal_slots:
            data[s] += diagonal
    return data, rhs, limited


@kernel
def _hold_nodesets(data, rhs, nodeset_rows, nodeset_zeros, nodeset_diagonal, nodeset_holds, nodeset_values, factor):
    """ngspice's ``.nodeset`` rows: each row's voltage columns zeroed, its diagonal ``hold``, ``rhs = hold * value``."""
    for slot in nodeset_zeros:
        data[slot] = 0.0
    for r in range(nodeset_rows.shape[0]):
        data[nodeset_diagonal[r]] = nodeset_holds[r]
        rhs[nodeset_rows[r]] = nodeset_holds[r] * nodeset_values[r] * factor


@kernel
def dc_newton(groups, works, outs, base_data, base_rhs, lu, dense, scratch, places, x, gmin, diagonal,
              diagonal_slots, nodesets, factor, reltol, abstol, tolerance, mode, fresh, extra_pass, iterations,
              limit, exact, balance):  # fmt: skip
    """`netc.solvers.newton.iteration.iterate`'s iterations from ``x``, until converged or until one needs Python.

    ``mode`` is the first iteration's, ``fresh`` whether no device has been
    evaluated yet (its first guess then), ``extra_pass`` and ``iterations``
    the run's so far (it resumes after a `CANDIDATE`). ``nodesets`` is
    ``(rows, zeros, diagonal, holds, values)``, held in INITJCT and
    INITFIX. The solve is `netc.solvers.newton.refactor.factor_solve` in the
    fixed order ``lu``, and for a ``dense`` system without one (or where it
    cannot pivot) `netc.solvers.newton.linear.dense_solve`; a sparse system
    with an empty ``lu`` (no order yet) returns its first Newton matrix, the
    ``.nodeset`` holds in it, for its caller to order (so that no other
    kernel is loaded to build it). An iterate that passes ngspice's tests in
    INITFLOAT has its balance tested here (`dc_imbalance`, ``balance`` its
    ``(outs, pattern, linear, voltages, floor)``) unless the equations are
    the circuit's own (``exact``), whose test the caller makes.

    Returns ``(x, new, iterations, mode, extra_pass, outcome)``: the iterate
    and the one after it (the matrix's data with `FIRST_MATRIX`), and `SOLVED` when ``new`` is the answer,
    `CANDIDATE` when it passed ngspice's tests on the ``exact`` equations,
    `NOT_CONVERGED` past ``limit`` iterations, `REFACTOR_FAILED`, or the
    dense solve's outcome.
    """
    controls_into(groups, outs, x)
    new = x
    while True:
        first = mode == INITJCT or (fresh and iterations == 0)
        data, rhs, limited = dc_load(groups, works, outs, base_data, base_rhs, gmin, first, mode == INITFIX,
                                     diagonal, diagonal_slots)  # fmt: skip
        if nodesets[0].shape[0] and mode != INITFLOAT:
            _hold_nodesets(data, rhs, nodesets[0], nodesets[1], nodesets[2], nodesets[3], nodesets[4], factor)
        if not dense and lu[0].shape[0] == 0:
            return x, data, iterations, mode, extra_pass, FIRST_MATRIX
        iterations += 1
        solved = False
        if dense:
            if lu[0].shape[0]:  # the fixed order, where it beats dense elimination
                new, solved = factor_solve(lu, data, rhs)
            if not solved:
                new, outcome = dense_solve(scratch, places, data, rhs)
                if outcome != SOLVED:
                    return x, new, iterations, mode, extra_pass, outcome
        else:
            new, solved = factor_solve(lu, data, rhs)
            if not solved:
                return x, new, iterations, mode, extra_pass, REFACTOR_FAILED
        if iterations > limit:
            return x, new, iterations, mode, extra_pass, NOT_CONVERGED
        controls_into(groups, outs, new)
        converged = not limited and iterations != 1 and small_step(new, x, reltol, tolerance)
        for g in range(len(groups)):
            if not converged:
                break
            out = outs[g]
            skip = groups[g][14] if mode == INITFIX else groups[g][12]
            converged = settled(out[3], out[2], out[0], out[8], reltol, abstol, skip)
        if mode == INITFLOAT:
            if extra_pass:
                converged, extra_pass = False, False
            if converged and exact:
                return x, new, iterations, mode, extra_pass, CANDIDATE
            if converged:
                scratch_outs, pattern, linear, voltages, floor = balance
                ratio = dc_imbalance(groups, scratch_outs, base_data, base_rhs, gmin, diagonal, diagonal_slots, new,
                                     pattern, linear, voltages, reltol, floor)  # fmt: skip
                if ratio <= 1.0:
                    return x, new, iterations, mode, extra_pass, SOLVED
        elif mode == INITJCT:
            mode = INITFIX
        elif mode == INITFIX:
            if converged:
                mode = INITFLOAT
            extra_pass = nodesets[0].shape[0] > 0
        x = new


@kernel
def dc_imbalance(groups, outs, base_data, base_rhs, gmin, diagonal, diagonal_slots, x, pattern, linear, voltages,
                 relative, floor):  # fmt: skip
    """`netc.solvers.newton.balance.imbalance` at ``x``: the largest row imbalance in units of what is accepted.

    Every group evaluated at the exact controls of ``x`` (into ``outs``,
    scratch), F(x) assembled as `netc.compiler.nonlinear.NonlinearSystem.balance`
    assembles it (``base_rhs`` is the sources' b u, ``diagonal`` GMIN
    stepping's), and each row's imbalance divided by ``relative`` times the
    sum of the magnitudes of its terms plus ``floor``; infinite where any is
    not finite. ``pattern`` is the slots' ``(rows, cols)``, ``linear`` the
    linear part's ``(rows, cols, values)`` triplets.
    """
    controls_into(groups, outs, x)
    data, rhs = base_data.copy(), base_rhs.copy()
    size = x.shape[0]
    scale = np.zeros(size)
    rows, cols, values = linear
    for i in range(rows.shape[0]):
        scale[rows[i]] += abs(values[i] * x[cols[i]])
    for r in range(size):
        scale[r] += abs(base_rhs[r]) + (abs(diagonal * x[r]) if voltages[r] else 0.0)
    for g in range(len(groups)):
        group, out = groups[g], outs[g]
        nodes, ends, current = group[2], group[5], out[2]
        out[0][:] = out[8]
        evaluate(group, out, gmin)
        stamp(data, rhs, group[15], nodes, out[3], current, out[0], ends, 1.0, group[11])
        for n in range(nodes.shape[0]):
            for role in range(nodes.shape[1]):
                if nodes[n, role] < 0:
                    continue
                into = 0.0  # the current into the device at this role
                for b in range(ends.shape[1]):
                    if ends[0, b] == role:
                        into += current[n, b]
                    elif ends[1, b] == role:
                        into -= current[n, b]
                scale[nodes[n, role]] += abs(into)
    if diagonal != 0.0:
        for s in diagonal_slots:
            data[s] += diagonal
    residual = -rhs
    slot_rows, slot_cols = pattern
    for s in range(data.shape[0]):
        residual[slot_rows[s]] += data[s] * x[slot_cols[s]]
    worst = 0.0
    for r in range(size):
        ratio = abs(residual[r]) / (relative * scale[r] + floor[r])
        if not np.isfinite(ratio):
            return np.inf
        worst = max(worst, ratio)
    return worst
