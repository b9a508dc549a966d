"""Two-port parameters against closed forms of textbook two-ports and against each other's conversion formulas.

Closed forms (written beside each check): a T network's z, a pi network's y,
coupled inductors' z (z11 = s L1, z12 = z21 = s M, z22 = s L2), an ideal
transformer built of E and F sources (h = [[0, n], [-n, 1/RL]]), an inverting
op-amp stage (g21 = -R2/R1, T = [[-R1/R2, 0], [-1/R2, 0]]) and a gyrator.
Conversions are the textbook ones (Y = Z^-1, H and T from Z, S = (Z - z0)(Z + z0)^-1),
evaluated at complex frequencies.
"""

import numpy as np
import pytest

import netc

POINTS = np.array([0.3j, 1.7 + 2.2j, 40j, 1e3 + 5e3j])
P1, P2 = ("1", "0"), ("2", "0")


def at(twoport, s) -> np.ndarray:
    """The 2 x 2 matrix of a two-port's functions at complex s."""
    return np.array([[complex(f(s)) for f in row] for row in twoport.matrix])


def assert_matrix(twoport, expected, *, rtol=1e-9):
    for s in POINTS:
        np.testing.assert_allclose(at(twoport, s), expected(s), rtol=rtol, atol=1e-12 * np.abs(expected(s)).max())


TEE = "tee\nR1 1 3 10\nR2 3 2 20\nR3 3 0 30\n"  # arms 10, 20; shunt 30 to ground


def test_a_t_network_has_the_textbook_z():
    z = netc.twoport(netc.parse(TEE), P1, P2, "z")
    assert_matrix(z, lambda s: np.array([[40.0, 30.0], [30.0, 50.0]]))  # z11 = R1 + R3, z12 = R3, z22 = R2 + R3
    assert z.reciprocal and z.passivity.passive and z.passivity.method == "elements"
    assert [[f.symbol for f in row] for row in z.matrix] == [["z11", "z12"], ["z21", "z22"]]
    assert (z[1, 0].input, z[1, 0].output) == ("I1", "V2")


PI = "pi\nC1 1 0 1u\nL1 1 2 1m\nC2 2 0 2u\n"
C1, L1, C2 = 1e-6, 1e-3, 2e-6


def pi_y(s):
    return np.array([[s * C1 + 1 / (s * L1), -1 / (s * L1)], [-1 / (s * L1), s * C2 + 1 / (s * L1)]])


def pi_z(s):
    """Y^-1 by the adjugate, det Y = s^2 C1 C2 + (C1 + C2)/L written out (inverting Y numerically cancels)."""
    return np.array([[s * C2 + 1 / (s * L1), 1 / (s * L1)], [1 / (s * L1), s * C1 + 1 / (s * L1)]]) / pi_det_y(s)


def pi_det_y(s):
    return s * s * C1 * C2 + (C1 + C2) / L1


def pi_s(s, z0):
    """S = (I - z0 Y)(I + z0 Y)^-1 = 2 (I + z0 Y)^-1 - I by the adjugate, D = det(I + z0 Y) written out."""
    D = 1 + z0 * (s * (C1 + C2) + 2 / (s * L1)) + z0**2 * pi_det_y(s)
    s11 = (1 + z0 * s * (C2 - C1) - z0**2 * pi_det_y(s)) / D
    s22 = (1 + z0 * s * (C1 - C2) - z0**2 * pi_det_y(s)) / D
    s21 = 2 * z0 / (s * L1 * D)
    return np.array([[s11, s21], [s21, s22]])


