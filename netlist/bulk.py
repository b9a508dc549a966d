"""Plain two-terminal cards of a big netlist read a block at a time, as columns.

A line ``R1 n1 n2 1k`` (an R, C, L, V or I card of four words, its value a
clean number, as `netc.netlist.fastpath` reads one) is most of a big flat
netlist. `plain_lines` finds every such line of a file at once, with numpy
over the whole text (no Python step per character or per line): a line
qualifies when it holds nothing but spaces and the characters a plain word
may have (printable ASCII but ``= ( ) , { } ' " ; $ /``, so no separator
and no comment), exactly four words, an element letter first, and is no
longer than the line limit. Its words come from one ``split`` of the
qualifying lines joined, and its value from one reading per distinct word.
A line whose value is not clean (a scale-factor trap, an overflow...) or
that names a keyword (``opamp``...) stays an ordinary line.

`netc.netlist.preprocess.split_cards` puts each run of consecutive plain
lines into the card list as one `PlainBlock`, and reads every other line as
before; `netc.netlist.frontend` keeps a block as the record of its cards,
`netc.netlist.subcircuits` adds its node words in one loop, and
`netc.netlist.element_store.Elements` keeps it as columns until its elements
are asked for, then builds them in one loop. A block
gives exactly the cards and records the per-card path gives for its lines
(`PlainBlock.cards`, `PlainBlock.records`), which is what a deck with
subcircuits, conditionals or includes gets instead (`dissolved`), and what
a plain line followed by a ``+`` continuation becomes. Every error of a
card therefore comes from the per-card path, at the same position.
"""

from __future__ import annotations

from collections import deque
from dataclasses import MISSING, fields
from itertools import accumulate, chain, compress, groupby, repeat
from operator import is_not, itemgetter
from typing import TYPE_CHECKING, NamedTuple

from .card import Card
from .diagnostics import Span
from .elements import Element
from .fastpath import _KINDS, _NUMBER, _value
from .records import ELEMENT_KINDS, ElementCard

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "MIN_LINES",
    "BULK_LETTERS",
    "BULK_KINDS",
    "PlainLines",
    "PlainBlock",
    "plain_lines",
    "dissolved",
    "STRUCTURE_WORDS",
    "block_nodes",
    "block_objects",
    "row_objects",
    "element_counter",
]

#: a file of fewer lines takes the per-card path alone (numpy's set-up would cost more than it saves)
MIN_LINES = 2000
#: the element letters a plain line may start with: kinds of two nodes and a value
BULK_LETTERS = "RrCcLlVvIi"
#: the kind of element (its name in `netc.netlist.kinds`) of a plain line, by its first letter
BULK_KINDS = {letter: _KINDS[letter][2] for letter in BULK_LETTERS}
#: what a word of a plain line may hold: printable ASCII but separators and comment characters
WORD_CHARACTERS = frozenset(map(chr, range(0x21, 0x7F))) - frozenset("=(),{}'\";$/")
#: directives around which a card's reading depends on its place (subcircuits, conditionals, includes):
#: a file with one of them has its blocks read card by card
STRUCTURE_WORDS = frozenset({".subckt", ".ends", ".if", ".elseif", ".else", ".endif", ".include", ".inc",
                             ".lib", ".endl"})  # fmt: skip
#: words that make a card another shape for the grammar (`netc.netlist.fastpath._plain`)
_KEYWORDS = frozenset({"opamp", "transformer", "gyrator"})


