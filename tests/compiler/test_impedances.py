"""netc.impedance, netc.admittance and netc.transfer_impedance against a nodal solve written here."""

import numpy as np
import pytest

import netc

# V1 is shorted and I1 opened when the sources are zeroed, so node 1 is ground and nodes 2, 3 remain:
#   node 2: R1 to ground (through the shorted V1), C1 to ground, L1 to node 3
#   node 3: L1 to node 2, R2 to ground, C2 to node 4, and node 4: C2 to node 3, R3 to ground
LADDER = """two-port ladder
V1 1 0 DC 1 AC 1
R1 1 2 1k
C1 2 0 1u
L1 2 3 10m
R2 3 0 500
C2 3 4 2u
R3 4 0 2k
I1 3 0 1m
.end
"""
R1, C1, L1, R2, C2, R3 = 1e3, 1e-6, 10e-3, 500.0, 2e-6, 2e3
POINTS = [100j, 1e3 + 3e3j, 2e4j, -50 + 7e3j]
#: at DC L1 is a short and the capacitors are open: nodes 2 and 3 see R1 || R2, node 4 sees nothing of them
DC = R1 * R2 / (R1 + R2)


def nodal_impedances(s: complex) -> np.ndarray:
    """Z = Y^-1 over nodes 2, 3, 4 (s != 0): Z[a, b] is v(a) per unit current injected at b."""
    yl = 1 / (s * L1)
    Y = np.array(
        [
            [1 / R1 + s * C1 + yl, -yl, 0],
            [-yl, yl + 1 / R2 + s * C2, -s * C2],
            [0, -s * C2, s * C2 + 1 / R3],
        ],
        dtype=complex,
    )
    return np.linalg.inv(Y)


@pytest.fixture(scope="module")
def ladder():
    return netc.parse(LADDER)


def test_driving_point_impedance_is_the_nodal_solve(ladder):
    z = netc.impedance(ladder, "3")
    assert (z.input, z.output, z.symbol) == ("I(3,0)", "V(3,0)", "Z")
    assert z.dc_gain == pytest.approx(DC, rel=1e-12)
    for s in POINTS:
        assert z(s) == pytest.approx(nodal_impedances(s)[1, 1], rel=1e-9)


def test_admittance_is_the_inverse_of_the_nodal_impedance(ladder):
    y = netc.admittance(ladder, "2")
    assert (y.input, y.output, y.symbol) == ("V(2,0)", "I(2,0)", "Y")
    assert y.dc_gain == pytest.approx(1 / DC, rel=1e-12)
    for s in POINTS:
        assert y(s) == pytest.approx(1 / nodal_impedances(s)[0, 0], rel=1e-9)


def test_admittance_between_two_nodes(ladder):
    # a unit current in at 2 and out at 4: v(2) - v(4) = (Z22 - Z24) - (Z42 - Z44)
    y = netc.admittance(ladder, "2", "4")
    for s in POINTS:
        Z = nodal_impedances(s)
        assert y(s) == pytest.approx(1 / (Z[0, 0] - Z[0, 2] - Z[2, 0] + Z[2, 2]), rel=1e-9)


def test_transfer_impedance_is_the_off_diagonal_of_the_nodal_solve(ladder):
    z = netc.transfer_impedance(ladder, ("2", "0"), ("4", "0"))
    assert (z.input, z.output) == ("I(2,0)", "V(4,0)")
    assert z.dc_gain == pytest.approx(0, abs=1e-9)
    for s in POINTS:
        assert z(s) == pytest.approx(nodal_impedances(s)[2, 0], rel=1e-9)
    # a port between two nodes senses v(3) - v(4)
    z = netc.transfer_impedance(ladder, ("2", "0"), ("3", "4"))
    for s in POINTS:
        Z = nodal_impedances(s)
        assert z(s) == pytest.approx(Z[1, 0] - Z[2, 0], rel=1e-9)


def test_impedances_take_a_held_compilation(ladder):
    held = netc.compilation(ladder)
    assert netc.impedance(held, "3")(100j) == pytest.approx(nodal_impedances(100j)[1, 1], rel=1e-9)


def test_impedance_errors_name_the_argument_at_fault(ladder):
    # a node the circuit lacks is an error about the call, not the netlist: it names the argument and
    # carries no position (it was put at FILE:1:1, which the CLI then printed as if the netlist were wrong)
    with pytest.raises(netc.ArgumentError) as caught:
        netc.transfer_impedance(ladder, ("2", "0"), ("9", "0"))
    assert isinstance(caught.value, netc.CircuitError)
    assert (caught.value.argument, caught.value.value) == ("port_out", "9")
    (d,) = caught.value.diagnostics
    assert d.span is None and d.message == "there is no node '9'"
    with pytest.raises(netc.CircuitError, match="is zero .a short.: no admittance"):
        netc.admittance(netc.parse("short\nR1 1 0 1\nV1 1 0 0\n"), "1")
