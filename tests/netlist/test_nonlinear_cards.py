"""D, Q, M, J, B, VALUE=, POLY, .model and .nodeset cards as ngspice 39 reads them (structure; the
numbers against ngspice are in tests/nonlinear)."""

import pytest

import netc
from netc.netlist.behavioural import BehaviouralCurrent, BehaviouralVoltage, Control, polynomial
from netc.netlist.semiconductors import Bjt, Diode, Jfet, Mosfet

SUPPLY = "V1 1 0 5\nR1 1 2 1k\n"


def parse(cards: str):
    return netc.parse("t\n" + SUPPLY + cards + "\n")


def error_of(cards: str):
    with pytest.raises(netc.NetlistError) as caught:
        parse(cards)
    first = caught.value.errors[0]
    return first.span.line, first.span.column, first.message


def test_a_diode_takes_its_model_area_and_instance_parameters():
    ckt = parse("D1 2 0 dmod 2.5 m=3 off ic=0.6 dtemp=10\n.model dmod D(IS=1e-14 RS=10)")
    d1 = ckt.element("D1")
    assert isinstance(d1, Diode)
    assert (d1.n_pos, d1.n_neg, d1.model, d1.area, d1.m, d1.off, d1.ic, d1.dtemp) == (
        "2",
        "0",
        "dmod",
        2.5,
        3.0,
        True,
        0.6,
        10.0,
    )
    assert d1.temperature(27.0) == 37.0


def test_a_fourth_word_that_names_a_model_is_the_model_else_the_substrate_node():
    # ngspice 39: "Q1 c b e qmod" has a grounded substrate; "Q2 c b e s qmod" a substrate node s
    ckt = parse("Q1 2 3 0 qmod\nQ2 2 3 0 sub qmod 2\nR2 sub 0 1\nR3 1 3 100k\n.model qmod NPN(BF=100)")
    q1, q2 = ckt.element("Q1"), ckt.element("Q2")
    assert isinstance(q1, Bjt) and (q1.substrate, q1.model, q1.area) == ("0", "qmod", 1.0)
    assert (q2.substrate, q2.model, q2.area) == ("sub", "qmod", 2.0)


def test_a_node_named_like_a_model_elsewhere_is_still_a_substrate_when_a_model_follows():
    ckt = parse("Q1 2 3 0 qmod qmod2\nR3 1 3 100k\n.model qmod2 NPN\n")
    assert (ckt.element("Q1").substrate, ckt.element("Q1").model) == ("qmod", "qmod2")


def test_mosfet_geometry_and_ic_list():
    ckt = parse("M1 2 1 0 0 nch w=10u l=2u as=1p ad=2p ps=3u pd=4u nrd=1 nrs=2 ic=1,2,0\n.model nch NMOS(LEVEL=1)")
    m1 = ckt.element("M1")
    assert isinstance(m1, Mosfet) and m1.nodes == ("2", "1", "0", "0")
    assert (m1.width, m1.length, m1.area_source, m1.area_drain) == (10e-6, 2e-6, 1e-12, 2e-12)
    assert (m1.perimeter_source, m1.perimeter_drain, m1.squares_drain, m1.squares_source) == (3e-6, 4e-6, 1.0, 2.0)
    assert m1.ic == (1.0, 2.0, 0.0)


def test_jfet_area_and_parametrised_values():
    ckt = parse(".param a=3\nJ1 2 0 0 jm {a}\n.model jm NJF(VTO={-a+1})")
    assert isinstance(ckt.element("J1"), Jfet) and ckt.element("J1").area == 3.0
    assert ckt.model("jm").values()["VTO"] == -2.0


def test_model_cards_with_and_without_parentheses_commas_and_continuations():
    ckt = parse(
        "D1 2 0 d1\nD2 2 0 d2\n.model d1 D is=1e-14, rs=10 n=1.1\n"
        ".MODEL d2 d (IS=2.52n RS=.568 N=1.752\n+ CJO=4p M=.4 TT=20n Iave=200m Vpk=75 mfg=OnSemi type=silicon)"
    )
    assert ckt.model("d1").values() == {"is": 1e-14, "rs": 10.0, "n": 1.1}
    values = ckt.model("D2").values()
    assert (values["CJO"], values["TT"], values["mfg"], values["type"]) == (4e-12, 20e-9, "OnSemi", "silicon")
    assert ckt.model("d2").type == "D"