class PlainLines(NamedTuple):
    """The plain lines of one file, as columns (row k is the k-th plain line).

    Attributes
    ----------
    file : the file's name, for positions
    lines : every line of the file (so that a row can become its `Card` again)
    index : each row's line, 0-based (an int64 array: no Python int a row until its elements are made)
    columns : each row's first character, 1-based (the same)
    names, n_pos, n_neg : the words, as written
    values : the values, read
    """

    file: str
    lines: list[str]
    index: np.ndarray
    columns: np.ndarray
    names: list[str]
    n_pos: list[str]
    n_neg: list[str]
    values: list[float]

    def blocks(self) -> list[PlainBlock]:
        """The runs of rows on consecutive lines, in order."""
        import numpy as np

        breaks = (np.flatnonzero(np.diff(self.index) != 1) + 1).tolist()
        return [PlainBlock(self, a, b) for a, b in zip([0, *breaks], [*breaks, len(self.index)])]

    def card(self, row: int) -> Card:
        """Row ``row`` as the per-card path's `Card`."""
        number = int(self.index[row])
        return Card(self.lines[number].strip(), self.file, number + 1, int(self.columns[row]))

    def record(self, row: int) -> ElementCard:
        """Row ``row`` as the record `netc.netlist.fastpath.fast_elements` gives its card."""
        name = self.names[row]
        _, _, kind, field, _, _, _ = _KINDS[name[0]]
        where = (self.file, int(self.index[row]) + 1, int(self.columns[row]))
        return ElementCard(kind, name, (self.n_pos[row], self.n_neg[row]), ((field, self.values[row]),), (), where)


class PlainBlock:
    """Rows ``start`` to ``stop`` (exclusive) of ``rows``: consecutive plain cards, in the card list and as their records."""

    __slots__ = ("rows", "start", "stop")

    def __init__(self, rows: PlainLines, start: int, stop: int):
        self.rows, self.start, self.stop = rows, start, stop

    def __repr__(self) -> str:
        first, last = self.rows.index[[self.start, self.stop - 1]].tolist()
        return f"PlainBlock(lines {first + 1} to {last + 1} of {self.rows.file})"

    def __len__(self) -> int:
        return self.stop - self.start

    def cards(self) -> list[Card]:
        """The cards of the block, as the per-card path splits them."""
        return [self.rows.card(row) for row in range(self.start, self.stop)]

    def records(self) -> list[ElementCard]:
        """The records of the block's cards, as the per-card path reads them."""
        return [self.rows.record(row) for row in range(self.start, self.stop)]

    def without_last(self) -> list:
        """The block less its last row, then that row as a `Card`: for a ``+`` line that continues it."""
        head = [PlainBlock(self.rows, self.start, self.stop - 1)] if len(self) > 1 else []
        return [*head, self.rows.card(self.stop - 1)]


def dissolved(cards: list) -> list[Card]:
    """``cards`` with every `PlainBlock` replaced by its cards."""
    out: list[Card] = []
    for card in cards:
        if type(card) is PlainBlock:
            out += card.cards()
        else:
            out.append(card)
    return out


def _codes(text: str):
    """The text's characters as an array of code points (bytes when it is ASCII)."""
    import numpy as np

    if text.isascii():
        return np.frombuffer(text.encode("ascii"), np.uint8)
    return np.frombuffer(text.encode("utf-32-le", "surrogatepass"), np.uint32)


