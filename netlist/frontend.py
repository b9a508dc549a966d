"""``parse`` and ``load``: netlist text to a flattened, checked `Circuit`.

The stages, each in its own module: `netc.netlist.preprocess` (lines to cards),
`netc.netlist.includes`, `netc.netlist.syntax` (grammar, Transformer, values and
expressions), `netc.netlist.hierarchy` and `netc.netlist.subcircuits` (definitions,
parameters, flattening), `netc.netlist.references`, `netc.netlist.assemble` (analyses
and outputs) and `netc.netlist.topology`. Each stage gathers every error it
finds; the first stage with errors stops the run with all of them (and the
warnings so far) in one `NetlistError`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping

from .assemble import assemble_directives
from .behavioural import BEHAVIOURAL_CLASSES, bind_controls
from .bulk import PlainBlock
from .circuit import Circuit, SourceFile, replaced, text_sha256
from .collector import collector_paused
from .diagnostics import Diagnostic, LimitError, NetlistError, Span, error, warning
from .element_store import Elements, classes_of
from .fastpath import fast_elements
from .files import FileProblem, read_text
from .functions import monte_carlo_functions
from .hierarchy import build_hierarchy
from .includes import expand_includes
from .initial_conditions import ignored_ic_warnings
from .limits import Limits
from .macromodels import expand_macromodels
from .plausibility import coupling_warnings, negative_value_warnings
from .preprocess import split_cards
from .records import ElementCard, TempCard
from .references import check_references
from .subcircuits import check_hierarchy, flatten
from .syntax import parse_card, reads_as_card
from .topology import check_topology

__all__ = ["parse", "load", "read_records", "build_circuit"]

_MAX_ERRORS = 100


def _stop_on_errors(diagnostics: list[Diagnostic], cls: type[NetlistError] = NetlistError) -> None:
    if any(d.severity == "error" for d in diagnostics):
        raise cls(*diagnostics)


def _records(cards, diagnostics: list[Diagnostic], limits: Limits) -> list:
    """The record of every card: `fast_elements` where it answers, the grammar elsewhere.

    A `PlainBlock` (`netc.netlist.bulk`) is its own record: the records of its cards, in one.
    """
    if PlainBlock in map(type, cards):
        read = iter(fast_elements([card for card in cards if type(card) is not PlainBlock]))
        records = [card if type(card) is PlainBlock else next(read) for card in cards]
    else:
        records = fast_elements(cards)
    failures = 0
    limited = False
    for index in [k for k, record in enumerate(records) if record is None]:
        card = cards[index]
        try:
            records[index] = parse_card(card, diagnostics, limits=limits)
        except LimitError as exc:
            diagnostics.extend(exc.diagnostics)
            limited = True
        except NetlistError as exc:
            diagnostics.extend(exc.diagnostics)
            failures += 1
            if failures >= _MAX_ERRORS:
                raise NetlistError(*diagnostics, error(card.span, f"{_MAX_ERRORS} cards with errors; stopping here",
                                                       "fix these first")) from None  # fmt: skip
    _stop_on_errors(diagnostics, LimitError if limited else NetlistError)
    records = [record for record in records if record is not None]
    if len(records) > limits.max_elements or PlainBlock in map(type, records):
        extra = _element(records, limits.max_elements)
        if extra is not None:
            raise LimitError(*diagnostics, error(extra.span, f"the netlist has more than {limits.max_elements} elements",
                                                 "raise Limits.max_elements if the circuit is really this large"))  # fmt: skip
    return records


def _element(records: list, number: int) -> ElementCard | None:
    """The record of element ``number`` (0-based) of ``records``, counting a block's cards; None when there are fewer."""
    for record in records:
        if type(record) is ElementCard:
            if number == 0:
                return record
            number -= 1
        elif type(record) is PlainBlock:
            if number < len(record):
                return record.rows.record(record.start + number)
            number -= len(record)
    return None


def parse(text: str, filename: str = "<string>", *, limits: Limits = Limits(),
          sandbox: str | os.PathLike | None = None, files: list[SourceFile] | None = None) -> Circuit:  # fmt: skip
    """Read, flatten and check netlist ``text``.

    Parameters
    ----------
    text : the netlist; its first line is the title
    filename : names the text in diagnostics; relative ``.include`` paths are
        relative to its folder (to the working folder for ``"<string>"``)
    limits : resource limits
    sandbox : when given, ``.include`` and ``.lib`` read only files inside this folder
    files : when given, each file read is appended to it as it is read (``text``
        itself first, as ``filename``): what ``circuit.files`` holds, for a caller
        that must know what the outcome depended on also when it is an error

    Returns
    -------
    Circuit
        With the warnings in ``circuit.diagnostics`` and the files read in ``circuit.files``.

    Raises
    ------
    NetlistError
        With every positioned error found (and the warnings so far).
    LimitError
        When the input exceeds a limit.

    Examples
    --------
    >>> ckt = parse("rc low-pass\\nV1 in 0 AC 1\\nR1 in out 1k\\nC1 out 0 1u\\n.ac dec 10 1 1meg\\n")
    >>> [e.name for e in ckt.elements], ckt.nodes, ckt.element("R1").resistance
    (['V1', 'R1', 'C1'], ('in', 'out'), 1000.0)
    """
    diagnostics: list[Diagnostic] = []
    read = [] if files is None else files
    first = len(read)
    with collector_paused():  # the reading makes no reference cycles (`netc.netlist.collector`)
        title, records = read_records(text, filename, diagnostics, limits=limits, sandbox=sandbox, read=read)
        return build_circuit(title, records, filename, diagnostics, limits=limits, files=tuple(read[first:]))