def test_a_pi_network_has_the_textbook_y_and_every_other_set_converts():
    ckt = netc.parse(PI)
    assert_matrix(netc.twoport(ckt, P1, P2, "y"), pi_y)
    assert_matrix(netc.twoport(ckt, P1, P2, "z"), pi_z)
    z, det = pi_z, lambda s: 1 / pi_det_y(s)  # noqa: E731 - det Z = 1 / det Y
    # h from z: [[det/z22, z12/z22], [-z21/z22, 1/z22]]; g from y: [[det Y/y22, y12/y22], [-y21/y22, 1/y22]]
    h = lambda s: np.array([[det(s), z(s)[0, 1]], [-z(s)[1, 0], 1]]) / z(s)[1, 1]  # noqa: E731
    assert_matrix(netc.twoport(ckt, P1, P2, "h"), h)
    y = pi_y
    g = lambda s: np.array([[pi_det_y(s), y(s)[0, 1]], [-y(s)[1, 0], 1]]) / y(s)[1, 1]  # noqa: E731
    assert_matrix(netc.twoport(ckt, P1, P2, "g"), g)
    chain = lambda s: np.array([[z(s)[0, 0], det(s)], [1, z(s)[1, 1]]]) / z(s)[1, 0]  # noqa: E731
    t = netc.twoport(ckt, P1, P2, "abcd")
    assert_matrix(t, chain)
    assert t.reciprocal  # AD - BC = 1
    for z0 in (50.0, 1.0):
        sp = netc.twoport(ckt, P1, P2, "s", z0=z0)
        assert_matrix(sp, lambda s, z0=z0: pi_s(s, z0))
        assert sp.z0 == z0 and sp.reciprocal and sp.passivity.passive


TRANSFORMER = "coupled inductors\nL1 1 0 1m\nL2 2 0 4m\nK1 L1 L2 0.5\nR2 2 0 10\n"


def test_coupled_inductors_have_z_of_self_and_mutual_inductance():
    L1, L2, R2 = 1e-3, 4e-3, 10.0
    M = 0.5 * np.sqrt(L1 * L2)
    # V1 = s L1 I1 + s M iL2, V2 = s M I1 + s L2 iL2, I2 = iL2 + V2/R2: eliminate iL2
    z = lambda s: np.array(  # noqa: E731
        [[s * L1 - (s * M) ** 2 / (R2 + s * L2), s * M * R2 / (R2 + s * L2)],
         [s * M * R2 / (R2 + s * L2), s * L2 * R2 / (R2 + s * L2)]]
    )  # fmt: skip
    ckt = netc.parse(TRANSFORMER)
    assert_matrix(netc.twoport(ckt, P1, P2, "z"), z)
    t = netc.twoport(ckt, P1, P2, "abcd")
    chain = lambda s: np.array([[z(s)[0, 0], np.linalg.det(z(s))], [1, z(s)[1, 1]]]) / z(s)[1, 0]  # noqa: E731
    assert_matrix(t, chain)
    assert t.reciprocal and t.passivity.method == "elements"


def test_unloaded_coupled_inductors_have_z_s_l1_s_m_s_l2():
    M = 0.8 * np.sqrt(2e-3 * 8e-3)
    z = netc.twoport(netc.parse("k\nL1 1 0 2m\nL2 2 0 8m\nK1 L1 L2 0.8\n"), P1, P2, "z")
    assert_matrix(z, lambda s: s * np.array([[2e-3, M], [M, 8e-3]]))


# an ideal 2:1 transformer of controlled sources: V1 = 2 V2 (E1 behind the sense source Vs), I2 = -2 I1 (F1)
IDEAL = "ideal transformer\nVs 1 3 0\nE1 3 0 2 0 2\nF1 0 2 Vs 2\nRL 2 0 8\n"


def test_an_ideal_transformer_has_no_y_and_says_why():
    ckt = netc.parse(IDEAL)
    with pytest.raises(netc.CircuitError, match="y parameters of this two-port do not exist: with a voltage source"):
        netc.twoport(ckt, P1, P2, "y")
    # [V1, I2] = H [I1, V2]: V1 = 2 V2, I2 = -2 I1 + V2/RL
    assert_matrix(netc.twoport(ckt, P1, P2, "h"), lambda s: np.array([[0.0, 2.0], [-2.0, 1 / 8]]))
    # [V1, I1] = T [V2, -I2]: V1 = 2 V2, I1 = -I2/2 + V2/(4 RL)... I1 = (V2/RL - I2)/2
    assert_matrix(netc.twoport(ckt, P1, P2, "abcd"), lambda s: np.array([[2.0, 0.0], [1 / 16, 0.5]]))