def _candidates(text: str, first: int, max_line: int):
    """(line index, column) of each line of ``text`` that has the shape of a plain line, from line ``first`` on.

    ``text`` has ``\\n`` line ends only; a line qualifies when it holds only
    spaces and `WORD_CHARACTERS`, four words, one of `BULK_LETTERS` first, and
    at most ``max_line`` characters.
    """
    import numpy as np

    codes = _codes(text)
    table = np.zeros(256, bool)
    table[[ord(c) for c in WORD_CHARACTERS]] = True
    word = table[np.minimum(codes, 255)] if codes.dtype != np.uint8 else table[codes]
    del table
    newline = codes == 10
    ends = np.append(np.flatnonzero(newline), len(codes))
    starts = np.concatenate(([0], ends[:-1] + 1))
    other = ~(word | newline | (codes == 32))  # a character no plain line has
    begins = word.copy()
    begins[1:] &= ~word[:-1]  # the first character of each word
    del word, newline
    length = ends - starts
    filled = length > 0
    at = np.minimum(starts, len(codes) - 1) if len(codes) else starts
    odd = np.add.reduceat(other.view(np.uint8), at, dtype=np.int32) if len(codes) else np.zeros(len(starts), np.int64)
    words = np.add.reduceat(begins.view(np.uint8), at, dtype=np.int32) if len(codes) else odd
    keep = filled & (odd == 0) & (words == 4) & (length <= max_line)
    keep[:first] = False
    del other, odd
    positions = np.flatnonzero(begins)  # of every word's first character
    before = np.concatenate(([0], np.cumsum(np.where(filled, words, 0))[:-1]))  # words on the lines before each
    lines = np.flatnonzero(keep)
    heads = positions[before[lines]]
    letters = np.zeros(256, bool)
    letters[[ord(c) for c in BULK_LETTERS]] = True
    lettered = letters[codes[heads]]
    return lines[lettered], (heads - starts[lines] + 1)[lettered]


def plain_lines(text: str, lines: list[str], file: str, *, first: int, max_line: int) -> PlainLines | None:
    """The plain lines of ``text`` (split into ``lines``), from line ``first`` (0-based) on; None when there are none.

    See the module docstring for what makes a line plain.
    """
    index, columns = _candidates(text, first, max_line)
    if not len(index):
        return None
    picked = list(map(lines.__getitem__, index.tolist()))
    joined = " ".join(picked)
    words = joined.split()
    names, n_pos, n_neg, written = words[0::4], words[1::4], words[2::4], words[3::4]
    del words
    readings = {word: _reading(word) for word in dict.fromkeys(written)}
    values = list(map(readings.__getitem__, written))
    good = None  # (every row, unless a value or a keyword says otherwise)
    if None in readings.values():
        good = list(map(is_not, values, repeat(None)))
    if _TRAP in readings.values():  # m or f: trap for one kind
        good = list(map(is_not, values, repeat(None))) if good is None else good
        for row in [k for k, word in enumerate(written) if readings[word] is _TRAP]:
            good[row], values[row] = _checked(written[row], names[row][0])
    joined = joined.lower()
    if "params:" in joined or any(keyword in joined for keyword in _KEYWORDS):
        good = [True] * len(values) if good is None else good
        for row, line in enumerate(picked):
            low = line.lower()
            if "params:" in low or not _KEYWORDS.isdisjoint(low.split()):
                good[row] = False
    del picked, joined
    if good is not None and not all(good):
        names, n_pos, n_neg, values = (list(compress(column, good)) for column in (names, n_pos, n_neg, values))
        index, columns = index[good], columns[good]
    return PlainLines(file, lines, index, columns, names, n_pos, n_neg, values) if len(index) else None


#: a word whose reading depends on the kind: a scale factor that is a trap for some quantity
_TRAP = object()


def _reading(word: str):
    """The value of ``word`` as a card value of no quantity; `_TRAP` when its scale factor is a trap for some kind."""
    match = _NUMBER.fullmatch(word)
    if match is None:
        return None
    scale = match[3]
    if scale is not None and scale.lower() in ("m", "f"):
        return _TRAP
    return _value(*match.groups(), None)


def _checked(word: str, letter: str) -> tuple[bool, float | None]:
    """Whether ``word`` is a clean value of the kind of ``letter``, and the value."""
    value = _value(*_NUMBER.fullmatch(word).groups(), _KINDS[letter][4])
    return value is not None, value


def element_counter(items: list):
    """``count(a, b)``: the elements of ``items[a:b]`` (cards, no calls), each card of a block one."""
    if PlainBlock not in map(type, items):
        return lambda a, b: b - a
    extra = list(accumulate((len(item) - 1 if type(item) is PlainBlock else 0 for item in items), initial=0))
    return lambda a, b: b - a + extra[b] - extra[a]


