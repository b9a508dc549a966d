"""The non-linear MNA system: its unknowns and structure, F(x), and its exact Jacobian (against central
differences of F, an independent check), the charges, and the model diagnostics at their cards."""

import numpy as np
import pytest

import netc
from netc.compiler.nonlinear import build_system

EVERYTHING = """every kind
V1 1 0 5
R1 1 2 1k
D1 2 0 dmod
Q1 3 2 e qmod
RE e 0 100
R3 1 3 2k
M1 4 3 0 0 nmod w=10u l=1u
R4 1 4 10k
J1 5 0 0 jmod
R5 1 5 1k
B1 6 0 V={v(2)*v(3) + tanh(i(V1))}
R6 6 0 1k
G1 0 7 value={1m*v(3)**2}
R7 7 0 1k
.model dmod D(IS=1e-14 RS=10 CJO=1p)
.model qmod NPN(IS=1e-16 BF=100 RB=100 RC=10 RE=1 CJE=1p VAF=50)
.model nmod NMOS(LEVEL=1 VTO=0.7 KP=100u RD=10 RS=5 TOX=20n)
.model jmod NJF(VTO=-2 BETA=1e-4 RD=10 RS=5 CGS=1p)
"""


@pytest.fixture(scope="module")
def system():
    return build_system(netc.parse(EVERYTHING))


def test_unknowns_are_the_linear_mnas_then_the_internal_nodes_in_netlist_order(system):
    circuit = system.circuit
    assert system.unknowns[: len(circuit.nodes)] == tuple(f"v({n})" for n in circuit.nodes)
    assert system.unknowns[len(circuit.nodes) : len(circuit.nodes) + 2] == ("i(V1)", "i(B1)")
    assert system.internal == ("D1#a", "Q1#c", "Q1#b", "Q1#e", "M1#d", "M1#s", "J1#d", "J1#s")
    assert system.unknowns[-len(system.internal) :] == tuple(f"v({n})" for n in system.internal)
    assert list(system.voltages) == [name.startswith("v(") for name in system.unknowns]


def test_each_group_knows_its_instances_node_indices(system):
    bjt = next(g for g in system.groups if g.kind == "bjt")
    index = {name: k for k, name in enumerate(system.unknowns)}
    roles = dict(zip(bjt.topology.nodes, bjt.nodes[0]))
    assert roles == {"c": index["v(3)"], "b": index["v(2)"], "e": index["v(e)"], "s": -1,
                     "#c": index["v(Q1#c)"], "#b": index["v(Q1#b)"], "#e": index["v(Q1#e)"]}  # fmt: skip
    source = next(s for s in system.behavioural if s.name == "B1")
    assert [system.unknowns[k] for k in source.controls] == ["v(2)", "v(3)", "i(V1)"]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_jacobian_is_the_derivative_of_the_residual(system, seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-0.3, 0.8, system.size)
    jacobian = np.asarray(system.jacobian(x))
    step = 1e-6
    for column in range(system.size):
        dx = np.zeros(system.size)
        dx[column] = step
        difference = (system.residual(x + dx) - system.residual(x - dx)) / (2 * step)
        scale = np.abs(jacobian[:, column]).max() + 1e-9
        np.testing.assert_allclose(jacobian[:, column], difference, atol=1e-6 * scale, err_msg=system.unknowns[column])


def test_the_residual_is_kcl_at_a_known_point():
    ckt = netc.parse("d\nI1 0 1 1m\nR1 1 0 1k\nD1 1 0 dm\n.model dm D(IS=1e-14)\n")
    system = build_system(ckt)
    vt = 1.38064852e-23 * 300.15 / 1.6021766208e-19
    v = 0.5
    expected = -1e-3 + v / 1e3 + 1e-14 * np.expm1(v / vt) + 1e-12 * v  # leaving node 1: R, diode with GMIN; I1 enters
    assert system.residual(np.array([v]))[0] == pytest.approx(expected, rel=1e-12)


def test_charges_are_per_device_branch(system):
    charges = system.charges(np.full(system.size, 0.1))
    assert [c.shape for c in charges] == [(1, 1), (1, 5), (1, 5), (1, 2)]


