"""The one place where lark's exceptions become positioned `NetlistError`s in user terms.

A card that does not parse gets a message naming the card and what was
expected where, e.g. ``R1: expected a value after the two nodes``; lexical
problems (a ``{`` or quote never closed) are named as such.
"""

from __future__ import annotations

from collections.abc import Callable

from lark import Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken, VisitError

from .diagnostics import NetlistError, Span
from .kinds import KINDS
from .values import is_scale_or_unit, read_number

__all__ = ["card_syntax_error", "expression_syntax_error", "spaced_unit", "unwrap"]

#: what follows the first word of each card, in order (the fixed part only): element cards by
#: their kind's fields, the kind without a keyword for a letter two kinds share
_FIELDS = {
    f"{kind.letter}NAME": tuple(field.what for field in kind.required)
    for kind in reversed(KINDS)
    if not any(field.role == "keyword" for field in kind.fields)
} | {
    "TRAN_CMD": ("time step", "stop time"),
    "AC_CMD": ("sweep type (dec, oct or lin)", "number of points", "start frequency", "stop frequency"),
    "DC_CMD": ("source name", "start value", "stop value", "step"),
    "INCLUDE_CMD": ("file name",),
    "LIB_CMD": ("file name",),
    "SUBCKT_CMD": ("subcircuit name",),
    "PARAM_CMD": ("name=value",),
    "IC_CMD": ("v(node)=value",),
    "TEMP_CMD": ("temperature",),
    "GLOBAL_CMD": ("node",),
}
#: the fixed part of the cards that carry a keyword (``E1 1 0 opamp 2 3``), by the keyword's terminal
_KEYWORD_FIELDS = {
    (f"{kind.letter}NAME", keyword.what.strip("'").upper()): tuple(field.what for field in kind.required)
    for kind in KINDS
    for keyword in kind.fields
    if keyword.role == "keyword"
}
_WAVEFORMS = {"PULSE", "SIN", "EXP", "PWL", "SFFM", "AM", "TRNOISE", "TRRANDOM"}
_KEYWORDS = {"DC", "AC", "UIC"} | _WAVEFORMS
_NUMBERS = {1: "one", 2: "two", 3: "three", 4: "four"}
_TERMINALS = {
    "VALUE": "a value", "BRACED": "a value", "QUOTED": "a value", "NAME": "a name",
    "STRING": "a file name", "TEXT": "text", "$END": "the end of the card",
    "LPAR": "'('", "RPAR": "')'", "COMMA": "','", "EQUAL": "'='", "PARAMS": "'params:'",
}  # fmt: skip


def unwrap(exc: VisitError) -> BaseException:
    """The exception a Transformer method raised, out of lark's ``VisitError``."""
    return exc.orig_exc


def _plural(word: str, count: int) -> str:
    return (
        f"{_NUMBERS.get(count, count)} {word}s"
        if count > 1
        else f"a {word}"
        if word[0] not in "aeiou'"
        else f"an {word}"
    )


def _needed(fields: tuple[str, ...]) -> str:
    """``("node", "node", "value")`` -> ``"two nodes and a value"``."""
    groups: list[list] = []
    for field in fields:
        if groups and groups[-1][0] == field:
            groups[-1][1] += 1
        else:
            groups.append([field, 1])
    parts = [field if field.startswith("'") else _plural(field, count) for field, count in groups]
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def _read(fields: tuple[str, ...], head: str) -> str:
    """What was read before a missing field: ``"the two nodes"``, ``"the value"``, ``"the name"``."""
    if not fields:
        return head
    last = fields[-1]
    count = 0
    for field in reversed(fields):
        if field != last:
            break
        count += 1
    if last.startswith("'"):
        return last
    if count == 1:
        return f"the first {last}" if len(fields) == 1 and last in ("node", "inductor name") else f"the {last}"
    return f"the {_NUMBERS.get(count, count)} {last}s"


def _got(token: Token, text: str) -> str:
    if token.type == "$END":
        return ""
    word = str(token).split()[0] if str(token).split() else str(token)
    return f", got {word[:30]!r}"


