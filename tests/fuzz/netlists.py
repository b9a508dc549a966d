"""Hypothesis strategies for whole netlists written from the card grammar, valid or slightly wrong.

`valid_netlists` follow ``netlist/spice.lark`` card by card and are sound by
construction, so the front end must accept every one: each main node has a
resistor to ground (no floating node, no cutset of current sources), voltage
sources and E outputs drive nodes of their own (no loop of sources), K couples
two distinct inductors with |k| < 1, F and H sense an existing V source, and
``.param`` names, the one ``.subckt`` and the signals of ``.print`` are all
defined. `broken_netlists` take a valid one and break it in one of the ways
people do (`BREAKAGES`), after which a positioned error (or a result) is all
that may come out.
"""

from __future__ import annotations

from hypothesis import strategies as st

__all__ = ["valid_netlists", "broken_netlists", "BREAKAGES"]

_SCALES = ("", "k", "meg", "m", "u", "n", "p", "K", "MEG", "U")


@st.composite
def _number(draw, *, low: int = -12, high: int = 6, card: bool = True) -> str:
    """A positive SPICE value: mantissa with a scale factor, an exponent, a unit or (on a ``card``,
    not in an expression) a Fortran exponent."""
    whole = draw(st.integers(1, 999))
    style = draw(st.sampled_from(("plain", "scale", "exponent", "unit") + (("fortran",) if card else ())))
    if style == "scale":
        return f"{whole}{draw(st.sampled_from(_SCALES))}"
    if style == "exponent":
        return f"{whole}e{draw(st.integers(low, high))}"
    if style == "fortran":
        return f"{whole}d{draw(st.integers(0, 3))}"
    if style == "unit":
        return f"{whole}{draw(st.sampled_from(('', 'k', 'u')))}{draw(st.sampled_from(('ohm', 'Hz', 'V', 'A')))}"
    return str(whole)


@st.composite
def _value(draw, params: list[str]) -> str:
    """A number, or an expression over the defined parameters in braces or quotes."""
    if not params or draw(st.booleans()):
        return draw(_number())
    name = draw(st.sampled_from(params))
    op = draw(st.sampled_from(("*", "/", "+")))
    function = draw(st.sampled_from(("", "abs", "sqrt", "max")))
    inner = f"{name}{op}{draw(st.integers(1, 9))}"
    body = f"{function}({inner})" if function and function != "max" else f"max({inner}, 1)" if function else inner
    return "{" + body + "}" if draw(st.booleans()) else f"'{body}'"


@st.composite
def valid_netlists(draw) -> str:
    """A netlist every card of which is well formed and whose circuit is well posed."""
    nodes = [str(k) for k in range(1, draw(st.integers(1, 6)) + 1)]
    params = [f"p{k}" for k in range(draw(st.integers(0, 3)))]
    lines = [draw(st.sampled_from(("generated netlist", "* a comment as title", "Fuzz deck 1")))]
    if params:
        lines.append(".param " + " ".join(f"{name}={draw(_number(card=False))}" for name in params))
    lines.append(f"V1 {nodes[0]} 0 DC {draw(_number(low=-3, high=2))} AC 1")
    lines += [f"Rg{node} {node} 0 {draw(_value(params))}" for node in nodes]
    inductors, count = [], 0
    for _ in range(draw(st.integers(0, 8))):
        count += 1
        kind = draw(st.sampled_from("RCLGIEFH"))
        a, b = draw(st.sampled_from(nodes)), draw(st.sampled_from(nodes + ["0"]))
        if kind in "RCL" and a != b:
            ic = f" IC={draw(_number(low=-3, high=0))}" if kind in "CL" and draw(st.booleans()) else ""
            lines.append(f"{kind}{count} {a} {b} {draw(_value(params))}{ic}")
            if kind == "L":
                inductors.append(f"L{count}")
        elif kind == "G":
            lines.append(f"G{count} {a} {b} {draw(st.sampled_from(nodes))} 0 {draw(_number(low=-6, high=-3))}")
        elif kind == "I":
            wave = draw(
                st.sampled_from(("", " AC 1", " SIN(0 1m 1k)", " PULSE(0 1m 0 1u 1u 1m 2m)", " PWL(0 0 1m 1m)"))
            )
            lines.append(f"I{count} {a} {b} DC {draw(_number(low=-6, high=-3))}{wave}")
        elif kind in "EH":  # drives its own node through a resistor
            out = f"o{count}"
            control = f"{draw(st.sampled_from(nodes))} 0 0.5" if kind == "E" else "V1 100"
            lines += [f"{kind}{count} {out} 0 {control}", f"Ro{count} {out} {a} 1k"]
        elif kind == "F":
            lines.append(f"F{count} {a} {b} V1 0.5")
    for k, (first, second) in enumerate(zip(inductors[::2], inductors[1::2]), 1):
        lines.append(f"K{k} {first} {second} {draw(st.sampled_from(('0.5', '0.99', '-0.3', '{0.1}')))}")
    if draw(st.booleans()):
        lines += [".subckt cell a b params: r=1k", "Rs a b {r}", "Cs b 0 1n", ".ends cell",
                  f"X1 {nodes[-1]} x1out cell params: r={draw(_number(card=False))}", "Rx x1out 0 1k"]  # fmt: skip
    lines += draw(st.lists(st.sampled_from((
        ".op", ".ac dec 10 1 1meg", ".ac lin 5 1k 2k", ".tran 1u 1m", ".tran 1u 1m 0 1u uic",
        ".dc V1 0 1 0.5", f".print ac v({nodes[-1]})", f".probe v({nodes[0]},{nodes[-1]}) i(V1)",
        ".options reltol=1e-4", ".temp 27", f".ic v({nodes[-1]})=0",
    )), max_size=3, unique=True))  # fmt: skip
    lines.append(draw(st.sampled_from((".end", ".END", ""))))
    return "\n".join(lines) + "\n"


