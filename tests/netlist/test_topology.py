"""The circuit graph and the topology checks: ground, connectivity, source loops and cutsets, references."""

import pytest

import netc
from netc.netlist.topology import build_graph, dc_floating_nodes


def errors(body):
    with pytest.raises(netc.NetlistError) as caught:
        netc.parse("t\n" + body)
    return [(d.span.line if d.span else None, d.message) for d in caught.value.errors]


def test_graph_is_a_multigraph_keyed_by_element_name_with_parallel_elements():
    ckt = netc.parse(
        "t\nV1 1 0 1\nR1 1 2 1k\nR2 1 2 2k\nC1 2 0 1u\nE1 3 0 2 0 2\nR3 3 0 1\nK1 L1 L2 0.5\nL1 2 0 1m\nL2 3 0 1m\n"
    )
    graph = build_graph(ckt)
    assert sorted(key for _, _, key in graph.edges(keys=True)) == [
        "C1",
        "E1",
        "E1:in",
        "L1",
        "L2",
        "R1",
        "R2",
        "R3",
        "V1",
    ]
    assert graph.number_of_edges("1", "2") == 2
    assert graph.edges["1", "2", "R2"]["element"].resistance == 2000.0
    assert graph.edges["3", "0", "E1"]["role"] == "voltage" and graph.edges["2", "0", "E1:in"]["role"] == "sense"


def test_empty_netlist_is_an_error_at_the_top():
    assert errors("* nothing\n") == [(1, "the netlist has no elements")]


def test_circuit_without_ground_is_an_error():
    assert errors("V1 1 2 1\nR1 1 2 1k\n") == [(2, "no element connects to ground (node 0)")]


def test_part_not_connected_to_ground_is_an_error_naming_its_nodes():
    found = errors("V1 1 0 1\nR1 1 0 1k\nR2 5 6 1k\nC2 6 5 1u\n")
    assert found == [(4, "nodes 5, 6 are not connected to ground")]


def test_parallel_voltage_sources_form_a_loop():
    assert errors("V1 1 0 1\nV2 1 0 2\nR1 1 0 1\n") == [
        (3, "V1 and V2 form a loop of voltage sources; remove one or add a series resistance")
    ]


def test_loop_through_several_voltage_defined_branches_names_them_all():
    [(line, message)] = errors("V1 1 0 1\nE1 2 1 1 0 2\nR1 2 0 1\nH1 2 0 V1 5\n")
    assert line == 5 and message.startswith("V1, E1 and H1 form a loop of branches that each fix a voltage")


def test_source_shorted_onto_itself_is_an_error():
    assert errors("V1 1 1 1\nR1 1 0 1\n") == [(2, "V1 is shorted onto itself: both its nodes are '1'")]


def test_ideal_opamp_inputs_in_parallel_with_a_source_form_a_loop():
    [(line, message)] = errors("V1 1 0 1\nR1 1 0 1\nE1 3 0 opamp 1 0\nR2 3 0 1\n")
    assert line == 4 and "V1 and the inputs of E1 form a loop" in message


def test_ideal_opamp_with_both_inputs_on_one_node_is_an_error():
    [(line, message)] = errors("V1 1 0 1\nR1 1 0 1\nE1 3 0 opamp 1 1\nR2 3 0 1\n")
    assert line == 4 and "both inputs of the ideal op-amp" in message


def test_current_sources_in_series_cut_a_node_off():
    found = errors("I1 0 1 1m\nI2 1 0 1m\nR1 1 0 1k\n".replace("R1 1 0 1k", "R1 2 0 1k\nI3 2 0 1"))
    assert (2, "node 1 reaches the rest of the circuit only through I1 and I2, which fix their currents: "
               "the voltage there is undefined") in found  # fmt: skip


def test_node_reached_only_through_a_sensing_input_is_cut_off():
    [(line, message)] = errors("V1 1 0 1\nR1 1 0 1\nE1 2 0 5 0 10\nR2 2 0 1\n")
    assert line == 4 and message.startswith(
        "node 5 reaches the rest of the circuit only through the sensing input of E1"
    )


def test_current_source_into_a_capacitor_is_topologically_fine():
    ckt = netc.parse("t\nI1 0 1 1m\nC1 1 0 1u\n")
    assert ckt.warnings == () and dc_floating_nodes(ckt) == [["1"]]


def test_ideal_opamp_inverting_amplifier_passes():
    ckt = netc.parse("t\nV1 in 0 1\nR1 in inv 1k\nR2 inv out 10k\nE1 out 0 opamp 0 inv\n")
    assert ckt.warnings == () and dc_floating_nodes(ckt) == []


