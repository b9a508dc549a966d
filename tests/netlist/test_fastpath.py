"""The fast path for plain cards builds exactly what the grammar builds, or steps aside."""

import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from netc.netlist.diagnostics import Span
from netc.netlist.fastpath import fast_element, fast_elements
from netc.netlist.preprocess import Card
from netc.netlist.syntax import parse_card

KEYWORDS = [
    "dc",
    "AC",
    "opamp",
    "OPAMP",
    "sin",
    "pulse",
    "params:",
    "uic",
    "pwl",
    "exp",
    "am",
    "sffm",
    "poly",
    "and",
    "Table",
]
node = st.one_of(
    st.sampled_from(["0", "1", "in", "out", "gnd", "10k", "-1", "+a", ".x", "n.1", "a:b", "@", "X1.m"] + KEYWORDS),
    st.text("abcxyz0123456789_.+-:", min_size=1, max_size=5),
)
value = st.one_of(
    st.sampled_from(
        [
            "1",
            "1k",
            "2.2K",
            "1meg",
            "1MEG",
            "10m",
            "1f",
            "3u",
            "4n",
            "5p",
            "1t",
            "7g",
            "1e3",
            "-2e-3",
            ".5",
            "5.",
            "+2",
            "1e",
            "1d3",
            "1D-3",
            "4k7",
            "1kOhm",
            "10uF",
            "1mil",
            "1e999",
            "1k-2",
            "rval",
            "x1",
            "1\u00b5",
            "{1}",
        ]
    ),  # fmt: skip
    st.text("0123456789.+-eEkKmMuUnNpPfFgGtTdD", min_size=1, max_size=6),
)
number = st.one_of(st.sampled_from(["0", "1", "-1", "2.5", "1u", "10m", "1k", "1meg", "1e3", "1e+08", ".5"]), value)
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
        words += [draw(st.sampled_from(["AC", "ac", "Ac", "DC"]))] + [
            draw(value) for _ in range(draw(st.integers(0, 3)))
        ]
    return " ".join(word for word in words if word)


@st.composite
def waveform_card(draw):
    """A source ending in ``PULSE(...)`` and near misses: odd spellings, commas, named values, wrong counts, more parts."""
    words = draw(source_card()).split()[: draw(st.sampled_from([3, 3, 9, 2]))]
    kind = draw(st.sampled_from(["PULSE", "pulse", "Pulse", "SIN", "sin", "EXP", "Exp", "PWL", "pwl", "SFFM", "am"]))
    opener = draw(st.sampled_from(["(", "(", "(", " (", "( ", " "]))
    args = [draw(number) for _ in range(draw(st.one_of(st.integers(2, 6), st.integers(0, 9))))]
    args += draw(st.sampled_from([[], [], [], ["r=1"], ["td=0", "r=0"], ["x=1"]]))
    separator = draw(st.sampled_from([" ", " ", "  ", ",", ", "]))
    closer = "" if opener == " " else draw(st.sampled_from([")", ")", ")", " )", ""]))
    after = draw(st.sampled_from(["", "", "", " DC 1", " AC 1", " PULSE(0 1)"]))
    return " ".join(words) + " " + kind + opener + separator.join(args) + closer + after


SIGNALS = ["v(out)", "V(n2)", "v(1,0)", "v(a,b)", "i(V1)", "I(vin)", "i(a,b)", "v( a )", "v(a, b)", "v(a", "x(a)",
           "v(opamp)", "v(dc)", "v(params:)", "v()", "tran", "AC", "dc", "all", "5", "{1}", "'x'", "v(a)(b)"]  # fmt: skip


