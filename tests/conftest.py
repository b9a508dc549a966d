"""Test configuration: one BLAS thread, hypothesis profiles, the random profile's seed, the corpus marker.

The default profile is derandomized and keeps no example database, whatever
the environment: every run of ``python -m pytest`` draws the same examples, so
a fresh clone passes or fails as every other clone does, and no failure found
once is replayed from a saved database for ever after.

The random profiles explore instead: ``HYPOTHESIS_PROFILE=random python -m
pytest -m "not slow"`` draws new examples on every run, from a seed chosen
here (or given with ``--hypothesis-seed``) and printed when the session
starts and again in its summary, so that a failure is replayed by running
again with that seed.
``dev`` is the same profile under its older name, and ``long`` draws 2000
examples per test for the fuzzers. docs/testing.md describes both commands.
"""

from __future__ import annotations

import os
import random

# One BLAS thread, as the netc command sets for itself: netc's dense algebra is small, and on a
# busy machine BLAS threads contend (a corpus deck compiled 3 times slower with two). numpy is not
# imported yet when pytest loads this file, so the setting holds for the whole session.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

#: the profile used when ``HYPOTHESIS_PROFILE`` is not set
DEFAULT_PROFILE = "deterministic"

#: examples per property test in the random profile: ten times the deterministic count
RANDOM_EXAMPLES = 600

_COMMON = {"deadline": None, "database": None, "suppress_health_check": [HealthCheck.too_slow]}
_PROFILES = {
    "deterministic": {"derandomize": True, "max_examples": 60},
    "ci": {"derandomize": True, "max_examples": 60},
    "random": {"derandomize": False, "max_examples": RANDOM_EXAMPLES, "print_blob": True},
    "dev": {"derandomize": False, "max_examples": RANDOM_EXAMPLES, "print_blob": True},
    "long": {"derandomize": False, "max_examples": 2000, "print_blob": True},
}
for _name, _options in _PROFILES.items():
    settings.register_profile(_name, **_COMMON, **_options)


def _load(name: str, where: str) -> None:
    if name not in _PROFILES:
        raise pytest.UsageError(f"{where}={name!r}: use one of {', '.join(_PROFILES)}")
    settings.load_profile(name)


def _is_random() -> bool:
    return not settings.default.derandomize


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config: pytest.Config) -> None:
    """Register the corpus marker; give a random profile a seed unless ``--hypothesis-seed`` gave one.

    Runs before hypothesis's own ``pytest_configure``, which reads the seed, and
    before the test modules are imported (some read ``settings.default``).
    """
    _load(os.environ.get("HYPOTHESIS_PROFILE") or DEFAULT_PROFILE, "HYPOTHESIS_PROFILE")
    config.addinivalue_line(
        "markers", "corpus: checks a public deck of ../shared/corpus against ngspice (skipped when it is absent)"
    )
    if getattr(config.option, "hypothesis_profile", None):
        _load(config.option.hypothesis_profile, "--hypothesis-profile")
    if _is_random() and getattr(config.option, "hypothesis_seed", None) is None:
        config.option.hypothesis_seed = str(random.SystemRandom().randrange(2**32))


def _replay_line(config: pytest.Config) -> str:
    profile, seed = settings.get_current_profile_name(), config.option.hypothesis_seed
    return (
        f"hypothesis profile {profile!r}, seed {seed}; replay with "
        f"HYPOTHESIS_PROFILE={profile} python -m pytest --hypothesis-seed={seed} [TESTS]"
    )


def pytest_report_header(config: pytest.Config) -> str | None:
    if _is_random():
        return None  # pytest_sessionstart prints the seed, even under -q
    return f"hypothesis profile {settings.get_current_profile_name()!r} (derandomized, no example database)"


def pytest_sessionstart(session: pytest.Session) -> None:
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if _is_random() and reporter is not None:
        reporter.write_line(_replay_line(session.config))


def pytest_terminal_summary(terminalreporter, exitstatus: int, config: pytest.Config) -> None:
    if _is_random():
        terminalreporter.write_line(_replay_line(config))
