"""Netlist text -> ngspice deck: the op-amp rewrite, current-sense sources and signal probes.

Everything here is text manipulation on logical cards (``+`` continuations
joined); nothing imports netc, so the reference stays independent of the code
it checks. The public entry points are re-exported by
:mod:`tests.support.ngspice`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["IDEAL_OPAMP_GAIN", "Probe", "to_ngspice", "prepare_deck"]

#: Gain standing in for the nullor of an ideal op-amp ``Ename out+ out- opamp in+ in-``.
IDEAL_OPAMP_GAIN = "1e9"

_SIGNAL = re.compile(
    r"^\s*(?P<kind>[vi])\s*\(\s*(?P<a>[^,()\s]+)\s*(?:,\s*(?P<b>[^,()\s]+)\s*)?\)\s*$",
    re.IGNORECASE,
)
_FIRST_NODE = re.compile(r"^(\s*\S+\s+)(\S+)")
_EOL_COMMENT = re.compile(r";|//|(?<=\s)\$")
_DROPPED_CARDS = frozenset(
    ".op .ac .tran .dc .tf .noise .pz .sens .disto .four .fourier "
    ".print .plot .probe .save .meas .measure .width".split()
)
_BRANCH_KINDS = frozenset("vleh")  # ngspice keeps a branch current i(X) for these
_SENSED_KINDS = frozenset("rcgfib")  # these get a 0 V source in series
_SENSE_PREFIX = "netc_sense_"


@dataclass(frozen=True)
class Probe:
    """A signal as ngspice vectors: ``value = vector[plus] - vector[minus]``; None is zero."""

    plus: str | None
    minus: str | None = None


def _strip_comment(card: str) -> str:
    """Drop an end-of-line comment (``;``, ``//``, or ``$`` after white space)."""
    match = _EOL_COMMENT.search(card)
    return card if match is None else card[: match.start()].rstrip()


def _is_comment(card: str) -> bool:
    stripped = card.strip()
    return not stripped or stripped.startswith("*")


def _logical_cards(text: str) -> tuple[str, list[str]]:
    """Split into the title and the cards, ``+`` continuation lines joined to their card."""
    lines = text.splitlines()
    title, cards, last = (lines[0] if lines else ""), [], None
    for line in lines[1:]:
        if line.lstrip().startswith("+") and last is not None:
            cards[last] = f"{_strip_comment(cards[last])} {line.lstrip()[1:].strip()}"
            continue
        cards.append(line)
        if not _is_comment(line):
            last = len(cards) - 1
    return title, cards


def _keyword(card: str) -> str:
    """The card's first word, lower case ('' for comments and blank cards)."""
    words = [] if _is_comment(card) else _strip_comment(card).split()
    return words[0].lower() if words else ""


def _rewrite_opamp(card: str) -> str:
    """``Ename o+ o- opamp i+ i- [A0]`` -> ``Ename o+ o- i+ i- A0``; other cards unchanged."""
    tokens = _strip_comment(card).split()
    if len(tokens) < 6 or tokens[0][0] not in "eE" or tokens[3].lower() != "opamp":
        return card
    gain = " ".join(tokens[6:]) or IDEAL_OPAMP_GAIN
    return " ".join([*tokens[:3], *tokens[4:6], gain])


def _circuit_cards(text: str) -> tuple[str, list[str]]:
    """Title and circuit cards: op-amps rewritten; analyses, outputs, control blocks and .end dropped."""
    title, cards = _logical_cards(text)
    kept, in_control = [], False
    for card in cards:
        keyword = _keyword(card)
        if keyword == ".end":
            break
        if keyword in (".control", ".endc"):
            in_control = keyword == ".control"
            continue
        if in_control or keyword in _DROPPED_CARDS:
            continue
        kept.append(_rewrite_opamp(card))
    return title, kept


def to_ngspice(netlist_text: str) -> str:
    """Rewrite netc's op-amp extension into ngspice syntax, leaving every other card as it is.

    ``Ename out+ out- opamp in+ in- A0`` becomes the VCVS ``Ename out+ out- in+ in- A0``;
    the ideal op-amp (A0 omitted, a nullor in netc) becomes a VCVS of gain
    ``1e9``, so ngspice's answers carry a relative error of order 1e-9 times
    the circuit's sensitivity to the op-amp gain. ``+`` continuation lines are
    joined to their cards; comments are kept.

    Parameters
    ----------
    netlist_text : str
        A netlist in netc's dialect (first line the title).

    Returns
    -------
    str
        The same netlist in ngspice's dialect.

    Examples
    --------
    >>> print(to_ngspice("amp\\nE1 out 0 opamp 0 in\\nE2 o2 0 opamp in 0 1e5\\n.end"), end="")
    amp
    E1 out 0 0 in 1e9
    E2 o2 0 in 0 1e5
    .end
    """
    title, cards = _logical_cards(netlist_text)
    return "\n".join([title, *map(_rewrite_opamp, cards)]) + "\n"


def _top_level_elements(cards: list[str]) -> dict[str, int]:
    """Element name (lower case) -> index of its card, outside ``.subckt`` definitions."""
    elements, depth = {}, 0
    for index, card in enumerate(cards):
        keyword = _keyword(card)
        if keyword == ".subckt":
            depth += 1
        elif keyword == ".ends":
            depth -= 1
        elif depth == 0 and keyword and keyword[0].isalpha():
            elements[keyword] = index
    return elements


def _node_probe(node: str) -> str | None:
    node = node.lower()
    return None if node in ("0", "gnd") else f"v({node})"


def _sense(cards: list[str], index: int, name: str, source: str) -> list[str]:
    """Split the element's first node with the 0 V source ``source``; return the cards to add."""
    match = _FIRST_NODE.match(cards[index])
    if match is None:
        raise ValueError(f"cannot find the first node of {cards[index].strip()!r}")
    node, inner = match[2], f"{_SENSE_PREFIX}{name}"
    cards[index] = match[1] + inner + cards[index][match.end() :]
    return [f"{source} {node} {inner} 0", *_copied_initial_conditions(cards, node.lower(), inner)]


def _copied_initial_conditions(cards: list[str], node: str, inner: str) -> list[str]:
    """``.ic v(node)=x`` repeated for the sense node, so that ``uic`` starts both alike."""
    pattern = re.compile(rf"v\(\s*{re.escape(node)}\s*\)\s*=\s*(\S+)", re.IGNORECASE)
    return [
        f".ic v({inner})={value}"
        for card in cards
        if _keyword(card) == ".ic"
        for value in pattern.findall(_strip_comment(card))
    ]


def _current_probe(cards: list[str], elements: dict[str, int], name: str, extra: list[str]) -> Probe:
    """Probe of ``i(name)``: ngspice's branch current, or a sense source added to ``cards``."""
    name = name.lower()
    if name not in elements:
        raise ValueError(
            f"i({name}): no element {name!r} at the top level of the netlist "
            "(currents inside subcircuits are not supported by the harness)"
        )
    if name[0] in _BRANCH_KINDS:
        return Probe(f"i({name})")
    if name[0] not in _SENSED_KINDS:
        raise ValueError(f"i({name}): {name!r} is not a two-terminal element")
    source = f"v{_SENSE_PREFIX}{name}"
    if not any(card.startswith(f"{source} ") for card in extra):
        extra.extend(_sense(cards, elements[name], name, source))
    return Probe(f"i({source})")


def prepare_deck(netlist_text: str, signals: list[str]) -> tuple[str, list[str], dict[str, Probe]]:
    """Cards ready for a control block, and a probe for every signal.

    Parameters
    ----------
    netlist_text : str
        The netlist, in netc's dialect.
    signals : list of str
        ``v(n)``, ``v(a,b)`` or ``i(X)``; ``i(X)`` of any two-terminal element at the top level.

    Returns
    -------
    title : str
    cards : list of str
        Circuit cards (no analyses, outputs, control block or ``.end``), with a
        0 V source in series with every element whose current ngspice does not keep.
    probes : dict
        Signal (as given) -> :class:`Probe`.

    Raises
    ------
    ValueError
        For a signal that cannot be read or names no element.
    """
    title, cards = _circuit_cards(netlist_text)
    elements, extra, probes = _top_level_elements(cards), [], {}
    for signal in signals:
        match = _SIGNAL.match(signal)
        if match is None or (match["kind"].lower() == "i" and match["b"] is not None):
            raise ValueError(f"cannot read the signal {signal!r}: write v(N), v(N1,N2) or i(ELEMENT)")
        if match["kind"].lower() == "v":
            probes[signal] = Probe(_node_probe(match["a"]), match["b"] and _node_probe(match["b"]))
        else:
            probes[signal] = _current_probe(cards, elements, match["a"], extra)
    return title, cards + extra, probes
