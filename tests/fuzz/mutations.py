"""Mutations of netlist text: byte-level damage and SPICE-aware edits, replayable from a plan.

A plan is a tuple of steps ``(operation, a, b)`` with ``a`` and ``b``
non-negative integers that pick positions, lines and tokens; `apply` turns a
text and a plan into the mutated text, deterministically. Hypothesis draws
plans with `plans` (and shrinks them step by step); ``bench/fuzz_long.py``
draws them from a seeded `random.Random` with `random_plan`. Both see the
same operations, so a failure found by either replays in the other.
"""

from __future__ import annotations

import random

__all__ = ["OPERATIONS", "TOKENS", "NUMBERS", "ODD_CHARACTERS", "apply", "random_plan", "plans"]

#: numbers at and past the edges of double precision, and ones SPICE reads oddly
NUMBERS = (
    "1e308", "1e-308", "1e309", "-1e309", "1e-400", "1e-320", "1e300meg", "1e-305p", "nan", "inf", "-inf", "NaN",
    "1e999999999", "-0", "0", "0.0", "-1", "-1k", "1d3", "4k7", "1meg", "10M", "1f", "1mil", "1a", "9" * 400,
    "0." + "0" * 400 + "1", "1e+", ".", "-", "+1", "0x10", "1_000", "1e-30", "1e30", "{1e200*1e200}",
    "{1e-200*1e-200}", "{1/0}", "{-1}", "{0}",
)  # fmt: skip
#: control characters and unicode that have tripped parsers: bidi overrides, BOMs, line separators, astral
ODD_CHARACTERS = (
    "\x00", "\x01", "\x07", "\x08", "\x0b", "\x0c", "\x1b", "\x7f", "\x85", "\xa0", "\u00b5", "\u03bc", "\u03a9",
    "\u2126", "\u202e", "\u200b", "\ufeff", "\u2028", "\u2029", "\u3000", "\U0001f600", "\u00e9", "\u00df",
    "\t", "\r", "\n", "\r\n", " ",
)  # fmt: skip
#: words and fragments of SPICE, good and hostile
TOKENS = (
    "R9", "C9", "L9", "K9", "V9", "I9", "E9", "F9", "G9", "H9", "X9", "D1", "Q1", "M1", "B1", "0", "gnd", "1", "2",
    "n1", ".param", ".param a={b} b={a}", ".subckt", ".ends", ".include", ".inc /dev/zero", ".lib", ".endl", ".end",
    ".control", ".endc", ".tran", ".ac", ".dc", ".op", ".ic", ".print", ".options", ".global", ".func", ".model",
    ".temp", ".title", "{", "}", "'", '"', "(", ")", "=", ",", "+", "*", ";", "$", "//", "opamp", "params:", "AC",
    "DC", "PULSE(", "SIN(", "PWL(", "EXP(", "uic", "dec", "lin", "oct", "{a}", "{__import__('os').system('id')}",
    "{().__class__.__bases__}", "{lambda: 1}", "{9**9**9}", "{((((((((1))))))))}", "{sqrt(-1)}", "{f'{1}'}",
    "{'%s' % 1}", "{eval('1')}", "v(", "i(", "v(1)", "i(V1)",
)  # fmt: skip
_VOCABULARY = TOKENS + NUMBERS + ODD_CHARACTERS


def _lines(text: str) -> list[str]:
    return text.split("\n")


def _delete(text: str, a: int, b: int) -> str:
    start = a % (len(text) + 1)
    return text[:start] + text[start + 1 + b % 12 :]


def _insert(text: str, a: int, b: int) -> str:
    at = a % (len(text) + 1)
    return text[:at] + TOKENS[b % len(TOKENS)] + text[at:]


def _insert_odd(text: str, a: int, b: int) -> str:
    at = a % (len(text) + 1)
    return text[:at] + ODD_CHARACTERS[b % len(ODD_CHARACTERS)] + text[at:]


def _truncate(text: str, a: int, b: int) -> str:
    return text[: a % (len(text) + 1)]