@st.composite
def directive_card(draw):
    """``.ac``, ``.tran`` and ``.save``/``.print``/``.probe`` and near misses: spellings, counts, keywords, traps."""
    kind = draw(st.sampled_from(["ac", "tran", "outputs"]))
    if kind == "ac":
        head = draw(st.sampled_from([".ac", ".AC", ".Ac", ".acx", ".ac(", ".dc"]))
        words = [draw(st.sampled_from(["dec", "DEC", "oct", "lin", "Lin", "log", "1", "dc"]))]
        words += [draw(number) for _ in range(draw(st.sampled_from([3, 3, 3, 2, 4])))]
    elif kind == "tran":
        head = draw(st.sampled_from([".tran", ".TRAN", ".trans", ".tran("]))
        words = [draw(number) for _ in range(draw(st.integers(0, 5)))]
        words += draw(st.sampled_from([[], [], ["uic"], ["UIC"], ["uic", "uic"], ["1", "uic"], ["dc"]]))
    else:
        head = draw(st.sampled_from([".save", ".print", ".probe", ".SAVE", ".Print", ".plot", ".saves"]))
        words = draw(st.lists(st.one_of(st.sampled_from(SIGNALS), node.map(lambda n: f"v({n})")), max_size=4))
    return " ".join([head, *words])


@st.composite
def device_card(draw):
    """``D1 a k model [area] [off] [name=value ...]`` and Q, M, J cards, with near misses: wrong counts, ic lists,
    parameters they do not take, OFF before the model, braces."""
    letter = draw(st.sampled_from("DdQqMmJj"))
    count = {"d": 2, "q": 3, "m": 4, "j": 3}[letter.lower()] + draw(st.sampled_from([0, 0, 0, 1, -1]))
    words = [letter + draw(st.text("0123456789ab", max_size=2))] + [draw(node) for _ in range(max(count, 0))]
    words += draw(
        st.lists(st.one_of(node, value, st.sampled_from(["off", "OFF", "qmod", "{2}"])), min_size=0, max_size=3)
    )
    params = ["m=2", "area=3", "w=10u", "l=1u", "as=1p", "ic=0.6,5", "ic=1", "temp=50", "dtemp=-5", "x=1", "pj=2",
              "m={2}", "off", "w=1F", "l=4k7"]  # fmt: skip
    words += draw(st.lists(st.sampled_from(params), max_size=3))
    return " ".join(words)


@given(device_card())
@example("D 0 0 m=2")  # a random-profile finding: no model name, which the grammar refuses
def test_the_device_fast_path_agrees_with_the_grammar_whenever_it_answers(text):
    fast = fast_element(Card(text, "f.cir", 1, 1))
    if fast is not None:
        record, diagnostics = grammar_record(text)
        assert record == fast
        assert [p[2] for p in record.fields[0][1]] == [p[2] for p in fast.fields[0][1]]  # the words' spans
        assert diagnostics == []


@st.composite
def model_card(draw):
    """``.model NAME TYPE(key=value ...)``, parenthesized or not, with near misses: commas, a second pair of
    parentheses, braces, words for values, keywords as keys, types netc refuses, a name that is a number."""
    name = draw(st.sampled_from(["qn", "D1", "1d", "dc", "m.x", "_a"]))
    kind = draw(st.sampled_from(["NPN", "pnp", "D", "nmos", "PMOS", "njf", "PJF", "R", "C", "sw", "bsim"]))
    items = draw(st.lists(st.sampled_from(["is=1f", "BF=120", "vaf=60", "ac=3", "v=2", "rb={r}", "mfg=NXP", "n=1.5",
                                           "cje=2p", "is=1e-400", "tt=1fF", "bv=1meg", "kp = 50u", ",", "is=-1"]),
                          max_size=4))  # fmt: skip
    body = " ".join(items)
    shape = draw(st.sampled_from(["({})", " ({})", "( {} )", " {}", "({}) n=1", "(({}))", "({}"]))
    return f"{draw(st.sampled_from(['.model', '.MODEL']))} {name} {kind}{shape.format(body)}"


@given(model_card())
@example(".model qn NPN(IS=1f BF=120 VAF=60 RB=50 RC=2 RE=0.5 CJE=2p CJC=1p)")
def test_the_model_fast_path_agrees_with_the_grammar_whenever_it_answers(text):
    fast = fast_element(Card(text, "f.cir", 1, 1))
    if fast is not None:
        record, diagnostics = grammar_record(text)
        assert record == fast
        assert [p[2] for p in record.params] == [p[2] for p in fast.params]  # each parameter's span
        assert diagnostics == []