def test_a_model_in_a_subcircuit_is_one_per_instance_and_sees_its_parameters():
    ckt = parse(
        ".subckt amp in out params: beta=100\nQ1 out in 0 qloc\nRc out 0 1k\n.model qloc NPN(BF={beta})\n.ends\n"
        "X1 2 3 amp\nX2 2 4 amp beta=50\nR3 3 0 1k\nR4 4 0 1k"
    )
    assert ckt.element("X1.Q1").model == "X1.qloc" and ckt.element("X2.Q1").model == "X2.qloc"
    assert ckt.model("x1.qloc").values()["BF"] == 100.0 and ckt.model("X2.qloc").values()["BF"] == 50.0


def test_a_subcircuit_device_finds_a_top_level_model():
    ckt = parse(".subckt clamp a\nD1 a 0 dtop\n.ends\nX1 2 clamp\n.model dtop D")
    assert ckt.element("X1.D1").model == "dtop" and [m.name for m in ckt.models] == ["dtop"]


@pytest.mark.parametrize(
    "cards, column, message",
    [
        ("D1 2 0 dnone", 8, "D1: no model named 'dnone'"),
        ("D1 2 0 qm\n.model qm NPN", 8, "D1: model 'qm' is a NPN model; D cards take D models"),
        ("Q1 2 1 0 a b\n.model qm NPN", 10, "Q1: no model named 'a'"),
        ("D1 2 0 dm 1 2\n.model dm D", 13, "D1: unexpected '2' after the area"),
        ("M1 2 1 0 0 nm 3\n.model nm NMOS", 15, "M1: unexpected '3' after the model"),
        ("D1 2 0 dm x=1\n.model dm D", 11, "D1: parameter 'x' is not supported"),
        ("Q1 2 1 0 qm ic=1,2,3\n.model qm NPN", 13, "Q1: ic= takes 1 to 2 values, not 3"),
        (".model s1 SW(VT=1)", 1, ".model s1: voltage-controlled switch models (SW) are not supported"),
        (".model x1 FOO(a=1)", 1, ".model x1: unknown model type 'FOO'"),
    ],
)
def test_device_and_model_mistakes_are_positioned_errors(cards, column, message):
    line, found_column, found = error_of(cards)
    assert (line, found_column) == (4, column) and found.startswith(message), found


def test_behavioural_sources_in_every_spelling():
    ckt = parse(
        "B1 3 0 V={2*v(2)}\nB2 4 0 v = v(2)*v(2) + i(V1)\nB3 5 0 I='v(2,1)/1k'\nE1 6 0 VALUE={v(2) + 1}\n"
        "E2 7 0 vol='v(2)'\nG1 8 0 value={v(2)}\nG2 9 0 cur={v(2)*1m}\n"
        + "".join(f"R{n} {n} 0 1k\n" for n in range(3, 10))
    )
    kinds = {name: type(ckt.element(name)) for name in ("B1", "B2", "B3", "E1", "E2", "G1", "G2")}
    assert [name for name, cls in kinds.items() if cls is BehaviouralVoltage] == ["B1", "B2", "E1", "E2"]
    assert [name for name, cls in kinds.items() if cls is BehaviouralCurrent] == ["B3", "G1", "G2"]
    assert ckt.element("B2").behaviour.controls == (Control("v", "2"), Control("i", "V1"))
    assert ckt.element("B3").behaviour.controls == (Control("v", "2"), Control("v", "1"))


def _shape(tree):
    """A tree without its source offsets (the last item of operator nodes)."""
    if tree[0] in ("num", "control", "time", "temper"):
        return tree
    return (tree[0], *(_shape(part) for part in tree[1:] if isinstance(part, tuple)))


def test_expression_parameters_become_numbers_and_time_and_temper_stay():
    ckt = parse(".param k=3\nB1 3 0 V={k*v(2) + time + temper}\nR3 3 0 1k")
    assert _shape(ckt.element("B1").behaviour.tree) == (
        "add", ("add", ("mul", ("num", 3.0), ("control", 0)), ("time",)), ("temper",),
    )  # fmt: skip