INVERTING = "inverting stage\nR1 1 3 1k\nR2 3 2 10k\nE1 2 0 opamp 0 3\n"


def test_an_op_amp_stage_is_neither_reciprocal_nor_passive():
    ckt = netc.parse(INVERTING)
    g = netc.twoport(ckt, P1, P2, "g")
    # [I1, V2] = G [V1, I2]: I1 = V1/R1 (virtual ground), V2 = -R2/R1 V1 whatever I2 (ideal output)
    assert_matrix(g, lambda s: np.array([[1e-3, 0.0], [-10.0, 0.0]]))
    assert not g.reciprocal and g.passivity.passive is False and g.passivity.method == "frequency"
    with pytest.raises(netc.CircuitError, match="h parameters of this two-port do not exist"):
        netc.twoport(ckt, P1, P2, "h")  # a voltage source on the op-amp's output
    # V1 = -(R1/R2) V2 and I1 = V1/R1 = -V2/R2, neither depending on I2
    assert_matrix(netc.twoport(ckt, P1, P2, "abcd"), lambda s: np.array([[-0.1, 0.0], [-1e-4, 0.0]]))


GYRATOR = "gyrator\nG1 0 1 2 0 0.01\nG2 2 0 1 0 0.01\nR1 1 0 1meg\nR2 2 0 1meg\n"


def test_a_gyrator_is_passive_but_not_reciprocal():
    y = netc.twoport(netc.parse(GYRATOR), P1, P2, "y")
    # I1 = V1/R1 - g V2 (G1 pushes g V2 from 1 to 0: out of the port), I2 = g V1 + V2/R2
    assert_matrix(y, lambda s: np.array([[1e-6, -0.01], [0.01, 1e-6]]))
    assert not y.reciprocal and y.passivity.passive is True and y.passivity.method == "frequency"


def test_a_negative_resistance_that_shows_at_the_ports_is_not_passive():
    y = netc.twoport(netc.parse("neg\nR1 1 0 -10\nR2 1 2 5\nR3 2 0 100\n"), P1, P2, "y")
    # y = [[-0.1 + 0.2, -0.2], [-0.2, 0.2 + 0.01]]: det of the (real) matrix is 0.021 - 0.04 < 0
    assert_matrix(y, lambda s: np.array([[0.1, -0.2], [-0.2, 0.21]]))
    assert y.passivity.passive is False and "not positive semidefinite" in y.passivity.reason


def test_isolated_ports_have_no_chain_parameters():
    with pytest.raises(netc.CircuitError, match="abcd parameters of this two-port do not exist"):
        netc.twoport(netc.parse("apart\nR1 1 0 10\nR2 2 0 5\n"), P1, P2, "abcd")


def test_bad_ports_and_parameters_are_refused():
    ckt = netc.parse(TEE)
    with pytest.raises(netc.CircuitError, match="unknown two-port parameters 'q'"):
        netc.twoport(ckt, P1, P2, "q")
    with pytest.raises(netc.CircuitError, match="port 1 .* is one node"):
        netc.twoport(ckt, ("1", "1"), P2)
    with pytest.raises(netc.CircuitError, match="the same pair of nodes"):
        netc.twoport(ckt, P1, ("0", "1"))
    with pytest.raises(netc.CircuitError, match="there is no node '9'"):
        netc.twoport(ckt, ("9", "0"), P2)
    with pytest.raises(netc.CircuitError, match="z0 must be positive"):
        netc.twoport(ckt, P1, P2, "s", z0=-50)


def test_the_json_has_the_contract_shape():
    data = netc.twoport(netc.parse(TEE), P1, P2, "z").to_json()
    assert data["params"] == "z" and len(data["matrix"]) == 2 and len(data["matrix"][0]) == 2
    entry = data["matrix"][0][1]
    assert {"from", "to", "num", "den", "zeros", "poles", "gain"} <= set(entry)
    assert entry["name"] == "z12" and entry["num"] == pytest.approx([30.0])
    assert data["reciprocal"] is True and data["passive"] is True and data["port2"] == ["2", "0"]