def test_the_model_and_op_fast_path_takes_the_common_cards_and_steps_aside_for_the_rest():
    for text in [".op", ".OP", ".model qn NPN(IS=1f BF=120 VAF=60)", ".model d1 D is=1e-14 n=1.5", ".MODEL Dm d (IS=2.5n)",
                 ".model m nmos( vto=0.7 kp=50u )", ".model j njf(vto=-2 beta=1m lambda=0.01)", ".model d1 D"]:  # fmt: skip
        record = fast_element(Card(text, "f.cir", 1, 1))
        assert record is not None and record == grammar_record(text)[0], text
    for text in [".model x npn(is=1f,bf=100)", ".model d1 D(is=1e-14) n=1", ".model d1 D(is=1e-400)",
                 ".model r1 R(tc1=1)", ".model d1 D(is={a})", ".model d1 D(is=a)", ".model d1 D(mfg=NXP)",
                 ".model 1d D(is=1)", ".model d1 D(is=1fF)", ".model s1 SW(vt=1)", ".op 1"]:  # fmt: skip
        assert fast_element(Card(text, "f.cir", 1, 1)) is None, text


def test_the_device_fast_path_takes_the_common_cards():
    for text in ["D1 a k dmod", "D2 a 0 dmod 2 off", "Q1 c b e qn", "Q2 c b e sub qn 2 m=2", "M1 d g s b nch w=10u l=1u",
                 "M2 d g s b pch l=2u w=20u ad=10p as=10p pd=12u ps=12u m=4", "J1 d g s jn 1.5"]:  # fmt: skip
        record = fast_element(Card(text, "f.cir", 1, 1))
        assert record is not None and record == grammar_record(text)[0], text


def grammar_record(text):
    diagnostics = []
    try:
        record = parse_card(Card(text, "f.cir", 1, 1), diagnostics)
    except Exception as exc:  # noqa: BLE001 - compared below
        return type(exc), diagnostics
    return record, diagnostics


@pytest.mark.parametrize("cards", [st.one_of(plain_card(), source_card()), waveform_card(), directive_card()],
                         ids=["elements", "waveforms", "directives"])  # fmt: skip
@given(data=st.data())
def test_fast_path_agrees_with_the_grammar_whenever_it_answers(cards, data):
    text = data.draw(cards)
    fast = fast_element(Card(text, "f.cir", 1, 1))
    if fast is not None:
        record, diagnostics = grammar_record(text)
        assert record == fast
        assert diagnostics == []