def _lexical(text: str, offset: int) -> str | None:
    """A message for an unclosed brace or quote starting at ``offset``, else None."""
    char = text[offset : offset + 1]
    if char == "{":
        close, opening = text.find("}", offset), text.find("{", offset + 1)
        if close < 0:
            return "'{' is never closed"
        if 0 <= opening < close:
            return "braces cannot be nested inside an expression"
    if char == "'" and text.find("'", offset + 1) < 0:
        return "quote ' is never closed"
    if char == '"' and text.find('"', offset + 1) < 0:
        return 'quote " is never closed'
    if char == "}":
        return "'}' without a matching '{'"
    return None


def card_syntax_error(exc: UnexpectedInput, text: str, locate: Callable[[int], Span], head: str) -> NetlistError:
    """Turn a lark parse error on card ``text`` into a positioned `NetlistError`.

    ``head`` names the card (its element name or directive), ``locate``
    maps an offset of ``text`` to its source position.
    """
    offset = len(text) if getattr(exc, "token", None) is not None and exc.token.type == "$END" else exc.pos_in_stream
    offset = len(text) if offset is None else offset
    problem = _lexical(text, offset)
    if problem:
        return NetlistError.at(locate(offset), f"{head}: {problem}")
    unclosed = _unclosed_parenthesis(text)
    if unclosed is not None and offset >= len(text):
        return NetlistError.at(locate(unclosed), f"{head}: '(' is never closed")
    if isinstance(exc, UnexpectedCharacters):
        return NetlistError.at(locate(offset), f"{head}: unexpected character {text[offset]!r}")
    token = exc.token if isinstance(exc, UnexpectedToken) else Token("$END", "")
    stack = _stack(exc)
    kind = stack[0].type if stack and isinstance(stack[0], Token) else None
    fields = _FIELDS.get(kind, ())
    keyword = next((s.type for s in stack if isinstance(s, Token) and (kind, s.type) in _KEYWORD_FIELDS), None)
    if keyword is not None:
        fields = _KEYWORD_FIELDS[kind, keyword]
    done = len(stack) - 1
    first = "the name" if kind and kind.endswith("NAME") else head
    if kind in _FIELDS and _fixed_prefix(stack[1:]):
        if 0 <= done < len(fields):
            message = (
                f"{head}: expected {_needed(fields[done:])} after {_read(fields[:done], first)}{_got(token, text)}"
            )
            return NetlistError.at(locate(offset), message)
        if done == len(fields) and token.type != "$END" and kind in ("RNAME", "CNAME", "LNAME"):
            message = f"{head}: unexpected {str(token).split()[0][:30]!r} after the value"
            return NetlistError.at(locate(offset), message, "only name=value parameters (IC=) may follow")
    if stack and isinstance(stack[-1], Token) and stack[-1].type == "EQUAL" and len(stack) > 1:
        return NetlistError.at(
            locate(offset), f"{head}: expected a value after '{_word(stack[-2])}='{_got(token, text)}"
        )
    expected = set(getattr(exc, "expected", ()) or ())
    last = _word(stack[-1]) if len(stack) > 1 else None
    if expected == {"EQUAL"} and isinstance(last, Token):
        spaced = spaced_unit(text, last)
        if spaced is not None:
            space, written, joined = spaced
            return NetlistError.at(
                locate(space),
                f"{head}: {written!r} has a space between the value and its unit",
                f"remove the space: write {joined}",
            )
        return NetlistError.at(locate(offset), f"{head}: expected '=' after {str(last)!r}{_got(token, text)}")
    if "BRACED" in expected and isinstance(last, Token) and last.type in _KEYWORDS:
        return NetlistError.at(locate(offset), f"{head}: expected a value after {str(last)!r}{_got(token, text)}")
    words = _expected_words(expected)
    hint = f"expected {' or '.join(words)}" if words else None
    if token.type == "$END":
        return NetlistError.at(locate(offset), f"{head}: the card ends too early", hint)
    return NetlistError.at(locate(offset), f"{head}: unexpected {str(token).split()[0][:30]!r}", hint)