def read_records(text: str, filename: str, diagnostics: list[Diagnostic], *, limits: Limits,
                 sandbox: str | os.PathLike | None, read: list[SourceFile]) -> tuple[str, list]:  # fmt: skip
    """The title and the record of every card of ``text``, includes expanded: the part of `parse` done once per text.

    Each file read is appended to ``read``; warnings go to ``diagnostics``.

    Raises
    ------
    NetlistError, LimitError
        As `parse`.
    """
    if len(text) > limits.max_file_bytes:
        read.append(SourceFile(filename, None))  # refused unread, as `load` refuses a file this large
        raise LimitError(error(Span(filename, 1, 1), f"the netlist is larger than {limits.max_file_bytes} bytes",
                               "raise Limits.max_file_bytes if it really is this large"))  # fmt: skip
    read.append(SourceFile(filename, text_sha256(text)))
    title, cards = split_cards(text, filename, diagnostics, limits=limits, blocks=True)
    if reads_as_card(title):
        diagnostics.append(warning(Span(filename, 1, 1), f"the first line is the title, so {title[:40]!r} is not read as a card",
                                   "SPICE always takes the first line as the title; add a title line above it"))  # fmt: skip
    cards = expand_includes(cards, filename, diagnostics, lambda c, d: parse_card(c, d, limits=limits),
                            limits=limits, sandbox=sandbox, size=len(text), files=read)  # fmt: skip
    _stop_on_errors(diagnostics)
    records = _records(cards, diagnostics, limits)
    return title, records


def build_circuit(title: str, records: list, filename: str, diagnostics: list[Diagnostic], *, limits: Limits,
                  files: tuple[SourceFile, ...] = (), params: Mapping[str, float] | None = None,
                  temperature: float | None = None, rng=None) -> Circuit:  # fmt: skip
    """The flattened, checked circuit of ``records`` (`read_records`): the part of `parse` that evaluates numbers.

    ``params`` set top-level parameters (lower or any case) as a ``.param``
    card of that value would, defining them if the netlist does not;
    ``temperature`` [degrees C] acts as a last ``.temp`` card. Both serve
    sweeps that read a netlist once and build it again per point
    (`netc.netlist.variants`); with ``rng`` (a ``numpy.random.Generator``),
    ``agauss`` and the other statistical functions draw from it (a Monte
    Carlo run; `netc.netlist.functions`). ``records`` are not changed.

    Raises
    ------
    NetlistError
        With every positioned error found (and the warnings so far).
    """
    top, directives, global_nodes = build_hierarchy(records, diagnostics)
    if params:
        top.params.update({name.lower(): float(value) for name, value in params.items()})
    if temperature is not None:
        directives = [*directives, TempCard((float(temperature),), Span(filename, 1, 1))]
    _stop_on_errors(diagnostics)
    targets, _ = check_hierarchy(top, diagnostics, limits=limits)
    _stop_on_errors(diagnostics)
    functions = None if rng is None else monte_carlo_functions(rng)
    elements, spelling, instances, scope, models, trees = flatten(top, targets, global_nodes, diagnostics, limits=limits,
                                                           directives=directives, functions=functions)  # fmt: skip
    del top, targets
    diagnostics.extend(scope.take_notes())
    _stop_on_errors(diagnostics)
    elements = check_references(elements, diagnostics)
    if not BEHAVIOURAL_CLASSES.isdisjoint(classes_of(elements)):  # (a C-level scan: most circuits have none)
        elements = bind_controls(elements, spelling, _branch_names(elements), diagnostics)
    try:
        elements = expand_macromodels(elements, spelling)
    except NetlistError as exc:  # the elements stay unexpanded: stop with every error found so far
        diagnostics.extend(exc.diagnostics)
        _stop_on_errors(diagnostics)
    diagnostics.extend(negative_value_warnings(elements))
    diagnostics.extend(coupling_warnings(elements))
    fields = assemble_directives(directives, elements, spelling, scope, diagnostics, limits=limits)
    diagnostics.extend(scope.take_notes())
    nodes = tuple(spelled for spelled in spelling.values() if spelled != "0")
    circuit = Circuit(
        title=fields.pop("title") or title or "",
        elements=elements if type(elements) is Elements else tuple(elements),  # (a store's objects made when asked)
        nodes=nodes,
        instances=tuple(instances),
        models=tuple(models),
        parameters=trees,
        file=filename,
        files=files,
        **fields,
    )
    diagnostics.extend(check_topology(circuit))
    diagnostics.extend(ignored_ic_warnings(circuit))
    _stop_on_errors(diagnostics)
    return replaced(circuit, diagnostics=tuple(diagnostics)) if diagnostics else circuit


def _branch_names(elements) -> set[str]:
    """The lower-case names of the elements whose current is an MNA unknown (what ``i(X)`` in an expression reads)."""
    from .kinds import KIND_NAMED

    return {e.name.lower() for e in elements if KIND_NAMED[e.kind].current_unknown}


def load(path: str | os.PathLike, *, limits: Limits = Limits(), sandbox: str | os.PathLike | None = None,
         files: list[SourceFile] | None = None) -> Circuit:  # fmt: skip
    """Read, flatten and check the netlist file at ``path`` (see `parse`; ``files`` gets the netlist first).

    Raises
    ------
    NetlistError
        When the file cannot be read (it is missing, not a regular file, or
        too large), or with every positioned error found in it.
    """
    name = os.fspath(path)
    try:
        text = read_text(name, max_bytes=limits.max_file_bytes)
    except FileProblem as problem:
        if files is not None:
            files.append(SourceFile(name, None))
        raise NetlistError.at(None, str(problem)) from None
    return parse(text, filename=name, limits=limits, sandbox=sandbox, files=files)
