"""``.include`` and ``.lib``: splice other files' cards in, relative to the including file.

``.include FILE`` takes a whole file; ``.lib FILE SECTION`` takes the cards
between ``.lib SECTION`` and ``.endl`` in FILE. A ``.lib SECTION ... .endl``
block met anywhere else is a library definition and is skipped. Cycles are
reported at the card that would close them, depth is bounded by
``Limits.max_include_depth``, and with a ``sandbox`` folder no file outside it
is read. Repeated inclusion is bounded too (``Limits.max_includes`` files and
``Limits.max_total_bytes`` in all), so that ten files that each include the
next ten times cannot expand into billions of cards. Each file read, or
refused, is recorded as a `SourceFile` (`unchanged` tells whether they all
still read the same), so that a caller knows what a circuit depends on.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

from .circuit import SourceFile, text_sha256
from .diagnostics import Diagnostic, LimitError, NetlistError, Span, error
from .files import FileProblem, inside, read_text
from .limits import Limits
from .preprocess import Card, split_cards
from .records import IncludeCard, LibCard

__all__ = ["expand_includes", "unchanged"]

ParseCard = Callable[[Card, list], object]
_SPLICED = {".include", ".inc", ".lib", ".endl"}


def _word(card: Card) -> str:
    return card.text.split(None, 1)[0].lower() if card.text[0] == "." else ""


class _Expander:
    def __init__(self, diagnostics: list[Diagnostic], limits: Limits, sandbox, parse: ParseCard, size: int,
                 files: list[SourceFile]):  # fmt: skip
        self.diagnostics = diagnostics
        self.limits = limits
        self.sandbox = None if sandbox is None else os.fspath(sandbox)
        self.parse = parse
        self.files = 0
        self.size = size
        self.read = files
        self.recorded = {(f.path, f.section) for f in files}

    def _note(self, path: str, text: str | None, section: str | None) -> None:
        """Record a file read (``text``) or refused (None), once per section."""
        if (path, section) not in self.recorded:
            self.recorded.add((path, section))
            self.read.append(SourceFile(path, None if text is None else text_sha256(text), section))

    def _record(self, card: Card):
        try:
            return self.parse(card, self.diagnostics)
        except NetlistError as exc:
            self.diagnostics.extend(exc.diagnostics)
            return None

    def _resolve(self, written: str, file: str, span: Span) -> tuple[str, str | None]:
        """The file ``written`` names, and the path to read it at (None when the sandbox refuses it)."""
        path = os.path.expanduser(written)
        if not os.path.isabs(path):
            folder = os.path.dirname(file) if not file.startswith("<") else ""
            path = os.path.normpath(os.path.join(folder, path))
        if self.sandbox is None:
            return path, path
        if not inside(path, self.sandbox):
            self.diagnostics.append(error(span, f"{written!r} is outside the sandbox folder {self.sandbox!r}; not read",
                                          "copy the file into the sandbox folder and include it from there"))  # fmt: skip
            return path, None
        return path, os.path.realpath(path)  # read what was checked, not a link swapped in since

    def _read(self, path: str, span: Span, stack: tuple, named: str, section: str | None) -> list[Card] | None:
        limits = self.limits
        if len(stack) > limits.max_include_depth:
            raise LimitError(*self.diagnostics, error(span, f"includes nested deeper than {limits.max_include_depth} files",
                                                      "check for includes that go round in circles through copies of a file"))  # fmt: skip
        self.files += 1
        if self.files > limits.max_includes:
            raise LimitError(*self.diagnostics, error(span, f"more than {limits.max_includes} files included, repeats counted",
                                                      "include each file once, or raise Limits.max_includes"))  # fmt: skip
        try:
            text = read_text(path, max_bytes=limits.max_file_bytes)
        except FileProblem as problem:
            self.diagnostics.append(error(span, str(problem)))
            self._note(named, None, section)
            return None
        self._note(named, text, section)
        self.size += len(text)
        if self.size > limits.max_total_bytes:
            raise LimitError(*self.diagnostics, error(span, f"the netlist and its included files add up to more than "
                                                      f"{limits.max_total_bytes} bytes", "raise Limits.max_total_bytes"))  # fmt: skip
        _, cards = split_cards(text, path, self.diagnostics, limits=self.limits, has_title=False)
        return cards

    def _loops(self, key: tuple, span: Span, stack: tuple) -> bool:
        if key not in (entry[0] for entry in stack):
            return False
        chain = " -> ".join(os.path.basename(entry[0][0]) for entry in stack) + f" -> {os.path.basename(key[0])}"
        self.diagnostics.append(error(span, f"this include would loop: {chain}", "remove one of the includes"))
        return True

    def expand(self, cards: list[Card], file: str, stack: tuple, out: list[Card]) -> None:
        """Append ``cards`` to ``out``, with the files they include spliced in."""
        skipping: Card | None = None
        for card in cards:
            word = _word(card)
            if skipping is not None:
                if word == ".endl":
                    skipping = None
                continue
            if word in (".include", ".inc"):
                record = self._record(card)
                if isinstance(record, IncludeCard):
                    self._include(record, file, stack, out, section=None)
            elif word == ".lib":
                record = self._record(card)
                if isinstance(record, LibCard) and record.section is None:
                    skipping = card
                elif isinstance(record, LibCard):
                    self._include(record, file, stack, out, section=record.section)
            elif word == ".endl":
                self.diagnostics.append(
                    error(card.span, ".endl without .lib", "a library section starts with .lib NAME")
                )
            else:
                out.append(card)
        if skipping is not None:
            self.diagnostics.append(error(
                skipping.span, f"library section {skipping.text.split()[1]!r} has no .endl",
                "to include a library section write .lib FILE SECTION",
            ))  # fmt: skip

    def _include(self, record, file: str, stack: tuple, out: list[Card], *, section: str | None) -> None:
        named, path = self._resolve(record.path, file, record.span)
        if path is None:
            self._note(named, None, section)
            return
        key = (os.path.realpath(path), section.lower() if section else None)
        if self._loops(key, record.span, stack):
            return
        cards = self._read(path, record.span, stack, named, section)
        if cards is None:
            return
        if section is not None:
            cards = self._section(cards, section, path, record.span)
        self.expand(cards, path, (*stack, (key, record.span)), out)

    def _section(self, cards: list[Card], section: str, path: str, span: Span) -> list[Card]:
        found: list[Card] | None = None
        names = []
        collecting = False
        for card in cards:
            word = _word(card)
            if word == ".lib" and not collecting:
                record = self._record(card)
                if isinstance(record, LibCard) and record.section is None:
                    names.append(record.path)
                    collecting = record.path.lower() == section.lower() and found is None
                    if collecting:
                        found = []
                    continue
            if word == ".endl" and collecting:
                collecting = False
                continue
            if collecting:
                found.append(card)
        if found is None:
            listed = ", ".join(names) if names else "none"
            self.diagnostics.append(error(span, f"no section {section!r} in {path} (sections: {listed})"))
            return []
        return found


def expand_includes(
    cards: list[Card],
    file: str,
    diagnostics: list[Diagnostic],
    parse: ParseCard,
    *,
    limits: Limits = Limits(),
    sandbox: str | os.PathLike | None = None,
    size: int = 0,
    files: list[SourceFile] | None = None,
) -> list[Card]:
    """``cards`` with every ``.include`` and ``.lib`` replaced by the cards it names.

    Parameters
    ----------
    cards : the cards of ``file``
    file : the netlist's file name (``"<string>"`` or ``"<stdin>"`` for text:
        relative includes are then relative to the working folder)
    diagnostics : errors (unreadable files, cycles, sandbox refusals) and
        warnings are appended here
    parse : reads one card into its record (`netc.netlist.syntax.parse_card`)
    limits : ``max_include_depth``, ``max_includes``, ``max_file_bytes`` and
        ``max_total_bytes`` apply
    sandbox : when given, files outside this folder are refused
    size : the size of ``file`` itself, counted into ``limits.max_total_bytes``
    files : each file read (or refused by the sandbox) is appended here as a
        `SourceFile`, in the order read, once per section, also when a limit
        then stops the expansion

    Raises
    ------
    LimitError
        When includes nest deeper than ``limits.max_include_depth``, or
        include more files or more text than the limits allow.
    """
    if not any(type(card) is Card and card.text[0] == "." and _word(card) in _SPLICED for card in cards):
        return cards  # (a file with an include holds no `netc.netlist.bulk.PlainBlock`)
    out: list[Card] = []
    root = os.path.realpath(file) if not file.startswith("<") else file
    expander = _Expander(diagnostics, limits, sandbox, parse, size, [] if files is None else files)
    expander.expand(cards, file, (((root, None), None),), out)
    return out


def _sha256_now(path: str, sandbox: str | None, limits: Limits) -> str | None:
    """`SourceFile.sha256` of ``path`` read now: None when it cannot be read or lies outside ``sandbox``."""
    if sandbox is not None and not inside(path, sandbox):
        return None
    try:
        return text_sha256(read_text(path, max_bytes=limits.max_file_bytes))
    except FileProblem:
        return None


def unchanged(files: Sequence[SourceFile], *, sandbox: str | os.PathLike | None = None,
              limits: Limits = Limits()) -> bool:  # fmt: skip
    """Whether each of ``files`` (a circuit's `Circuit.files`, the netlist first) still reads as it did.

    Each is read again as the front end reads it: the included files subject
    to ``sandbox``, the netlist itself not. When every digest is the same,
    reading the netlist again with the same ``sandbox`` and ``limits`` reads
    the same text from the same files, so gives the same circuit or the same
    errors.
    """
    jail = None if sandbox is None else os.fspath(sandbox)
    return all(_sha256_now(f.path, jail if k else None, limits) == f.sha256 for k, f in enumerate(files))