def block_nodes(block: PlainBlock, spelled: dict[str, str], spelling: dict[str, str], ground: frozenset[str]) -> None:
    """Add the node words of ``block``'s cards to the flattener's spellings, in the order the per-card loop meets them.

    ``spelled`` maps each node word met so far to the circuit's spelling of
    it, ``spelling`` each lower-case name to that spelling: the first word
    met of the name, ``0`` for the names in ``ground``. This is the
    flattener's ``canon`` of each new word (`netc.netlist.subcircuits`), in
    one loop over the block's distinct words, so that the circuit's nodes
    come in the same order.
    """
    rows, start, stop = block.rows, block.start, block.stop
    find = spelling.get
    for word in dict.fromkeys(chain.from_iterable(zip(rows.n_pos[start:stop], rows.n_neg[start:stop]))):
        if word in spelled:
            continue
        key = word.lower()
        found = find(key)
        if found is None:
            found = spelling[key] = "0" if key in ground else word
        spelled[word] = found


def block_objects(blocks: list[PlainBlock], spelling: dict[str, str]) -> list[Element]:
    """The elements of the cards of ``blocks``, in order; ``spelling`` holds their node words (`block_nodes`).

    The elements are what `netc.netlist.elements.two_terminal_builder`
    builds for each card, built a column at a time: the objects of one kind
    made together, across all the blocks of one file (a netlist whose plain
    cards alternate with devices has a short block between each two), then
    each field set by one C-level ``map`` over all of them.
    """
    built: list[Element] = []
    for _, run in groupby(blocks, key=lambda block: id(block.rows)):
        run = list(run)
        built += row_objects(run[0].rows, list(chain.from_iterable(range(b.start, b.stop) for b in run)), spelling)
    return built


def row_objects(rows: PlainLines, picked: list[int], spelling: dict[str, str]) -> list[Element]:
    """The elements of rows ``picked`` of ``rows``, in that order (`block_objects` for some rows of one file)."""
    letters = list(map(itemgetter(0), map(rows.names.__getitem__, picked)))
    kinds = set(letters)
    if len(kinds) == 1:
        return _elements(letters[0], rows, picked, spelling)
    made: list = [None] * len(picked)
    for letter in kinds:
        at = [k for k, found in enumerate(letters) if found == letter]
        deque(map(made.__setitem__, at, _elements(letter, rows, list(map(picked.__getitem__, at)), spelling)), 0)
    return made


def _consume(iterator) -> None:
    deque(iterator, 0)


def _elements(letter: str, rows: PlainLines, picked: list[int], spelling: dict[str, str]) -> list[Element]:
    """The elements of rows ``picked`` of ``rows``, all of the kind of ``letter``."""
    cls, count = ELEMENT_KINDS[BULK_KINDS[letter]], len(picked)
    column = lambda values: map(values.__getitem__, picked)  # noqa: E731 - the column's values at the rows
    spans = list(map(object.__new__, repeat(Span, count)))
    _consume(map(Span.file.__set__, spans, repeat(rows.file, count)))
    _consume(map(Span.line.__set__, spans, (rows.index[picked] + 1).tolist()))
    _consume(map(Span.column.__set__, spans, rows.columns[picked].tolist()))
    made = list(map(object.__new__, repeat(cls, count)))
    given = {"name": column(rows.names), "n_pos": map(spelling.__getitem__, column(rows.n_pos)),
             "n_neg": map(spelling.__getitem__, column(rows.n_neg)), cls.value_field: column(rows.values),
             "span": iter(spans)}  # fmt: skip
    for field in fields(cls):
        values = given.get(field.name)
        if values is None:
            if field.default is MISSING:
                raise TypeError(f"{cls.__name__}.{field.name} has no default")
            values = repeat(field.default, count)
        _consume(map(getattr(cls, field.name).__set__, made, values))
    return made