def spaced_unit(text: str, word: Token) -> tuple[int, str, str] | None:
    """(the offset of the space, the value as written, joined) when ``word`` is a scale factor or a
    unit (``uF``, ``k``, ``ohm``) parted by blanks from the plain number before it, else None."""
    start = word.start_pos
    if start is None or not str(word).isalpha():
        return None
    before = text[:start].rstrip()
    number_text = before.split()[-1] if before.split() else ""
    number, joined = read_number(number_text), number_text + str(word)
    if number is None or number.scale or number.rest or not is_scale_or_unit(str(word)):
        return None
    return len(before), text[len(before) - len(number_text) : start + len(word)], joined


def _word(item):
    """A token on the parser's stack, out of the tree of an inlined rule (``_param_name``) that holds only it."""
    if isinstance(item, Tree) and len(item.children) == 1 and isinstance(item.children[0], Token):
        return item.children[0]
    return item


def _unclosed_parenthesis(text: str) -> int | None:
    """The offset of the first '(' that is never closed, or None."""
    opened: list[int] = []
    for offset, char in enumerate(text):
        if char == "(":
            opened.append(offset)
        elif char == ")" and opened:
            opened.pop()
    return opened[0] if opened else None


def _expected_words(expected: set[str]) -> list[str]:
    """The terminals lark expected, in user terms: values, keywords, waveforms, the end of the card."""
    names = set(expected)
    words = []
    if "BRACED" in names:
        words.append("a value")
        names -= {"BRACED", "QUOTED", "VALUE", "NAME"}
    if names & _WAVEFORMS:
        words.append("a waveform (PULSE, SIN, EXP, PWL)")
        names -= _WAVEFORMS
    ends = {n for n in names if "END" in n.upper()}
    words += sorted(_TERMINALS.get(n, f"'{n.lower()}'") for n in names - ends)
    return words + (["the end of the card"] if ends else [])


def _stack(exc: UnexpectedInput) -> list:
    parser = getattr(exc, "interactive_parser", None)
    state = getattr(parser, "parser_state", None) or getattr(exc, "state", None)
    return list(getattr(state, "value_stack", ()) or ())


def _fixed_prefix(items: list) -> bool:
    """Whether the parsed items are plain fields (nodes, names, values), not optional parts."""
    allowed = {"node", "name", "value", "NAME", "VALUE", "OPAMP", "TRANSFORMER", "GYRATOR", "BRACED", "QUOTED"}
    return all((item.data if isinstance(item, Tree) else item.type) in allowed for item in items)


def expression_syntax_error(exc: UnexpectedInput, text: str, locate: Callable[[int], Span], what: str) -> NetlistError:
    """Turn a lark parse error in expression ``text`` into a positioned `NetlistError`."""
    token = getattr(exc, "token", None)
    at_end = token is not None and token.type == "$END"
    offset = len(text.rstrip()) if at_end or exc.pos_in_stream is None else exc.pos_in_stream
    shown = f"{{{text}}}"
    if isinstance(exc, UnexpectedCharacters):
        message = f"unexpected character {text[offset]!r} in {shown}"
    elif at_end and _unclosed_parenthesis(text) is not None:
        offset = _unclosed_parenthesis(text)
        message = f"'(' is never closed in {shown}"
    elif at_end:
        last = text.rstrip()[-1:] or "the start"
        message = f"incomplete expression {shown}: expected an operand after {last!r}"
    elif token.type == "RPAR" and text[:offset].count("(") <= text[:offset].count(")"):
        message = f"')' without a matching '(' in {shown}"
    elif token.type in ("NUMBER", "NAME", "LPAR"):
        message = f"missing operator before {str(token)!r} in {shown}"
    else:
        message = f"unexpected {str(token)!r} in {shown}"
    return NetlistError.at(locate(offset), f"{what}{message}")
