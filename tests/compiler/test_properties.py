"""Properties of compiled models of generated circuits, against direct solves of the MNA equations.

For every circuit of :func:`tests.support.circuits.circuits` the compiled
(A, B, C, D) must reproduce the circuit: C (sI - A)^-1 B + D equals, at random
complex s, both the solve of netc's own descriptor, (C + sF)(sE - A)^-1 B + D,
and the solve of the independent dense MNA of :mod:`tests.support.dense_mna`.
The order must be Bryant's topological formula (``expected_order``), the
eigenvalues of A the circuit's natural frequencies, the states capacitor
voltages and inductor currents in netlist order chosen by the normal tree
(the first element of a loop or cutset stays a state), the transfer functions
must equal the same MNA solves, be invariant under a reordering of the
netlist, and have their poles among the eigenvalues of A; the dense and the
sparse reductions must give the same model wherever both apply.

"Equal to 1e-9 relative to the scale of the response" is made precise by
:func:`response_scale`: an output y_i is compared with the size of the terms
that make it up in the MNA solve, |C_i + s F_i| |M^-1| (|M| |x| + |b|) + |D_ij|
with M = sE - A (the componentwise, Skeel, magnitude: what a 1e-9 relative
perturbation of every MNA entry could change), and never with less than 1e-2
of the largest response of its own kind (voltages, currents), so that an
output that is exactly zero by structure is judged on the circuit's scale.

Random s: |s| log-uniform between the slowest and the fastest natural
frequency, arg s uniform in (-75, 75) degrees (the open right half-plane,
away from the poles of the stable generated circuits).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from types import SimpleNamespace

import mpmath
import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

import netc
from netc.compiler import compile_model
from netc.compiler.compile import reduce_circuit
from tests.support import dense_mna
from tests.support._builder import Part, UnionFind
from tests.support.circuits import DEGENERATE, circuits

RTOL = 1e-9
KINDS_RLC_SOURCES = ("R", "C", "L", "V", "I")
#: loops and cutsets without a current source in series with an inductor
NO_SOURCE_CUTSET = ("cap_loop", "cap_across_source", "series_inductors")

#: hypothesis phases for tests expected to fail (BUGS.md): no shrinking, which only costs time there
NO_SHRINK = (Phase.explicit, Phase.reuse, Phase.generate)

#: random evaluation points: (position of |s| in the pole range, arg s [rad])
POINTS = st.lists(st.tuples(st.floats(0.0, 1.0), st.floats(-1.3, 1.3)), min_size=3, max_size=3)


# ============================================================================ reference machinery
# (also used by the other modules of tests/compiler)


def dense(matrix) -> np.ndarray:
    return matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix)


def model_response(A, B, C, D, s: complex, derivatives: Sequence = ()) -> np.ndarray:
    """C (sI - A)^-1 B + D + sum_k D_k s^k, (p, m), for dense or sparse matrices."""
    n = A.shape[0]
    value = dense(D).astype(complex)
    for k, Dk in enumerate(derivatives, start=1):
        value = value + dense(Dk) * s**k
    if n == 0:
        return value
    if sp.issparse(A):
        X = spla.spsolve(sp.csc_array(s * sp.eye_array(n) - A, dtype=complex), dense(B).astype(complex))
        X = X.reshape(n, -1)
    else:  # scaled first: the entries of sI - A span many decades, and a plain solve loses digits to that
        X = _refined_solve(s * np.eye(n) - A, dense(B).astype(complex))
    return value + dense(C) @ X


def _refined_solve(M: np.ndarray, B: np.ndarray, *, steps: int = 2) -> np.ndarray:
    """M^-1 B by an equilibrated solve refined with residuals in extended precision: the model's own
    response, which a solve in doubles can miss by far more than the model's rounding where the
    response cancels (a large B of a shifted model)."""
    X = _equilibrated_solve(M, B)
    wide = np.clongdouble
    for _ in range(steps):
        residual = np.asarray(B, dtype=wide) - np.asarray(M, dtype=wide) @ np.asarray(X, dtype=wide)
        X = X + _equilibrated_solve(M, residual.astype(complex))
    return X


def state_space_response(model, s: complex) -> np.ndarray:
    """The compiled model's C (sI - A)^-1 B + D."""
    return model_response(model.A, model.B, model.C, model.D, s)


