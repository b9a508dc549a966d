"""The course samples as a fuzzing corpus, and a seeded stream of their mutations."""

from __future__ import annotations

import random
from collections.abc import Iterator
from pathlib import Path

from tests.fuzz.mutations import apply, random_plan

__all__ = ["SAMPLES", "TEXTS", "mutated_samples"]

SAMPLES = sorted(Path(__file__).parents[2].joinpath("samples").glob("*.cir"))
#: sample file name -> its text
TEXTS = {path.name: path.read_text(encoding="utf-8") for path in SAMPLES}


def mutated_samples(count: int, *, seed: int = 0, most: int = 4) -> Iterator[tuple[str, tuple, str]]:
    """``count`` mutations ``(sample name, plan, text)`` drawn from ``random.Random(seed)``; the same every run."""
    rng = random.Random(seed)
    names = sorted(TEXTS)
    for _ in range(count):
        name = rng.choice(names)
        plan = random_plan(rng, most=most)
        yield name, plan, apply(TEXTS[name], plan)