def test_model_warnings_are_positioned_at_their_parameters():
    card = ".model dm D(IS=1e-14 KF=1e-16 mfg=NXP)"
    system = build_system(netc.parse(f"t\nV1 1 0 1\nR1 1 2 1k\nD1 2 0 dm\n{card}\n"))
    found = {(d.span.line, d.span.column): d.message for d in system.diagnostics}
    assert found[(5, card.index("KF") + 1)].startswith(".model dm: diode parameter KF is ignored (noise only)")
    assert (
        found[(5, card.index("mfg") + 1)] == ".model dm: unknown diode parameter MFG=NXP is ignored (as ngspice does)"
    )


@pytest.mark.parametrize(
    "model, at, message",
    [
        ("NMOS(LEVEL=8)", "LEVEL", "MOSFET LEVEL=8 (BSIM3) is not supported: netc computes level 1"),
        ("NMOS(VTO=x1)", "VTO", "VTO=x1 is not a number"),
        ("NMOS(LEVEL=1 KF=1 TOX=0.1n)", None, None),
    ],
)
def test_model_errors_are_circuit_errors_at_their_parameters(model, at, message):
    text = f"t\nV1 1 0 1\nR1 1 2 1k\nM1 2 1 0 0 mm\n.model mm {model}\n"
    if message is None:
        build_system(netc.parse(text))
        return
    with pytest.raises(netc.CircuitError) as caught:
        build_system(netc.parse(text))
    error = caught.value.errors[0]
    column = len(".model mm ") + model.index(at) + 1
    assert (error.span.line, error.span.column) == (5, column) and message in error.message


def test_a_temperature_coefficient_away_from_tnom_is_an_error_at_it():
    text = "t\nV1 1 0 1\nR1 1 2 1k\nD1 2 0 dm\n.model dm D(IS=1e-14 TRS=0.01 RS=1)\n.temp 50\n"
    with pytest.raises(netc.CircuitError) as caught:
        build_system(netc.parse(text))
    assert "TRS (a temperature coefficient) is not supported away from the model's TNOM" in str(caught.value)
    build_system(netc.parse(text.replace(".temp 50", ".temp 27")))  # at TNOM it has no effect


def test_an_effective_channel_length_that_is_not_positive_is_an_error_at_the_device():
    text = "t\nV1 1 0 1\nR1 1 2 1k\nM1 2 1 0 0 mm l=1u\n.model mm NMOS(LD=0.6u)\n"
    with pytest.raises(netc.CircuitError) as caught:
        build_system(netc.parse(text))
    assert caught.value.errors[0].span.line == 4 and "L - 2 LD is not positive" in caught.value.errors[0].message


def test_options_are_read_with_ngspices_defaults():
    ckt = netc.parse("t\nV1 1 0 1\nD1 1 0 dm\n.model dm D\n.options reltol=1e-4 itl1=300 gminsteps=0\n.temp 35\n")
    options = build_system(ckt).options
    assert (options.reltol, options.itl1, options.gminsteps, options.temp, options.vntol) == (1e-4, 300, 0, 35.0, 1e-6)
    with pytest.raises(netc.CircuitError, match="itl1=2.5: expected a whole number"):
        build_system(netc.parse("t\nV1 1 0 1\nD1 1 0 dm\n.model dm D\n.options itl1=2.5\n"))


def test_a_runaway_junction_linearizes_to_non_finite_values_quietly(system):
    # Newton's first steps can put 1000 V on a junction: its exp overflows to inf, and inf * 0 in the
    # companion model is nan; the linear solve refuses that matrix, so no RuntimeWarning may reach the user.
    import warnings

    group = next(g for g in system.groups if g.kind == "diode")
    v = np.full_like(group.voltages(np.zeros(system.size)), 1e3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        blocks, currents = group.companion(group.evaluate(v, 1e-12), v)
    assert not np.all(np.isfinite(blocks)) or not np.all(np.isfinite(currents))


def test_the_stamp_targets_are_computed_once_per_system_not_at_every_newton_iteration(monkeypatch):
    # a behavioural source keeps the Newton iteration in Python (`NonlinearSystem.linearized` each iteration)
    from netc.compiler.nonlinear import kernels
    from netc.solvers.newton import operating_point

    made = []
    targets = kernels.targets
    monkeypatch.setattr(kernels, "targets", lambda *arrays: made.append(1) or targets(*arrays))
    system = build_system(netc.parse(EVERYTHING))
    result = operating_point(system)
    assert result.iterations > len(system.groups)  # (so once per iteration would show)
    assert len(made) == len(system.groups)  # the current branches' places, once per group; no charges at DC
