"""Lines to logical cards: comments, ``+`` continuations, ``.control`` blocks, ``.end``.

A ``.control`` block is skipped up to its ``.endc`` or, as ngspice 39 reads
it, to the end of the file when it has none (``.end`` included).

Each `Card` keeps its source map: the file, line and column where it starts
and, when ``+`` lines were joined, where each joined piece came from, so that
any character of the card text maps back to its file position.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from itertools import repeat

from . import bulk
from .bulk import STRUCTURE_WORDS, PlainBlock, PlainLines, dissolved, plain_lines
from .card import Card
from .diagnostics import Diagnostic, LimitError, Span, error, warning
from .limits import Limits

__all__ = ["Card", "split_cards"]

_DOLLAR_COMMENT = re.compile(r"(?:^|(?<=\s))\$")


def _strip_comment(line: str) -> str:
    """The line without its end-of-line comment, as ngspice 39 cuts it.

    ``;`` and ``//`` anywhere, ``$`` at the start or after white space
    (``1k$ x`` keeps its ``$``; ``2k $x`` is 2k): checked with ``ngspice -b``.
    """
    cut = len(line)
    if ";" in line:
        cut = line.index(";")
    if "//" in line:
        cut = min(cut, line.index("//"))
    if "$" in line:
        match = _DOLLAR_COMMENT.search(line, 0, cut)
        if match:
            cut = match.start()
    return line[:cut]


def _clean(line: str) -> str:
    """Tabs and any other white space become plain spaces (one for one, so columns stay)."""
    return "".join(" " if c.isspace() else c for c in line)


def split_cards(
    text: str,
    file: str,
    diagnostics: list[Diagnostic],
    *,
    limits: Limits = Limits(),
    has_title: bool = True,
    blocks: bool = False,
) -> tuple[str | None, list]:
    """Split netlist ``text`` into its title and its cards.

    Parameters
    ----------
    text : the whole file
    file : its name, for positions
    diagnostics : warnings and errors are appended here
    limits : ``max_line_length`` and ``max_card_length`` apply
    has_title : True for the netlist itself, whose first line is the title;
        False for included files
    blocks : True to read the runs of plain lines of a big file a block at a
        time (`netc.netlist.bulk`): each run is one `PlainBlock` among the
        cards, unless the file has subcircuits, conditionals or includes

    Returns
    -------
    (title, cards) ; the title is None when ``has_title`` is False; the cards
        are `Card` and, with ``blocks``, `PlainBlock` items.

    Raises
    ------
    LimitError
        When a line or a card is longer than the limits allow.
    """
    if text.startswith("\ufeff"):
        text = text[1:]
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    lines = text.split("\n")
    title = None
    start = 0
    max_line = limits.max_line_length
    if has_title:
        if len(lines[0]) > max_line:
            raise LimitError(
                *diagnostics, error(Span(file, 1, 1), *_too_long(max_line, "the title line", "shorten the title"))
            )
        title = _clean(lines[0]).strip()
        start = 1
    cards: list = []
    append, new = cards.append, tuple.__new__  # a Card made by tuple.__new__: one Python-level call fewer a card
    control: Span | None = None
    plain = _plain_lines(text, lines, file, start, max_line) if blocks else None
    runs = _runs(plain, start, len(lines))
    structured = False
    for number, block in runs:
        if block is not None:
            if control is None:
                append(block)
            continue
        line = lines[number]
        if len(line) > max_line:
            raise LimitError(
                *diagnostics,
                error(
                    Span(file, number + 1, 1), *_too_long(max_line, "the line", "break it with '+' continuation lines")
                ),
            )
        if not line.isprintable():  # tabs, control characters, any white space but ' '
            line = _clean(line)
        stripped = line.lstrip()
        if not stripped or stripped[0] == "*":
            continue
        column = len(line) - len(stripped) + 1
        if ";" in stripped or "$" in stripped or "/" in stripped:
            stripped = _strip_comment(stripped)
        stripped = stripped.rstrip()
        if not stripped:
            continue
        first = stripped[0]
        if first == ".":
            word = stripped.split(None, 1)[0].lower()
            if control is not None:
                if word == ".endc":
                    control = None
                continue
            if word == ".control":
                control = Span(file, number + 1, column)
                diagnostics.append(warning(control, ".control ... .endc block skipped: netc runs no ngspice scripts"))
                continue
            if word == ".endc":
                diagnostics.append(error(Span(file, number + 1, column), ".endc without .control", "delete it"))
                continue
            if word == ".end":
                _after_end(lines, number + 1, file, diagnostics)
                break
            structured = structured or word in STRUCTURE_WORDS
        elif control is not None:
            continue
        elif first == "+":
            if not cards:
                diagnostics.append(error(Span(file, number + 1, column), "continuation line '+' with no card to continue",
                                         "the first line is the title: cards start on the second line"))  # fmt: skip
                continue
            if type(cards[-1]) is PlainBlock:  # the block's last card goes on here: it is no plain card
                cards[-1:] = cards[-1].without_last()
            cards[-1] = _continue(cards[-1], stripped, number + 1, column)
            if len(cards[-1].text) > limits.max_card_length:
                message = f"{cards[-1].text.split(None, 1)[0][:40]}: the card with its '+' continuations is longer than {limits.max_card_length} characters"
                raise LimitError(
                    *diagnostics,
                    error(cards[-1].span, message, "split it into several cards, or raise Limits.max_card_length"),
                )
            continue
        append(new(Card, (stripped, file, number + 1, column, ())))
    if control is not None:  # ngspice 39 reads the script to the end of the file ("Missing .endc statement!")
        diagnostics.append(warning(control, ".control has no .endc: every line after it was skipped, as ngspice "
                                   "skips them", "add .endc where the ngspice script ends"))  # fmt: skip
    return title, dissolved(cards) if structured and plain is not None else cards


def _too_long(limit: int, what: str, fix: str) -> tuple[str, str]:
    return f"{what} is longer than {limit} characters", f"{fix}, or raise Limits.max_line_length"


def _continue(card: Card, stripped: str, line: int, column: int) -> Card:
    """``card`` with the continuation line ``stripped`` (which starts with ``+``) joined on."""
    rest = stripped[1:]
    lead = len(rest) - len(rest.lstrip())
    rest = rest.strip()
    if not rest:
        return card
    offset = len(card.text) + 1
    return card._replace(text=f"{card.text} {rest}", pieces=(*card.pieces, (offset, line, column + 1 + lead)))


def _after_end(lines: list[str], number: int, file: str, diagnostics: list[Diagnostic]) -> None:
    for index in range(number, len(lines)):
        stripped = _strip_comment(_clean(lines[index])).strip()
        if stripped and not stripped.startswith("*"):
            column = len(lines[index]) - len(lines[index].lstrip()) + 1
            diagnostics.append(warning(
                Span(file, index + 1, column),
                "text after .end is ignored",
                "ngspice 39 would go on reading it; move it above .end or delete it",
            ))  # fmt: skip
            return


def _plain_lines(text: str, lines: list[str], file: str, start: int, max_line: int) -> PlainLines | None:
    """`netc.netlist.bulk.plain_lines` of a file (``text``, split into ``lines``) long enough to gain from it, else None."""
    if len(lines) < bulk.MIN_LINES:  # (read when called, so that a test can lower it)
        return None
    return plain_lines(text, lines, file, first=start, max_line=max_line)


def _runs(plain: PlainLines | None, start: int, stop: int) -> Iterator[tuple[int, PlainBlock | None]]:
    """Lines ``start`` to ``stop`` as (number, None) for those read one by one, and each run of consecutive
    rows of ``plain`` as (its first line, its `PlainBlock`) in its place."""
    number = start
    for block in [] if plain is None else plain.blocks():
        first = int(plain.index[block.start])
        yield from zip(range(number, first), repeat(None))
        yield first, block
        number = first + len(block)
    yield from zip(range(number, stop), repeat(None))