def _duplicate_line(text: str, a: int, b: int) -> str:
    lines = _lines(text)
    k = a % len(lines)
    return "\n".join(lines[: k + 1] + [lines[k]] * (1 + b % 3) + lines[k + 1 :])


def _drop_line(text: str, a: int, b: int) -> str:
    lines = _lines(text)
    del lines[a % len(lines)]
    return "\n".join(lines)


def _shuffle_lines(text: str, a: int, b: int) -> str:
    title, *body = _lines(text)
    random.Random(a).shuffle(body)
    return "\n".join([title, *body])


def _swap_lines(text: str, a: int, b: int) -> str:
    lines = _lines(text)
    i, j = a % len(lines), b % len(lines)
    lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines)


def _replace_word(text: str, a: int, b: int) -> str:
    lines = _lines(text)
    k = a % len(lines)
    words = lines[k].split(" ")
    words[(a // len(lines)) % len(words)] = _VOCABULARY[b % len(_VOCABULARY)]
    lines[k] = " ".join(words)
    return "\n".join(lines)


def _extreme_number(text: str, a: int, b: int) -> str:
    """Replace a word that starts like a number (a value, most often) with one of `NUMBERS`."""
    lines = _lines(text)
    spots = [(k, w) for k, line in enumerate(lines[1:], 1) for w, word in enumerate(line.split(" "))
             if word[:1].isdigit() or word[:2] in ("-1", ".5")]  # fmt: skip
    if not spots:
        return _insert(text, a, b)
    k, w = spots[a % len(spots)]
    words = lines[k].split(" ")
    words[w] = NUMBERS[b % len(NUMBERS)]
    lines[k] = " ".join(words)
    return "\n".join(lines)


def _junk_card(text: str, a: int, b: int) -> str:
    lines = _lines(text)
    picked = random.Random(b)
    card = " ".join(picked.choice(_VOCABULARY) for _ in range(1 + b % 6))
    lines.insert(a % (len(lines) + 1), card)
    return "\n".join(lines)


def _flip_byte(text: str, a: int, b: int) -> str:
    """Damage one byte of the UTF-8 encoding; decode as netlist files are (UTF-8, else Latin-1)."""
    data = bytearray(text.encode("utf-8"))
    if not data:
        return text
    data[a % len(data)] = b % 256
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def _repeat_card(text: str, a: int, b: int) -> str:
    """Repeat one card many times (duplicate names, huge parallel groups)."""
    lines = _lines(text)
    k = a % len(lines)
    return "\n".join(lines[: k + 1] + [lines[k]] * (10 + b % 200) + lines[k + 1 :])


OPERATIONS = {
    "delete": _delete,
    "insert": _insert,
    "insert_odd": _insert_odd,
    "truncate": _truncate,
    "duplicate_line": _duplicate_line,
    "drop_line": _drop_line,
    "shuffle_lines": _shuffle_lines,
    "swap_lines": _swap_lines,
    "replace_word": _replace_word,
    "extreme_number": _extreme_number,
    "junk_card": _junk_card,
    "flip_byte": _flip_byte,
    "repeat_card": _repeat_card,
}


def apply(text: str, plan) -> str:
    """``text`` after every step of ``plan`` in order.

    Examples
    --------
    >>> apply("t\\nR1 a b 1k\\n", [("extreme_number", 0, 2)])
    't\\nR1 a b 1e309\\n'
    """
    for operation, a, b in plan:
        text = OPERATIONS[operation](text, a, b)
    return text


def random_plan(rng: random.Random, *, most: int = 4) -> tuple:
    """A plan of 1 to ``most`` steps drawn from ``rng``."""
    names = sorted(OPERATIONS)
    return tuple((rng.choice(names), rng.randrange(2**20), rng.randrange(2**20)) for _ in range(rng.randint(1, most)))


def plans(*, most: int = 4):
    """A hypothesis strategy of plans of 1 to ``most`` steps."""
    from hypothesis import strategies as st

    step = st.tuples(st.sampled_from(sorted(OPERATIONS)), st.integers(0, 2**20), st.integers(0, 2**20))
    return st.lists(step, min_size=1, max_size=most).map(tuple)