def test_dangling_resistor_end_is_warned_but_a_source_output_is_not():
    ckt = netc.parse("t\nV1 1 0 1\nR1 1 0 1k\nR2 1 7 1k\nH1 8 0 V1 10\n")
    [warning] = ckt.warnings
    assert (warning.span.line, warning.message) == (4, "node '7' has only one connection (R2)")


def test_element_on_one_node_is_warned():
    [warning] = netc.parse("t\nV1 1 0 1\nR1 1 0 1k\nR2 1 1 1k\n").warnings
    assert warning.span.line == 4 and "both terminals on node '1'" in warning.message


@pytest.mark.parametrize(
    "card, message",
    [
        ("F1 2 0 R1 2", "F1: the controlling source 'R1' is a resistor"),
        ("H1 2 0 Vnone 2", "H1: the controlling source 'Vnone' names no element"),
        ("F1 2 0 I9 2", "F1: the controlling source 'I9' is a current source"),
    ],
)
def test_current_controlled_source_must_sense_a_voltage_source(card, message):
    found = errors(f"V1 1 0 1\nR1 1 0 1\nI9 0 2 1\n{card}\nR2 2 0 1\n")
    assert (5, message) in [(line, m.split(";")[0]) for line, m in found] or any(
        m.startswith(message) for _, m in found
    )


@pytest.mark.parametrize(
    "card, message",
    [
        ("K1 L1 R1 0.5", "K1: 'R1' is a resistor; K couples two inductors"),
        ("K1 L1 Lx 0.5", "K1: 'Lx' names no element; K couples two inductors"),
        ("K1 L1 l1 0.5", "K1: couples L1 with itself"),
    ],
)
def test_coupling_must_join_two_inductors(card, message):
    assert (6, message) in errors(f"V1 1 0 1\nR1 1 0 1\nL1 1 2 1m\nL2 2 0 1m\n{card}\n")


@pytest.mark.parametrize("k", ["1.5", "-1.01"])
def test_coupling_above_one_in_size_is_accepted_as_ngspice_accepts_it_with_a_warning(k):
    # ngspice 39: "The Inductive System consisting of l1 l2 k1 is not positive definite |k1| > 1", then simulates
    ckt = netc.parse(f"t\nV1 1 0 1\nR1 1 2 1\nL1 2 0 1m\nL2 3 0 1m\nR2 3 0 1\nK1 L1 L2 {k}\n")
    [found] = ckt.warnings
    assert (found.span.line, found.span.column) == (7, 1)
    assert found.message.startswith(
        f"K1: the inductance matrix of L1, L2 is not positive definite (|K1| = {k.lstrip('-')} > 1)"
    )


def test_negative_and_unit_coupling_are_accepted():
    for k in ("-0.5", "1"):
        assert netc.parse(f"t\nV1 1 0 1\nR1 1 2 1\nL1 2 0 1m\nL2 3 0 1m\nR2 3 0 1\nK1 L1 L2 {k}\n").warnings == ()


def test_dc_floating_nodes_groups_nodes_without_a_dc_path():
    ckt = netc.parse("t\nV1 1 0 1\nC1 1 2 1u\nC2 2 3 1u\nR1 3 0 1k\nC3 1 4 1u\nC4 4 5 1u\nR2 4 5 1k\nC5 5 0 1u\n")
    assert dc_floating_nodes(ckt) == [["2"], ["4", "5"]]


def test_dc_floating_nodes_counts_inductors_and_sources_as_paths():
    ckt = netc.parse("t\nI1 0 1 1\nL1 1 2 1m\nR1 2 0 1\nE1 3 0 1 0 2\nC1 3 4 1u\nG1 0 4 1 0 1m\nC2 4 0 1n\n")
    assert dc_floating_nodes(ckt) == [["4"]]


def test_long_node_lists_are_shortened():
    chain = "".join(f"R{k} n{k} n{k + 1} 1\n" for k in range(20))
    [(_, message)] = errors("V1 1 0 1\nR0 1 0 1\n" + chain.replace("R0 ", "Ra "))
    assert message.startswith("nodes n0, n1, n2") and "and 13 more" in message


def test_reference_and_topology_errors_are_reported_together():
    found = errors("V1 1 0 1\nV2 1 0 2\nR1 1 0 1\nF1 2 0 R1 2\nR2 2 0 1\n")
    assert [line for line, _ in found] == [5, 3]
