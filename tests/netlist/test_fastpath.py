"""The fast path for plain cards builds exactly what the grammar builds, or steps aside."""

from hypothesis import given
from hypothesis import strategies as st

from netlist.fastpath import fast_element, fast_elements
from netlist.preprocess import Card
from netlist.syntax import parse_card

KEYWORDS = ["dc", "AC", "opamp", "OPAMP", "sin", "pulse", "params:", "uic", "pwl", "exp", "am", "sffm"]
node = st.one_of(
    st.sampled_from(["0", "1", "in", "out", "gnd", "10k", "-1", "+a", ".x", "n.1", "a:b", "@", "X1.m"] + KEYWORDS),
    st.text("abcxyz0123456789_.+-:", min_size=1, max_size=5),
)
value = st.one_of(
    st.sampled_from(["1", "1k", "2.2K", "1meg", "1MEG", "10m", "1f", "3u", "4n", "5p", "1t", "7g", "1e3", "-2e-3",
                     ".5", "5.", "+2", "1e", "1d3", "1D-3", "4k7", "1kOhm", "10uF", "1mil", "1e999", "1k-2",
                     "rval", "x1", "1\u00b5", "{1}"]),  # fmt: skip
    st.text("0123456789.+-eEkKmMuUnNpPfFgGtTdD", min_size=1, max_size=6),
)
name = st.builds(lambda letter, rest: letter + rest, st.sampled_from("rRcClLvViIeEgGfFhHkK"),
                 st.text("0123456789abc_", max_size=3))  # fmt: skip


ARITY = {"r": 2, "c": 2, "l": 2, "v": 2, "i": 2, "k": 2, "e": 4, "g": 4, "f": 3, "h": 3}


@st.composite
def plain_card(draw):
    first = draw(name)
    count = draw(st.one_of(st.just(ARITY[first[0].lower()]), st.integers(1, 5)))
    words = [first] + [draw(node) for _ in range(count)] + [draw(value)]
    return " ".join(words)


@st.composite
def source_card(draw):
    """``V1 n+ n- [[DC] value] [AC magnitude [phase]]`` and near misses: keywords as nodes, parts missing or extra."""
    words = [draw(st.sampled_from(["V1", "vin", "I2", "iS"]))] + [draw(node) for _ in range(2)]
    if draw(st.booleans()):
        words += [draw(st.sampled_from(["DC", "dc", ""]))] + [draw(value)]
    if draw(st.booleans()):
        words += [draw(st.sampled_from(["AC", "ac", "Ac", "DC"]))] + [draw(value) for _ in range(draw(st.integers(0, 3)))]
    return " ".join(word for word in words if word)


def grammar_record(text):
    diagnostics = []
    try:
        record = parse_card(Card(text, "f.cir", 1, 1), diagnostics)
    except Exception as exc:  # noqa: BLE001 - compared below
        return type(exc), diagnostics
    return record, diagnostics


@given(st.one_of(plain_card(), source_card()))
def test_fast_path_agrees_with_the_grammar_whenever_it_answers(text):
    fast = fast_element(Card(text, "f.cir", 1, 1))
    if fast is not None:
        record, diagnostics = grammar_record(text)
        assert record == fast
        assert diagnostics == []


@given(st.lists(st.one_of(plain_card(), source_card(), st.sampled_from(["R1 1 2 10m", "C1 1 0 10m", "C2 1 0 1f", "H1 o 0 V1 1k", "I1 0 a 1k"])),
                max_size=8))  # fmt: skip
def test_a_batch_reads_each_card_as_the_card_alone(texts):
    """Values read once per batch (``10m`` is a trap on R, not on C; ``1k`` is a resistance or a transresistance) change nothing."""
    cards = [Card(text, "f.cir", k + 2, 1) for k, text in enumerate(texts)]
    assert fast_elements(cards) == [fast_element(card) for card in cards]


def test_fast_path_takes_the_common_cards():
    for text in ["R1 1 2 1k", "C1 a 0 10n", "L1 a b 1m", "V1 in 0 5", "I1 0 a 1m", "E1 o 0 a b 10",
                 "G1 o 0 a b 1m", "F1 o 0 V1 2", "H1 o 0 V1 1k", "K1 L1 L2 0.9", "R2 dc ac 1", "V1 1 0 DC 5",
                 "V1 1 0 DC 0 AC 1", "I1 0 a AC 1m -90", "V2 dc ac 2 ac 1"]:  # fmt: skip
        assert fast_element(Card(text, "f.cir", 1, 1)) == grammar_record(text)[0], text


def test_fast_path_steps_aside_for_anything_with_a_warning_or_syntax():
    for text in ["R1 1 2 10M", "C1 1 0 1F", "R1 1 2 4k7", "R1 1 2 {1k}", "C1 1 0 1u IC=1", "V1 1 0 AC",
                 "V1 1 0 DC 0 AC 1 PULSE(0 1 0 1n 1n 1 2)", "V1 1 0 AC 1 DC 0", "V1 1 0 DC 1k7",
                 "E1 1 0 opamp 2 3", "R1 1 2 rval", "R1 1 2 1d3", "R1 1 2 1e999", "X1 a b s", "R1 1 2"]:  # fmt: skip
        assert fast_element(Card(text, "f.cir", 1, 1)) is None, text