def _drop_field(lines, k, draw):
    words = lines[k].split()
    del words[draw(st.integers(0, len(words) - 1))]
    lines[k] = " ".join(words)


def _duplicate_name(lines, k, draw):
    lines.insert(k + 1, lines[k])


def _unknown_letter(lines, k, draw):
    lines[k] = draw(st.sampled_from("ADJMQSTUWYZ")) + lines[k]


def _bad_value(lines, k, draw):
    words = lines[k].split()
    words[-1] = draw(
        st.sampled_from(("1k-2", "{1+}", "{(1}", "'1", "{", "}", "1e309", "{undefined_p}", "{1/0}", "k1", "="))
    )
    lines[k] = " ".join(words)


def _cut_braces(lines, k, draw):
    lines[k] = lines[k].replace("}", "", 1) if "}" in lines[k] else lines[k] + " {"


def _undefined_reference(lines, k, draw):
    lines.insert(k + 1, draw(st.sampled_from((
        "F99 1 0 Vnone 2", "K99 L1 Lnone 0.5", "X99 1 0 nocell", ".print v(nowhere)", ".dc Vnone 0 1 0.1",
        ".param a={b} b={a}", "R99 1 0 {nope}", "E99 1 0 opamp", "V99 1 0 1", "I99 1 1 1",
    ))))  # fmt: skip


def _unbalanced_subckt(lines, k, draw):
    lines.insert(k + 1, draw(st.sampled_from((".subckt open a b", ".ends", ".ends other", ".endl", ".endc", ".lib x"))))


def _continuation(lines, k, draw):
    head, _, rest = lines[k].partition(" ")
    lines[k] = head
    lines.insert(k + 1, "+ " + rest if rest else "+")
    if draw(st.booleans()):
        lines.insert(k + 1, "* a comment between the pieces")


BREAKAGES = {
    "drop_field": _drop_field,
    "duplicate_name": _duplicate_name,
    "unknown_letter": _unknown_letter,
    "bad_value": _bad_value,
    "cut_braces": _cut_braces,
    "undefined_reference": _undefined_reference,
    "unbalanced_subckt": _unbalanced_subckt,
    "continuation": _continuation,
}


@st.composite
def broken_netlists(draw) -> str:
    """A valid netlist with one card broken in one of the ways of `BREAKAGES`."""
    lines = draw(valid_netlists()).rstrip("\n").split("\n")
    k = draw(st.integers(1, len(lines) - 1)) if len(lines) > 1 else 0
    BREAKAGES[draw(st.sampled_from(sorted(BREAKAGES)))](lines, k, draw)
    return "\n".join(lines) + "\n"