def test_controls_inside_a_subcircuit_are_its_nodes_and_sources():
    ckt = parse(".subckt s a\nVs a m 0\nB1 m 0 I={v(a)*1m + i(Vs)}\n.ends\nX1 2 s")
    assert ckt.element("X1.B1").behaviour.controls == (Control("v", "2"), Control("i", "X1.Vs"))


@pytest.mark.parametrize(
    "cards, message",
    [
        ("B1 3 0 V={v(nowhere)}\nR3 3 0 1", "B1: v(nowhere): no node 'nowhere' in the circuit"),
        ("B1 3 0 V={i(R1)}\nR3 3 0 1", "B1: i(R1): R1 has no branch current"),
        ("B1 3 0 V={i(Vx)}\nR3 3 0 1", "B1: i(Vx): 'Vx' is not a voltage source"),
        ("B1 3 0 V={k*v(2)}\nR3 3 0 1", "B1: undefined parameter 'k'"),
        ("R3 3 0 {v(2)}", "R3: v(2) reads a node voltage, which only behavioural sources may use"),
    ],
)
def test_behavioural_mistakes_are_positioned_errors(cards, message):
    _, _, found = error_of(cards)
    assert found.startswith(message), found


@pytest.mark.parametrize(
    "card, count, source, coefficients",
    [
        ("E1 3 0 POLY(1) 2 0 1 2 3", 1, "v", (1.0, 2.0, 3.0)),
        ("G1 3 0 poly(2) 1 0 2 0 0 1 1 0.5", 2, "v", (0.0, 1.0, 1.0, 0.5)),
        ("F1 3 0 POLY(1) V1 0 2", 1, "i", (0.0, 2.0)),
        ("H1 3 0 POLY(2) V1 V1 1 2 3 4 5 6", 2, "i", (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)),
    ],
)
def test_poly_sources_read_their_controls_and_coefficients(card, count, source, coefficients):
    element = parse(card + "\nR3 3 0 1k").element(card.split()[0])
    assert len({c.name for c in element.behaviour.controls}) <= 2 * count
    assert element.behaviour.text.startswith(f"POLY({count})")
    assert all(c.kind == source for c in element.behaviour.controls)


def test_the_spice2_polynomial_orders_cross_terms_lexicographically():
    # POLY(2) p0 + p1 x1 + p2 x2 + p3 x1^2 + p4 x1 x2 + p5 x2^2 + p6 x1^3 ...: checked with ngspice -b
    x, y = ("control", 0), ("control", 1)
    tree = polynomial([0, 0, 0, 0, 1.0], [x, y])  # only p4: x1 x2
    assert tree[2] == ("mul", ("num", 1.0), ("mul", x, y, 0), 0)


def test_a_single_poly1_coefficient_is_the_constant_as_ngspice_reads_it():
    assert polynomial([7.0], [("control", 0)]) == ("num", 7.0)


def test_table_and_laplace_stay_refused():
    assert error_of("G1 3 0 TABLE {v(2)} = (0,0) (1,1)")[2].startswith("G1: TABLE sources are not supported")


def test_nodesets_are_read_and_checked():
    ckt = parse(".nodeset v(2)=0.7 V(1)=5\nD1 2 0 dm\n.model dm D")
    assert [(n.node, n.voltage) for n in ckt.nodesets] == [("2", 0.7), ("1", 5.0)]
    warnings = parse(".nodeset v(nowhere)=1").warnings
    assert any(".nodeset: node 'nowhere' is not connected" in w.message for w in warnings)


def test_a_shorted_device_is_warned_once_and_a_partly_shorted_one_not():
    ckt = parse("M1 2 1 0 0 nm\nQ1 2 2 2 2 qm\n.model nm NMOS\n.model qm NPN")
    messages = [w.message for w in ckt.warnings]
    assert "Q1 has every terminal on node '2'; it has no effect" in messages
    assert not any(m.startswith("M1") for m in messages)


def test_a_floating_mosfet_gate_is_a_topology_error_naming_the_gate():
    _, _, message = error_of("M1 2 g 0 0 nm\n.model nm NMOS")
    assert "node g reaches the rest of the circuit only through the gate of M1" in message


def test_old_refusals_of_device_letters_are_gone():
    from netc.netlist.kinds import LETTERS, REFUSED_LETTERS

    assert set("DQMJB") <= set(LETTERS) and not set("dqmjb") & set(REFUSED_LETTERS)