def descriptor_response(descriptor, s: complex, *, refined: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(C + sF)(sE - A)^-1 B + D of netc's descriptor, and the componentwise scale of each entry (p, m).

    ``refined`` solves by ``_refined_solve``: sE - A of a circuit mixing 6 nH and 0.6 H at s = 1e13
    has a condition number of 6e19 as it stands but 1e4 once equilibrated, and the plain solve then
    misses a response by 2e-4 of itself. The plain solve is the default because it keeps an exact
    zero exact, where the refined one leaves rounding (1e-34 behind an ideal op-amp), which a check
    of that output against its own scale alone would count as an error."""
    E, A, B, C, F, D = (dense(getattr(descriptor, k)) for k in "EABCFD")
    M = s * E - A
    X = _refined_solve(M.astype(complex), B.astype(complex)) if refined else la.solve(M, B.astype(complex))
    Y = (C + s * F) @ X + D
    size = np.abs(la.inv(M)) @ (np.abs(M) @ np.abs(X) + np.abs(B))
    return Y, np.abs(C + s * F) @ size + np.abs(D)


def test_the_refined_descriptor_reference_is_exact_where_sE_minus_A_needs_equilibrating():
    """L1 = 6 nH beside L2 = 0.6 H at s = 8.855e12 (random profile, seed 4087314467): v(2) in closed
    form beside it; unequilibrated, sE - A has a condition number near 1e20."""
    text = "t\nI1 0 1 DC 0 AC 1\nL1 1 2 6.18e-9\nR3 2 0 1.43\nL2 1 0 0.582\nR1 1 0 114000\n.end\n"
    descriptor = netc.descriptor(netc.parse(text), outputs=["v(2)"])
    s = 8.855e12
    z = 1 / (1 / (s * 6.18e-9 + 1.43) + 1 / (s * 0.582) + 1 / 114000)
    expected = z * 1.43 / (s * 6.18e-9 + 1.43)
    got, _ = descriptor_response(descriptor, s, refined=True)
    assert abs(got[0, 0] - expected) <= 1e-13 * abs(expected), (got[0, 0], expected)


def mna_response(parts, s: complex, signals: Sequence[str]) -> np.ndarray:
    """The independent dense MNA's response of ``signals`` to the AC input at complex s."""
    # dense_mna evaluates at s = 2 pi j f; a complex "frequency" reaches any s
    values = dense_mna.ac_response(parts, np.array([s / (2j * np.pi)]), signals)
    return np.array([values[signal][0] for signal in signals])


def response_scale(
    reference: np.ndarray, magnitude: np.ndarray, signals: Sequence[str], *, floor: float = 1e-2
) -> np.ndarray:
    """The scale each output is judged on (see the module docstring)."""
    size = np.maximum(np.abs(reference), magnitude)
    is_voltage = np.array([signal.lower().startswith("v") for signal in signals])
    scale = size.copy()
    for mask in (is_voltage, ~is_voltage):
        if mask.any():
            scale[mask] = np.maximum(size[mask], floor * size[mask].max())
    return np.maximum(scale, 1e-300)


def unit_response(descriptor, s: complex) -> np.ndarray:
    """(p, m): the largest response of each output to a unit-size input injected into any MNA row,
    |C + sF| |M^-1| maxed over the rows, times the size of the input's column of B."""
    E, A, B, C, F = (dense(getattr(descriptor, k)) for k in "EABCF")
    reach = (np.abs(C + s * F) @ np.abs(la.inv(s * E - A))).max(axis=1)
    return reach[:, None] * np.abs(B).max(axis=0, initial=0)[None, :]


def column_scales(reference, magnitude, outputs, inputs, unit=None) -> np.ndarray:
    """response_scale for every input column. A column that is zero by structure (a source that
    reaches no output) is judged on the scale of the other sources of its kind (V or I) and, when
    ``unit`` (:func:`unit_response`) is given, on 1e-6 of what a unit injection anywhere would give."""
    scales = np.column_stack([response_scale(reference[:, j], magnitude[:, j], outputs) for j in range(len(inputs))])
    size = [np.maximum(np.abs(reference[:, k]), magnitude[:, k]).max(initial=0) for k in range(len(inputs))]
    for j, source in enumerate(inputs):
        same = [size[k] for k, other in enumerate(inputs) if other[0].upper() == source[0].upper()]
        scales[:, j] = np.maximum(scales[:, j], 1e-2 * max(same))
        if unit is not None:
            scales[:, j] = np.maximum(scales[:, j], 1e-6 * unit[:, j].max(initial=0))
    return scales


def assert_responses_close(got, reference, scale, signals, *, rtol: float = RTOL, what: str = "") -> None:
    got, reference = np.asarray(got), np.asarray(reference)
    error = np.abs(got - reference) / scale
    bad = np.flatnonzero(~(error <= rtol))
    if bad.size:
        lines = [
            f"{signals[i]}: got {got[i]:.10g}, expected {reference[i]:.10g} (error {error[i]:.2e} of scale {scale[i]:.3g})"
            for i in bad[:6]
        ]
        raise AssertionError(
            f"{what}: {bad.size} of {len(signals)} outputs differ by more than {rtol:g}:\n  " + "\n  ".join(lines)
        )


def natural_frequencies(circuit) -> np.ndarray:
    """The generated circuit's natural frequencies without the numerically infinite ones that the dense
    MNA's QZ keeps for perfect coupling (|p| ~ 1e19; no circuit here has a pole above 1e14 rad/s)."""
    return circuit.poles[np.abs(circuit.poles) < 1e14]


def sample_points(poles: np.ndarray, draws) -> list[complex]:
    """Random s for the module's rule, from hypothesis draws (t, phase)."""
    poles = poles[(np.abs(poles) > 0) & (np.abs(poles) < 1e14)]
    magnitudes = np.abs(poles) if poles.size else np.array([1e3])
    low, high = np.log(magnitudes.min()), np.log(magnitudes.max())
    return [complex(np.exp(low + t * (high - low)) * np.exp(1j * phase)) for t, phase in draws]


def check_against_mna(model, circuit, points, signals, *, rtol: float = RTOL, derivatives: Sequence = ()) -> None:
    """The model's response to the circuit's AC input equals the descriptor's and the dense MNA's."""
    j = model.inputs.index(circuit.input)
    for s in points:
        got = model_response(model.A, model.B, model.C, model.D, s, derivatives)[:, j]
        from_descriptor, magnitude = descriptor_response(model.descriptor, s)
        from_descriptor, magnitude = from_descriptor[:, j], magnitude[:, j]
        independent = mna_response(circuit.parts, s, signals)
        scale = response_scale(independent, magnitude, signals)
        assert_responses_close(
            from_descriptor, independent, scale, signals, rtol=rtol, what=f"descriptor vs dense MNA at s={s:.4g}"
        )
        assert_responses_close(got, independent, scale, signals, rtol=rtol, what=f"model vs dense MNA at s={s:.4g}")


def permuted_netlist(text: str, seed: int) -> str:
    """The same circuit with its element cards in another order (title first, .end last)."""
    lines = [line for line in text.splitlines() if line.strip()]
    title, body = lines[0], [line for line in lines[1:] if line.strip().lower() != ".end"]
    order = np.random.default_rng(seed).permutation(len(body))
    return "\n".join([title, *(body[i] for i in order), ".end", ""])


def normal_tree_states(parts) -> list[str]:
    """The states DESIGN.md prescribes, by an independent greedy normal tree.

    Capacitors in netlist order are states unless they close a loop with the
    voltage-type branches (V, E, H) and the capacitors kept before them.
    Inductors: every branch but L and the current-type ones (I, F, G) is
    contracted; going through the inductors from the last to the first, one
    that joins two parts belongs to the tree (it is eliminated), so that the
    first inductors of a cutset stay states (the lexicographically first co-tree).
    """
    branches = [p for p in parts if p.kind != "K"]
    voltage = UnionFind()
    for p in branches:
        if p.kind in "VEH":
            voltage.union(*p.nodes)
    kept = set()
    for p in branches:
        if p.kind == "C" and voltage.union(*p.nodes):
            kept.add(p.name)
    merged = UnionFind()
    for p in branches:
        if p.kind not in "LIFG":
            merged.union(*p.nodes)
    for p in reversed(branches):
        if p.kind == "L" and not merged.union(*p.nodes):
            kept.add(p.name)
    return [("v_" if p.kind == "C" else "i_") + p.name for p in branches if p.name in kept]


def _equilibrated_solve(M: np.ndarray, B: np.ndarray) -> np.ndarray:
    """M^-1 B after power-of-two row and column scaling (M mixes s C and G over many decades)."""
    rows = np.exp2(-np.round(np.log2(np.maximum(np.abs(M).max(axis=1), 1e-300))))
    Ms = M * rows[:, None]
    cols = np.exp2(-np.round(np.log2(np.maximum(np.abs(Ms).max(axis=0), 1e-300))))
    return cols[:, None] * la.solve(Ms * cols[None, :], B * rows[:, None])


def _response_in_40_digits(E, A, B, C, F, D, s: complex) -> np.ndarray:
    """|(C + s F)(s E - A)^-1 B + D| solved in 40-digit arithmetic: far above the poles a solve in doubles
    loses the digits of a response that falls like 1/s (BUGS.md #15: i(C5) of a capacitor loop read as
    growing, at 1e-9 of the inputs' scale)."""
    with mpmath.workdps(40):
        M, output = mpmath.matrix((s * E - A).tolist()), mpmath.matrix((C + s * F).tolist())
        columns = []
        for j in range(B.shape[1]):
            Y = output * mpmath.lu_solve(M, mpmath.matrix(B[:, j].tolist()))
            columns.append([float(abs(Y[i] + D[i, j])) for i in range(C.shape[0])])
        return np.array(columns).T.reshape(C.shape[0], B.shape[1])


def growth(descriptor, poles) -> tuple[set[str], set[str]]:
    """(improper, unclear) outputs: a response to some input that grows like s from 100 to 1000 times
    the fastest natural frequency needs that input's derivative; one that neither grows nor stays
    bounded clearly is left undecided."""
    E, A, B, C, F, D = (dense(getattr(descriptor, k)) for k in "EABCFD")
    top = (np.abs(poles).max() if poles.size else 1e3) * 1e2 * np.exp(0.7j)
    size = [_response_in_40_digits(E, A, B, C, F, D, s) for s in (top, 10 * top)]
    ratio = size[1] / np.maximum(size[0], 1e-300)
    relevant = size[1] > 1e-12 * size[1].max(axis=0, initial=0)[None, :]
    improper = relevant & (ratio > 8)
    unclear = relevant & (ratio > 1.5) & (ratio <= 8)
    names = descriptor.outputs
    return {names[i] for i in np.flatnonzero(improper.any(axis=1))}, {
        names[i] for i in np.flatnonzero(unclear.any(axis=1))
    }


# ============================================================================ the model reproduces the circuit


@given(circuit=circuits(max_nodes=4), draws=POINTS)
def test_model_response_equals_the_mna_solve(circuit, draws):
    model = netc.compile(netc.parse(circuit.text), outputs=circuit.signals)
    check_against_mna(model, circuit, sample_points(circuit.poles, draws), circuit.signals)


#: generated loops and cutsets: without and with a current source in series with an inductor
STRUCTURES = [
    pytest.param(NO_SOURCE_CUTSET, id="loops-and-cutsets"),
    pytest.param(DEGENERATE, id="with-I-in-series-with-L"),
]


@pytest.mark.parametrize("structures", STRUCTURES)
@settings(phases=NO_SHRINK)
@given(data=st.data(), draws=POINTS)
def test_model_with_loops_and_cutsets_equals_the_mna_solve_including_derivative_terms(structures, data, draws):
    """Capacitor loops, capacitors across sources, series inductors, stars and I in series with L:
    reduce_circuit's C (sI - A)^-1 B + D0 + s D1 must be the circuit's (improper) response."""
    circuit = data.draw(circuits(min_nodes=2, max_nodes=3, kinds=KINDS_RLC_SOURCES, degenerate=structures))
    reduced = reduce_circuit(netc.parse(circuit.text), circuit.signals)
    model = reduced.shifted
    view = SimpleNamespace(
        A=model.A, B=model.B, C=model.C, D=model.D[0], inputs=reduced.descriptor.inputs, descriptor=reduced.descriptor
    )
    check_against_mna(view, circuit, sample_points(circuit.poles, draws), circuit.signals, derivatives=model.D[1:])


@given(circuit=circuits(min_nodes=2, max_nodes=3, kinds=KINDS_RLC_SOURCES, degenerate=DEGENERATE), draws=POINTS)
def test_compile_gives_every_proper_output_and_refuses_the_improper_ones_by_name(circuit, draws):
    """The outputs whose MNA response grows like s far above the poles (an input derivative) are
    refused, each by name; every other output is given, and reproduces the circuit."""
    ckt = netc.parse(circuit.text)
    improper, unclear = growth(netc.descriptor(ckt, outputs=circuit.signals), circuit.poles)
    proper = [s for s in circuit.signals if s not in improper | unclear]
    model = netc.compile(ckt, outputs=proper)
    check_against_mna(model, circuit, sample_points(circuit.poles, draws), proper)
    for signal in sorted(improper)[:3]:
        with pytest.raises(netc.NetcError, match=re.escape(signal)):
            netc.compile(ckt, outputs=[signal])


@given(circuit=circuits(max_nodes=4, extreme=True), draws=POINTS)
def test_model_with_pf_and_megaohm_values_equals_the_mna_solve(circuit, draws):
    model = netc.compile(netc.parse(circuit.text), outputs=[f"v({n})" for n in circuit.nodes])
    check_against_mna(model, circuit, sample_points(circuit.poles, draws), [f"v({n})" for n in circuit.nodes])


# ============================================================================ order and states


@pytest.mark.parametrize("structures", STRUCTURES)
@settings(phases=NO_SHRINK)
@given(data=st.data())
def test_order_is_the_topological_formula(structures, data):
    circuit = data.draw(circuits(min_nodes=2, max_nodes=5, degenerate=structures))
    reduced = reduce_circuit(netc.parse(circuit.text), [])
    assert len(reduced.states) == circuit.expected_order


def test_a_singular_pencil_is_no_random_circuit_and_netc_refuses_it():
    """H1 = 1.6 kOhm * i(V1) behind R2 = 1.6 kOhm, across V1 itself: KCL at node 1 reads
    i(V1) + (v1 - 1600 i(V1)) / 1600 + ... = 0, so i(V1) drops out and det(G + sC) = 0 for
    every s. The generator must not offer it as well posed (its QZ "poles" are arbitrary),
    and netc must refuse it, as it does, by saying the solution is not unique."""
    parts = [
        Part("V1", "V", ("1", "0"), 0.0, (), 1.0),
        Part("R1", "R", ("1", "0"), 100.0),
        Part("C1", "C", ("1", "2"), 1e-9),
        Part("R3", "R", ("2", "0"), 1000.0),
        Part("H1", "H", ("n1", "0"), 1600.0, ("V1",)),
        Part("R2", "R", ("1", "n1"), 1600.0),
    ]
    mna = dense_mna.pencil(parts)
    assert np.linalg.matrix_rank(mna.G + 1e5j * mna.C) == len(mna.unknowns) - 1
    with pytest.raises(np.linalg.LinAlgError, match="singular pencil"):
        dense_mna.poles(parts, refuse_singular=True)
    text = "\n".join(["singular", *(p.card for p in parts), ".end", ""])
    with pytest.raises(netc.NetcError, match="no unique solution"):
        reduce_circuit(netc.parse(text), [])


@given(circuit=circuits(max_nodes=5))
def test_order_of_compiled_model_is_the_topological_formula(circuit):
    model = netc.compile(netc.parse(circuit.text), outputs=[])
    assert len(model.states) == circuit.expected_order


@given(circuit=circuits(max_nodes=5, perfect_coupling=True), draws=POINTS)
def test_eigenvalues_of_A_are_the_natural_frequencies_also_with_perfect_coupling(circuit, draws):
    """The order is the number of finite natural frequencies of the MNA pencil (k = 1 lowers it).

    Where k = 1 ties an inductor current to a capacitor current the candidate states follow an input
    derivative and their equations need u'' (the flux, not i(L), would be the state): compile may
    refuse that, saying so, as long as the transfer functions still equal the MNA solve.
    """
    ckt = netc.parse(circuit.text)
    poles = natural_frequencies(circuit)
    try:
        model = netc.compile(ckt, outputs=[])
    except netc.NetcError as refusal:
        assert "second input derivatives" in str(refusal) and "netc tf" in str(refusal)
        signals = [f"v({n})" for n in circuit.nodes]
        functions = netc.transfer_functions(ckt, inputs=[circuit.input], outputs=signals)
        descriptor = netc.descriptor(ckt, outputs=signals)
        j = descriptor.inputs.index(circuit.input)
        for s in sample_points(poles, draws):
            reference, magnitude = descriptor_response(descriptor, s)
            scale = response_scale(reference[:, j], magnitude[:, j], signals)
            assert_responses_close(_transfer_values(functions, s), reference[:, j], scale, signals, what="H with k = 1")
        return
    eigenvalues = la.eigvals(dense(model.A)) if model.A.shape[0] else np.zeros(0, complex)
    assert len(model.states) == poles.size
    assert len(model.states) < circuit.n_capacitors + circuit.n_inductors  # k = 1 removes one
    scale = np.abs(poles).max(initial=1.0)
    for pole in poles:
        assert np.min(np.abs(eigenvalues - pole)) <= 1e-7 * abs(pole) + 1e-12 * scale, (pole, eigenvalues)


@pytest.mark.parametrize("structures", STRUCTURES)
@settings(phases=NO_SHRINK)
@given(data=st.data())
def test_states_are_named_in_netlist_order_as_the_normal_tree_chooses(structures, data):
    circuit = data.draw(circuits(min_nodes=2, max_nodes=5, degenerate=structures))
    model = reduce_circuit(netc.parse(circuit.text), [])
    candidates = [("v_" if p.kind == "C" else "i_") + p.name for p in circuit.parts if p.kind in "CL"]
    states = list(model.states)
    assert states == [c for c in candidates if c in states]  # a subsequence: netlist order
    assert states == normal_tree_states(circuit.parts)


@pytest.mark.parametrize("structures", STRUCTURES)
@settings(phases=NO_SHRINK)
@given(data=st.data())
def test_every_capacitor_and_inductor_is_a_state_or_eliminated_with_its_loop_or_cutset(structures, data):
    circuit = data.draw(circuits(min_nodes=2, max_nodes=4, kinds=KINDS_RLC_SOURCES, degenerate=structures))
    model = netc.compile(netc.parse(circuit.text), outputs=[])
    eliminated = [e.element for e in model.eliminated]
    names = [p.name for p in circuit.parts if p.kind in "CL"]
    assert sorted(eliminated + [s[2:] for s in model.states]) == sorted(names)
    assert eliminated == [n for n in names if n in eliminated]  # netlist order
    for e in model.eliminated:
        kind = next(p.kind for p in circuit.parts if p.name == e.element)
        assert e.reason.startswith("in a loop with" if kind == "C" else "in a cutset with"), e


# ============================================================================ transfer functions


def _transfer_values(functions, s):
    return np.array([h(s) for h in functions])


def tf_signals(circuit) -> list[str]:
    """The outputs the transfer-function properties use: every node voltage and the current of
    every element with a branch unknown (L, V, E, H); resistor, C, F and G currents are the same
    rows of the MNA solve, so checking them too would only cost time."""
    return [f"v({n})" for n in circuit.nodes] + [f"i({p.name})" for p in circuit.parts if p.kind in "LVEH"]


@given(circuit=circuits(max_nodes=4), draws=POINTS)
def test_transfer_functions_equal_the_mna_solve(circuit, draws):
    ckt = netc.parse(circuit.text)
    signals = tf_signals(circuit)
    functions = netc.transfer_functions(ckt, inputs=[circuit.input], outputs=signals)
    assert [h.output for h in functions] == signals
    model = netc.compile(ckt, outputs=signals)
    j = model.inputs.index(circuit.input)
    for s in sample_points(circuit.poles, draws):
        _, magnitude = descriptor_response(model.descriptor, s)
        reference = mna_response(circuit.parts, s, signals)
        scale = response_scale(reference, magnitude[:, j], signals)
        assert_responses_close(_transfer_values(functions, s), reference, scale, signals, what=f"H(s) at s={s:.4g}")


@given(circuit=circuits(max_nodes=4), draws=POINTS, seed=st.integers(0, 2**16))
def test_transfer_functions_do_not_depend_on_the_order_of_the_netlist(circuit, draws, seed):
    signals = [f"v({n})" for n in circuit.nodes]
    first = netc.transfer_functions(netc.parse(circuit.text), inputs=[circuit.input], outputs=signals)
    second = netc.transfer_functions(
        netc.parse(permuted_netlist(circuit.text, seed)), inputs=[circuit.input], outputs=signals
    )
    descriptor = netc.descriptor(netc.parse(circuit.text), outputs=signals)  # (an output may be improper)
    j = descriptor.inputs.index(circuit.input)
    for s in sample_points(circuit.poles, draws):
        _, magnitude = descriptor_response(descriptor, s)
        reference = mna_response(circuit.parts, s, signals)
        scale = response_scale(reference, magnitude[:, j], signals)
        # each order against the MNA solve, not one against the other: two answers within RTOL of it may be
        # 2 RTOL apart (the random profile, seed 1731134184: 1.9e-9, each within 1e-9)
        for found, what in ((first, "netlist"), (second, "reordered netlist")):
            assert_responses_close(_transfer_values(found, s), reference, scale, signals, what=what)
    for a, b in zip(first, second):
        assert a.poles.size == b.poles.size and a.zeros.size == b.zeros.size, (a, b)


@given(circuit=circuits(max_nodes=4))
def test_poles_of_transfer_functions_are_eigenvalues_of_A(circuit):
    ckt = netc.parse(circuit.text)
    signals = tf_signals(circuit)
    model = netc.compile(ckt, outputs=signals)
    eigenvalues = la.eigvals(dense(model.A)) if model.A.shape[0] else np.zeros(0, complex)
    scale = np.abs(eigenvalues).max(initial=1.0)
    for h in netc.transfer_functions(ckt, inputs=[circuit.input], outputs=signals):
        assert h.poles.size <= eigenvalues.size
        for pole in h.poles:
            assert np.min(np.abs(eigenvalues - pole)) <= 1e-6 * abs(pole) + 1e-12 * scale, (h, pole)


def modal_residues(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Eigenvalues of A and the residue of c (sI - A)^-1 b at each; None when two are too close to separate."""
    w, left, right = la.eig(A, left=True, right=True)
    gaps = np.abs(w[:, None] - w[None, :]) + np.diag(np.full(w.size, np.inf))
    if w.size > 1 and np.any(gaps.min(axis=1) <= 1e-6 * np.abs(w)):
        return None
    residues = (c @ right) * (left.conj().T @ b) / np.einsum("ij,ij->j", left.conj(), right)
    return w, residues


def mode_weights(model, i: int, j: int, w: np.ndarray, residues: np.ndarray) -> np.ndarray:
    """What each mode carries of H_ij: |r / (s - p)| / |H(s)| at its worst of s = j|p| and, for a complex pole, j|Im p|.

    A mode whose term is within 1000 eps of |c| |(sI - A)^-1| |b|, the size of the terms H(s) sums, carries
    nothing the doubles can tell from rounding, and where that size is 0, H is zero by structure: weight nan
    (unless the other point weighs it), neither a pole H must have nor one it must not (an input that reaches C1 and L2's resonance not at all left residues of 1e-9, terms of 1e-13, where
    (sI - A)^-1 has exact zeros between them: `UNREACHED_RESONANCE`)."""
    weights = np.zeros(w.size)
    A, b, c = dense(model.A), dense(model.B)[:, j], dense(model.C)[i]
    for k, (pole, residue) in enumerate(zip(w, residues)):
        if residue != 0 and pole.real == 0:  # undamped: unbounded near s = p
            weights[k] = np.inf
        points = [1j * abs(pole)] + ([1j * abs(pole.imag)] if pole.imag != 0 else [])
        for s in points if residue != 0 and pole.real != 0 else ():
            value, term = abs(state_space_response(model, s)[i, j]), abs(residue / (s - pole))
            size = np.abs(c) @ np.abs(la.inv(s * np.eye(A.shape[0]) - A)) @ np.abs(b)
            if term <= 1000 * np.finfo(float).eps * size or size == 0:  # (size 0: H is zero by structure)
                weights[k] = np.nan if weights[k] == 0 else weights[k]
                continue
            known = 0.0 if np.isnan(weights[k]) else weights[k]
            weights[k] = max(known, term / value if value > 0 else np.inf)
    return weights


@given(circuit=circuits(max_nodes=4))
def test_transfer_functions_are_monic_and_minimal(circuit):
    """Every mode that carries more than 1e-7 of H where it acts (on the jw axis near it) is a pole, and
    every pole is a mode that carries more than 1e-12: nothing significant lost, nothing negligible kept
    (between the two, the 1e-9 agreement with the MNA equations that other tests check decides)."""
    _assert_monic_and_minimal(netc.parse(circuit.text), [f"v({n})" for n in circuit.nodes], circuit.input)


#: V1 reaches neither C1 nor L2 (v(2)/V1 is exactly 0), whose resonance the eigenvectors' rounding gave residues of
#: 1e-9 at an exactly zero response: taken for a mode that acts (random profile, seed 3764924994)
UNREACHED_RESONANCE = """unreached resonance
R1 0 1 2100.0
R2 1 3 27800.0
R3 2 0 2720.0
V1 1 0 DC 0.0 AC 1.0
E1 n1 1 2 3 0.499
R4 0 n1 15600.0
C1 2 0 1.16e-07
VS1 0 n2 DC 0.0
L1 n2 3 1.41e-05
F1 3 0 VS1 0.474
H1 n3 3 V1 1560.0
R5 1 n3 4170.0
I1 0 2 DC 0.000241
L2 2 0 0.000509
G1 1 3 2 3 3.86e-05
R6 0 3 3410.0
R7 3 n4 3540.0
L3 n4 0 0.000192
R8 1 n5 1050.0
V2 n5 3 DC -0.277
K1 L3 L1 0.791
.end
"""


#: a pole at -38.1019154 beside a zero at -38.1019150 (1e-8 apart): its term is rounding beside the terms H sums,
#: so the pole may stay or go; a test that weighed it 0 required it gone (random profile, seed 2782007943)
POLE_BESIDE_ITS_ZERO = """pole beside its zero
R1 3 0 401.0
R2 0 2 899.0
R3 1 3 62000.0
V1 2 0 DC 0.0 AC 1.0
V2 3 1 DC 0.285
R4 2 n1 17900.0
L1 n1 0 0.000368
E1 n2 1 1 0 0.765
R5 3 n2 3240.0
VS1 0 n3 DC 0.0
C1 n3 1 6.91e-08
F1 1 2 VS1 0.703
R6 0 n4 46700.0
C2 n4 1 5.62e-07
L2 3 0 1.36e-05
VS2 1 n5 DC 0.0
R7 n5 0 47500.0
H1 n6 2 VS2 -604.0
R8 3 n6 519.0
G1 3 1 1 3 -1.62e-05
R9 3 2 7740.0
I1 0 3 DC -0.000221
K1 L1 L2 0.681
.end
"""


@pytest.mark.parametrize(
    "text", [UNREACHED_RESONANCE, POLE_BESIDE_ITS_ZERO], ids=["exactly-zero", "pole-beside-its-zero"]
)
def test_a_mode_at_rounding_is_neither_a_pole_lost_nor_one_kept_wrongly(text):
    _assert_monic_and_minimal(netc.parse(text), ["v(1)", "v(2)", "v(3)"], "V1")


def _assert_monic_and_minimal(ckt, signals: list[str], source: str) -> None:
    model = netc.compile(ckt, outputs=signals)
    j = model.inputs.index(source)
    A = dense(model.A)
    for i, h in enumerate(netc.transfer_functions(ckt, inputs=[source], outputs=signals)):
        assert h.den[0] == 1.0
        modes = modal_residues(A, dense(model.B)[:, j], dense(model.C)[i])
        if modes is None:
            continue
        w, residues = modes
        weights = mode_weights(model, i, j, w, residues)
        strong, present = w[weights > 1e-7], w[(weights > 1e-12) | np.isnan(weights)]
        for pole in strong:
            assert h.poles.size and np.min(np.abs(h.poles - pole)) <= 1e-6 * abs(pole), (h.output, pole, h.poles)
        for pole in h.poles:
            assert np.min(np.abs(present - pole), initial=np.inf) <= 1e-6 * abs(pole), (h.output, pole, present)


# ============================================================================ dense and sparse reductions


def _same_model(first, second, descriptor, points, what):
    A1, A2 = dense(first.A), dense(second.A)
    np.testing.assert_allclose(A1, A2, rtol=0, atol=RTOL * max(np.abs(A1).max(initial=0), 1e-300), err_msg=f"{what}: A")
    shifts = [dense(m.shift) if m.shift is not None else np.zeros(dense(m.B).shape) for m in (first, second)]
    np.testing.assert_allclose(
        *shifts, rtol=0, atol=RTOL * max(1.0, np.abs(shifts[0]).max(initial=0)), err_msg=f"{what}: shift"
    )
    for s in points:
        y1 = model_response(first.A, first.B, first.C, first.D[0], s, first.D[1:])
        y2 = model_response(second.A, second.B, second.C, second.D[0], s, second.D[1:])
        reference, magnitude = descriptor_response(descriptor, s)
        scales = column_scales(
            reference, magnitude, descriptor.outputs, descriptor.inputs, unit_response(descriptor, s)
        )
        for j in range(y1.shape[1]):
            scale = scales[:, j]
            assert_responses_close(
                y2[:, j], y1[:, j], scale, descriptor.outputs, what=f"{what} at s={s:.4g}, input {descriptor.inputs[j]}"
            )


@given(circuit=circuits(max_nodes=5, kinds=KINDS_RLC_SOURCES, degenerate=NO_SOURCE_CUTSET, min_nodes=2), draws=POINTS)
def test_dense_and_sparse_reductions_give_the_same_model(circuit, draws):
    ckt = netc.parse(circuit.text)
    signals = [f"v({n})" for n in circuit.nodes]
    dense_model = reduce_circuit(ckt, signals, method="dense")
    sparse_model = reduce_circuit(ckt, signals, method="sparse")
    assert dense_model.states == sparse_model.states
    _same_model(
        dense_model.shifted,
        sparse_model.shifted,
        dense_model.descriptor,
        sample_points(circuit.poles, draws),
        "dense vs sparse",
    )


#: BUGS.md #11 (the random profile's seed 3108253410): a capacitor loop (C2, C3, C4) beside an inductor cutset
#: (L1, L2) and a capacitor across V1; the sparse and the default reductions find 5 states, the dense one refuses
DENSE_REFUSES = """random linear circuit for netc tests
R1 0 4 943.0
R2 0 1 5270.0
R3 1 3 115.0
R4 2 1 970.0
V1 3 0 DC 0.0 AC 1.0
C1 3 0 1.59e-07
C2 2 1 1.37e-09
C3 1 4 5.58e-07
C4 4 2 1.15e-08
L1 0 n1 0.00029
L2 n1 2 0.00174
R5 1 2 25100.0
R6 4 n2 4210.0
C5 n2 1 6.07e-08
R7 1 2 10700.0
I1 1 0 DC 0.000247
L3 3 1 0.000979
R8 4 n3 26000.0
V2 n3 2 DC 0.77
.end
"""


def test_the_dense_reduction_finds_the_states_the_sparse_one_finds():
    ckt = netc.parse(DENSE_REFUSES)
    signals = [f"v({n})" for n in ("1", "2", "3", "4", "n1", "n2", "n3")]
    sparse_model = reduce_circuit(ckt, signals, method="sparse")
    assert sparse_model.states == ("v_C2", "v_C3", "i_L1", "v_C5", "i_L3")
    assert reduce_circuit(ckt, signals, method="dense").states == sparse_model.states


def _ladder_beside_a_coupled_pair(sections: int) -> str:
    ladder = "".join(f"R{k} {k} {k + 1} 1k\nC{k} {k + 1} 0 1u\n" for k in range(1, sections + 1))
    return f"ladder + coupled pair\nV1 1 0 AC 1\n{ladder}RA 1 a 10\nLA a 0 1n\nLB b 0 1n\nRB b 0 10\nKAB LA LB 0.99999999999999\n"


@pytest.mark.parametrize("sections", [5, 30, 120])
def test_a_nearly_perfect_coupling_keeps_its_leakage_mode_however_long_the_ladder_beside_it(sections):
    # review finding: a cancellation threshold grown by the step count (not by the updates an entry depends on)
    # judged the pair's 2 x 2 inductance block differently once 30 unrelated sections had been eliminated first,
    # and dropped the leakage mode -(RA + RB) / (L (1 - K^2)) = -1.0e24
    model = reduce_circuit(netc.parse(_ladder_beside_a_coupled_pair(sections)), ["v(a)"], method="dense")
    assert len(model.states) == sections + 2
    leakage = 20.0 / (1e-9 * (1 - 0.99999999999999**2))
    assert np.min(np.linalg.eigvals(np.asarray(model.realization.A)).real) == pytest.approx(-leakage, rel=1e-2)


#: review finding: the KCL rows of nodes 2..5, joined only by a loop of capacitors over seven decades, are left
#: at 31 u of their bound after three steps, above what `pivots.echelon` took for cancellation; E's rank is now
#: the capacitor graph's (BUGS.md #11)
CAPACITOR_LOOP_OVER_DECADES = """four capacitors in a loop, 1e-8 .. 1e-15 F
V1 1 0 AC 1
R1 1 2 1k
C2 2 3 1e-8
C3 3 4 1e-9
C4 4 5 1e-10
R9 5 0 1k
Cz 5 2 1e-15
"""


def test_a_capacitor_loop_over_seven_decades_has_the_states_the_sparse_reduction_finds():
    ckt = netc.parse(CAPACITOR_LOOP_OVER_DECADES)
    sparse_model = reduce_circuit(ckt, ["v(5)"], method="sparse")
    assert len(sparse_model.states) == 3
    assert reduce_circuit(ckt, ["v(5)"], method="dense").states == sparse_model.states


#: the random profile (seed 2150300839, test_transfer_functions_equal_the_mna_solve): i(VS1)/V1 at s = 4.972e5 is
#: 2.7e-9 of its scale off the MNA solve, where 1e-9 is asked (BUGS.md #12)
TRANSFER_DRIFT = """random linear circuit for netc tests
R1 2 0 1910.0
R2 1 2 2640.0
R3 3 2 2510.0
V1 1 0 DC 0.0 AC 1.0
C1 0 2 1.2e-08
L1 2 3 1.96e-05
VS1 2 n1 DC 0.0
C2 n1 3 6.19e-08
H1 n2 2 VS1 -2380.0
R4 3 n2 10600.0
G1 2 0 3 1 -0.000109
R5 2 n3 120.0
V2 n3 0 DC 0.817
F1 3 1 V2 -0.392
E1 n4 0 1 0 0.662
R6 2 n4 9690.0
R7 2 3 69100.0
R8 0 n5 1180.0
L2 n5 1 0.000688
I1 0 1 DC -0.000303
K1 L1 L2 -0.732
"""


#: the random profile (seed 33, test_transfer_functions_equal_the_mna_solve): i(V1)/V1 has a zero at -34.672 beside
#: a pole at -34.805 and zeros and poles near -2.4e9 and -5.2e9; at s = 34.8 it was 1.0e-9 of its scale off, its small
#: zero 1.3e-8 of itself off after the deflation (BUGS.md #14)
NEAR_CANCELLATION = """random linear circuit for netc tests
R1 0 1 3840.0
V1 1 0 DC 0.0 AC 1.0
R2 1 n1 34700.0
C1 n1 0 8.28e-07
VS1 1 n2 DC 0.0
R3 n2 0 5800.0
H1 n3 1 VS1 1730.0
R4 0 n3 997.0
E1 n4 0 1 0 -0.159
R5 1 n4 401.0
R6 0 n5 96700.0
L1 n5 1 3.47e-05
R7 0 n6 466.0
V2 n6 1 DC 0.695
R8 0 1 7180.0
I1 0 1 DC 6.48e-05
VS2 0 n7 DC 0.0
R9 n7 1 2330.0
F1 0 1 VS2 0.322
G1 0 1 1 0 -3.08e-05
R10 1 n8 56200.0
L2 n8 0 1.44e-05
K1 L1 L2 0.345
.end
"""


@pytest.mark.parametrize(
    "text, output, points",
    [
        pytest.param(
            TRANSFER_DRIFT, "i(VS1)", (4.972e5, 1e5j, 1e6j), id="coupled-coils-and-current-controlled-sources"
        ),
        pytest.param(NEAR_CANCELLATION, "i(V1)", (34.8, 30j, 1e9j), id="nearly-cancelled-pole"),
    ],
)
def test_a_transfer_function_the_random_profile_drew_equals_the_mna_solve(text, output, points):
    ckt = netc.parse(text)
    (h,) = netc.transfer_functions(ckt, inputs=["V1"], outputs=[output])
    model = netc.compile(ckt, outputs=[output])
    j = model.inputs.index("V1")
    for s in points:
        value, magnitude = descriptor_response(model.descriptor, s)
        scale = max(abs(value[0, j]), magnitude[0, j])
        assert abs(complex(h(s)) - value[0, j]) <= 1e-9 * scale, s


#: drawn by the random profile: A[0, 2] and A[0, 3] (+-1.7e7) nearly cancel, and relations fed to the exact solve
#: straight from the dense reduction (within 3e-12 of their size) left A[0, 3] 3e-9 of max |A| off (BUGS.md #10)
CANCELLING_ENTRIES = """random linear circuit for netc tests
R1 2 0 158.0
R2 2 3 10100.0
R3 4 0 307.0
R4 1 3 3250.0
V1 2 0 DC 0.0 AC 1.0
C1 2 0 1.56e-09
C2 3 1 1.15e-08
C3 1 4 4.27e-08
C4 4 3 1.45e-07
L1 4 n1 4.25e-05
L2 n1 1 0.00017
R5 1 n2 5670.0
L3 n2 4 9.54e-05
R6 0 n3 712.0
V2 n3 2 DC -0.737
R7 1 4 4580.0
I1 4 3 DC 0.000181
R8 4 n4 34000.0
C5 n4 1 3.72e-07
R9 1 4 1240.0
.end
"""


def test_dense_and_sparse_reductions_agree_where_entries_of_A_cancel():
    ckt = netc.parse(CANCELLING_ENTRIES)
    signals = [f"v({n})" for n in ("1", "2", "3", "4", "n1", "n2", "n3", "n4")]
    dense_model = reduce_circuit(ckt, signals, method="dense")
    sparse_model = reduce_circuit(ckt, signals, method="sparse")
    assert dense_model.states == sparse_model.states
    points = [complex(1e4 * np.exp(0.5j)), complex(3e6 * np.exp(-1j)), complex(6e7)]
    _same_model(dense_model.shifted, sparse_model.shifted, dense_model.descriptor, points, "dense vs sparse")


#: BUGS.md #10: perfect coupling (the dense reduction) with a slow mode at -449 rad/s beside a pair at 3.9e5 rad/s
PERFECT_COUPLING_SLOW_MODE = """random linear circuit for netc tests
R1 5 0 2760.0
R2 4 0 2170.0
R3 1 5 5260.0
R4 5 2 1860.0
R5 3 0 915.0
V1 1 0 DC 0.0 AC 1.0
I1 5 1 DC -0.000233
R6 3 1 9700.0
G1 2 5 4 1 -0.000102
VS1 0 n1 DC 0.0
C1 n1 5 1.78e-07
F1 3 1 VS1 -0.546
V2 4 3 DC 0.478
L1 5 0 2.49e-05
L2 2 0 0.00533
R7 5 n2 24800.0
C2 n2 1 8.98e-08
E1 n3 1 0 2 -0.763
R8 0 n3 42200.0
H1 n4 4 VS1 1920.0
R9 5 n4 53300.0
K1 L1 L2 1.0
.end
"""


def test_dense_reduction_gives_each_natural_frequency_to_1e_9():
    """The eigenvalues of A are the finite generalized eigenvalues of the MNA pencil (A, E), each to
    1e-9 relative; the dense reduction's own A had the slow one 1.6e-7 off (BUGS.md #10)."""
    ckt = netc.parse(PERFECT_COUPLING_SLOW_MODE)
    descriptor = netc.descriptor(ckt, outputs=[])
    pencil = la.eigvals(dense(descriptor.A), dense(descriptor.E))
    poles = pencil[np.isfinite(pencil) & (np.abs(pencil) < 1e14)]
    eigenvalues = la.eigvals(dense(netc.compile(ckt, outputs=[]).A))
    assert eigenvalues.size == poles.size == 3
    for pole in poles:
        assert np.min(np.abs(eigenvalues - pole)) <= 1e-9 * abs(pole), (pole, eigenvalues)


@given(circuit=circuits(max_nodes=4), draws=POINTS)
def test_dense_and_sparse_compiled_models_agree_for_controlled_sources(circuit, draws):
    """With E, F, G, H and K the sparse path applies when no loop or cutset goes through them."""
    ckt = netc.parse(circuit.text)
    signals = [f"v({n})" for n in circuit.nodes]
    first = compile_model(ckt, signals, method="dense")
    try:
        second = compile_model(ckt, signals, method="sparse")
    except netc.NetcError:
        return  # the sparse path does not apply; it said so
    assert first.states == second.states
    assert [e.element for e in first.eliminated] == [e.element for e in second.eliminated]
    np.testing.assert_allclose(first.x0, second.x0)
    j = first.inputs.index(circuit.input)
    for s in sample_points(circuit.poles, draws):
        _, magnitude = descriptor_response(first.descriptor, s)
        reference = mna_response(circuit.parts, s, signals)
        scale = response_scale(reference, magnitude[:, j], signals)
        assert_responses_close(
            state_space_response(second, s)[:, j],
            state_space_response(first, s)[:, j],
            scale,
            signals,
            what="sparse vs dense",
        )