@given(st.lists(st.one_of(plain_card(), source_card(), waveform_card(), directive_card(), st.sampled_from(["R1 1 2 10m", "C1 1 0 10m", "C2 1 0 1f", "H1 o 0 V1 1k", "I1 0 a 1k"])),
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


def test_fast_path_takes_the_common_sources_with_a_waveform_and_the_common_directives():
    for text in ["V1 in 0 DC 0 AC 1 PULSE(0 1 0 1u 1u 1 2)", "V1 in 0 PULSE(0 1 0 10u 10u 20m 40m)", "I1 1 0 SIN(0 1 1k)",
                 "V1 a 0 exp(0 1 1u 1u 2u 1u)", "V1 a 0 5 PWL(0 0 1m 1 2m 0)", "V1 sin 0 Sin(0 1 1meg 0 0 90)",
                 ".ac dec 200 1000 1e+08", ".AC lin 10 1 1k", ".tran 1u 1m", ".tran 10m 8 uic", ".tran 1n 1u 0 1n UIC",
                 ".save v(n2000)", ".print tran v(3) v(a,b) i(V1)", ".probe ac V(out) I(vin)", ".save"]:  # fmt: skip
        record, diagnostics = grammar_record(text)
        assert fast_element(Card(text, "f.cir", 1, 1)) == record and diagnostics == [], text


def test_the_waveform_and_signal_spans_are_the_grammar_spans_on_a_continued_card():
    card = Card("V1 in 0 AC 1 PULSE(0 1 0 1u 1u 1 2)", "f.cir", 3, 2, ((13, 4, 3),))
    assert fast_element(card).fields[-1][1].span == parse_card(card, []).fields[-1][1].span == Span("f.cir", 4, 3)
    card = Card(".save v(a) v(b)", "f.cir", 3, 1, ((11, 4, 2),))
    assert [s[3] for s in fast_element(card).signals] == [s[3] for s in parse_card(card, []).signals]


def test_fast_path_steps_aside_for_anything_with_a_warning_or_syntax():
    for text in ["R1 1 2 10M", "C1 1 0 1F", "R1 1 2 4k7", "R1 1 2 {1k}", "C1 1 0 1u IC=1", "V1 1 0 AC",
                 "V1 1 0 AC 1 DC 0", "V1 1 0 DC 1k7", "E1 1 0 opamp 2 3", "R1 1 2 rval", "R1 1 2 1d3",
                 "R1 1 2 1e999", "X1 a b s", "R1 1 2", "V1 1 0 PULSE(0 1 0 1n 1n 1 2 3 4)", "V1 1 0 PWL(0 0 1)",
                 "V1 1 0 PWL(0 0 1 1 r=0)", "V1 1 0 SIN(0,1,1k)", "V1 1 0 SIN (0 1 1k)", "V1 1 0 SIN 0 1 1k",
                 "V1 1 0 SFFM(0 1 1k)", "V1 1 0 PULSE(0 1) PULSE(0 2)", "V1 1 0 PULSE(0 {a})", ".ac dec 10 1 1k 1",
                 ".ac log 10 1 1k", ".tran 1u", ".tran 1u 1m 0 1u 1", ".save v(a) all", ".print i(a,b)", ".save v(a, b)",
                 ".save v(1", ".ac dec 10 1 1e999"]:  # fmt: skip
        assert fast_element(Card(text, "f.cir", 1, 1)) is None, text


def test_fast_path_steps_aside_for_behavioural_keywords_unicode_case_folds_and_odd_spaces():
    # the grammar refuses E1 1 0 poly 2 3; re.IGNORECASE alone would read the long s and the dotless i as s and i
    for text in ["E1 1 0 poly 2 3", "G1 1 0 and 2 3", "F1 1 0 poly 2", "H1 1 0 value 2", "V1 a b \u017fin(0 1 1k)",
                 "V1 a b PUL\u017fE(0 1)", "V1 a b s\u0131n(0 1 1k)", ".save \u0131(V1)", "\u01311 a b 1",
                 "R1\u00a0a b 1k", ".tran\u00a01u 1m", "R1 a b \u0663"]:  # fmt: skip
        assert fast_element(Card(text, "f.cir", 1, 1)) is None, text


def _load(deck: Path) -> str:
    """What a fresh interpreter prints after loading ``deck``: whether lark was imported, and R1's resistance."""
    code = "import sys, netc; c = netc.load(sys.argv[1]); print('lark' in sys.modules, c.element('R1').resistance)"
    run = subprocess.run([sys.executable, "-c", code, str(deck)], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).parents[2])  # fmt: skip
    return run.stdout.strip()


def test_a_plain_deck_loads_without_lark_and_one_with_an_expression_with_it(tmp_path):
    deck = tmp_path / "plain.cir"
    deck.write_text("rc\nV1 in 0 DC 0 AC 1 PULSE(0 1 0 1u 1u 1 2)\nR1 in out 1k\nC1 out 0 1u\n"
                    ".ac dec 10 1 1meg\n.tran 1u 1m\n.save v(out) i(V1)\n.end\n")  # fmt: skip
    assert _load(deck) == "False 1000.0"
    deck.write_text("rc\n.param r=1k\nV1 in 0 SIN(0 1 1k)\nR1 in out {r}\nC1 out 0 1u\n.tran 1u 1m\n")
    assert _load(deck) == "True 1000.0"


def test_a_transistor_stage_with_a_plain_model_card_loads_without_lark(tmp_path):
    deck = tmp_path / "stage.cir"
    deck.write_text("ce\nVCC vcc 0 12\nR1 vcc c 4.7k\nRB vcc b 470k\nQ1 c b 0 qn\n"
                    ".model qn NPN(IS=1f BF=120 VAF=60)\n.op\n.end\n")  # fmt: skip
    assert _load(deck) == "False 4700.0"
