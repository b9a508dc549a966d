"""Properties: generated cards parse back to what they were made from; no text makes the front end crash."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

import netc
from netc.netlist.diagnostics import NetlistError

SCALES = {"": 0, "t": 12, "g": 9, "meg": 6, "k": 3, "m": -3, "u": -6, "n": -9, "p": -12, "f": -15}
mantissa = st.builds(lambda whole, frac: f"{whole}.{frac}" if frac else str(whole),
                     st.integers(1, 999), st.sampled_from(["", "5", "25", "001"]))  # fmt: skip


@st.composite
def spice_value(draw):
    """A value written one of the ways SPICE allows, and the number it stands for."""
    text = draw(mantissa)
    style = draw(st.sampled_from(["scale", "exponent", "fortran", "braces", "quotes", "unit"]))
    scale = draw(st.sampled_from(sorted(SCALES)))
    case = draw(st.sampled_from([str.lower, str.upper]))
    exponent = draw(st.integers(-15, 12))
    if style == "scale":
        return text + case(scale), float(f"{text}e{SCALES[scale]}")
    if style == "exponent":
        return f"{text}e{exponent}", float(f"{text}e{exponent}")
    if style == "fortran":
        return f"{text}d{abs(exponent)}", float(f"{text}e{abs(exponent)}")
    if style == "unit":
        return f"{text}{case(scale)}Hz", float(f"{text}e{SCALES[scale]}")
    written = f"{text}{scale}*10" if style == "braces" else f"{text}{scale}/4"
    expected = float(f"{text}e{SCALES[scale]}") * (10 if style == "braces" else 0.25)
    return ("{" + written + "}" if style == "braces" else f"'{written}'"), expected


@st.composite
def node_name(draw):
    return draw(st.one_of(st.integers(1, 99).map(str), st.from_regex(r"[a-zA-Z_][a-zA-Z0-9_.]{0,6}", fullmatch=True)))


CARDS = {
    "R": ("R", "resistance"), "C": ("C", "capacitance"), "L": ("L", "inductance"),
    "V": ("V", "dc"), "I": ("I", "dc"), "G": ("G", "transconductance"), "E": ("E", "gain"),
}  # fmt: skip


@given(st.sampled_from(sorted(CARDS)), st.integers(0, 999), node_name(), spice_value())
def test_generated_card_parses_back_to_its_value(kind, number, node, value):
    text, expected = value
    letter, field = CARDS[kind]
    node = "x" + node  # never ground
    if kind in "EG":
        card = f"{letter}{number} {node} 0 a 0 {text}"
    else:
        card = f"{letter}{number} {node} a {text}"
    body = f"t\nVa a 0 1\nRa a 0 1\nRb {node} 0 1\n{card}\n"
    ckt = netc.parse(body)
    element = ckt.element(f"{letter}{number}")
    assert getattr(element, field) == pytest.approx(expected, rel=1e-12)
    assert element.span.line == 5


@given(st.integers(0, 999), node_name(), node_name(), spice_value())
def test_generated_subcircuit_parameter_reaches_its_element(number, outer, inner, value):
    text, expected = value
    if text[0] not in "{'" and "d" in text.lower():
        return  # numparam reads no Fortran exponent in parameters
    body = (f"t\n.subckt blk p params: val=1\nR1 p {inner}x 1\nC1 {inner}x 0 {{val}}\n.ends\n"
            f"Va n{outer} 0 1\nX{number} n{outer} blk val={text}\n")  # fmt: skip
    ckt = netc.parse(body)
    assert ckt.element(f"X{number}.C1").capacitance == pytest.approx(expected, rel=1e-12)
    assert f"X{number}.{inner}x" in ckt.nodes


FRAGMENTS = [
    "R1", "C2", "L1", "V1", "I1", "E1", "F1", "G1", "H1", "K1", "X1", "D1", "Q1", "1", "0", "gnd", "a", "b", "1k",
    "{", "}", "(", ")", "'", '"', "=", ",", ";", "$", "//", "*", "+", "\n", "\n+", " ", "\t", "\r", "\x00", "\u00b5",
    "\u03a9", ".subckt", ".ends", ".param", "a={b}", "b={a}", "params:", ".include", ".lib", ".endl", ".tran",
    ".ac", "dec", ".dc", ".op", ".ic", "v(1)=1", ".print", "v(1)", "i(V1)", ".options", ".end", ".control",
    ".endc", ".title", "opamp", "DC", "AC", "SIN(", "PULSE", "PWL", "1e999", "{1/0}", "{sqrt(-1)}", "4k7", "10M",
    "1F", "1d-3", "{" * 30, ")" * 5, "__import__", ".func", ".model",
]  # fmt: skip


@given(st.lists(st.sampled_from(FRAGMENTS), max_size=60).map(" ".join))
def test_fragment_soup_raises_only_netlist_errors(text):
    try:
        netc.parse(text, sandbox="/nonexistent-netc-sandbox")
    except NetlistError:
        pass


@given(st.text(max_size=300))
def test_arbitrary_text_raises_only_netlist_errors(text):
    try:
        netc.parse(text, sandbox="/nonexistent-netc-sandbox")
    except NetlistError:
        pass


@given(st.lists(st.sampled_from(["V1 1 0 1", "R1 1 2 1k", "C1 2 0 1u", "L1 2 3 1m", "R2 3 0 1", "I1 0 3 1m",
                                 "E1 4 0 2 0 2", "R4 4 0 1", "K1 L1 L1 0.5", "F1 5 0 V1 2", "R5 5 0 1"]),
                max_size=12).map(lambda cards: "t\n" + "\n".join(cards)))  # fmt: skip
def test_any_mix_of_valid_cards_either_parses_or_is_rejected_cleanly(text):
    try:
        ckt = netc.parse(text)
    except NetlistError as exc:
        assert exc.errors and all(d.message for d in exc.errors)
    else:
        assert all(e.span is not None for e in ckt.elements)
