"""Run ngspice in batch mode and read its results by netc signal name: the differential tests' reference.

Every run writes a deck to a fresh temporary directory: the circuit cards of the
netlist (its own analyses, outputs, control blocks and ``.end`` dropped; netc's
op-amp extension rewritten by :func:`to_ngspice`) followed by a ``.control``
block that runs the analyses and ``write``\\ s a binary rawfile, which is read
back exactly (doubles, complex as real + imaginary).

Signals are netc's: ``v(n)``, ``v(a,b)`` and ``i(X)`` for any two-terminal
element X at the top level, in SPICE's sign (from X's first node through X to
its second). ngspice 39 keeps branch currents only for V, L, E and H (rawfile
vectors ``i(v1)``, ``i(l1)``, ...); the device vector ``@r1[i]`` exists for
``op`` and ``tran`` but not for ``ac``. So the current of every other element
(R, C, G, F, I, B) is read from a 0 V source ``vnetc_sense_X`` added in series:
X's first node is split into ``netc_sense_X`` (an ``.ic`` on the split node is
copied to the new one, so that ``uic`` starts both alike).

ngspice behaviours this module relies on or hides: node and element names are
lower-cased; ``gnd`` is ground; ``v(0)`` is not a vector (ground reads as 0
here); ngspice does not stop on a singular matrix but falls back to gmin and
source stepping and a "transient op", so a warning of a singular matrix is
raised as an error here; a ``dec`` sweep's frequencies are ngspice's own
(repeated multiplication), so compare at the frequencies returned. ``~/.spiceinit``
is not read (``HOME`` points to the temporary directory).
"""

from __future__ import annotations

import os
import re
import shutil
import statistics
import subprocess
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._deck import _DROPPED_CARDS, IDEAL_OPAMP_GAIN, Probe, _keyword, _logical_cards, prepare_deck, to_ngspice

__all__ = [
    "IDEAL_OPAMP_GAIN",
    "NgspiceError",
    "available",
    "to_ngspice",
    "run_op",
    "run_ac",
    "run_dc",
    "run_tran",
    "tran_grid",
    "timed",
]

_EXECUTABLE = "ngspice"
_FAILURE = re.compile(
    r"^\s*error|singular matrix|aborted|timestep too small|simulation interrupted",
    re.IGNORECASE | re.MULTILINE,
)
_SWEEPS = ("dec", "oct", "lin")


class NgspiceError(RuntimeError):
    """ngspice failed, timed out, or did not produce what was asked; carries its output."""

    def __init__(self, message: str, *, stdout: str = "", stderr: str = "") -> None:
        super().__init__(f"{message}\nngspice stderr:\n{stderr.strip()}" if stderr.strip() else message)
        self.stdout = stdout
        self.stderr = stderr


@dataclass(frozen=True)
class _Plot:
    """One plot of a rawfile: its name and its vectors (lower-case names) in file order."""

    name: str
    vectors: dict[str, np.ndarray]

    @property
    def scale(self) -> np.ndarray:
        """The first vector: time, frequency or the swept source."""
        return next(iter(self.vectors.values()))


def available() -> bool:
    """Whether an ``ngspice`` executable is on the PATH."""
    return shutil.which(_EXECUTABLE) is not None


# -- rawfile -------------------------------------------------------------------------


def _read_header(header: str) -> tuple[str, bool, int, list[str]]:
    """Plot name, complex flag, number of points and variable names of one rawfile header."""
    fields, names, in_variables = {}, [], False
    for line in header.splitlines():
        if in_variables and line.startswith(("\t", " ")):
            names.append(line.split()[1].lower())
            continue
        key, _, value = line.partition(":")
        fields[key.strip().lower()], in_variables = value.strip(), key.strip() == "Variables"
    complex_ = "complex" in fields.get("flags", "").lower()
    return fields.get("plotname", ""), complex_, int(fields["no. points"]), names


def _read_rawfile(data: bytes) -> list[_Plot]:
    """Every plot of a binary rawfile (ngspice writes little-endian doubles, complex as pairs)."""
    plots, position, marker = [], 0, b"Binary:\n"
    while position < len(data):
        start = data.index(marker, position) + len(marker)
        name, complex_, points, names = _read_header(data[position:start].decode("latin-1"))
        dtype = np.dtype("<c16" if complex_ else "<f8")
        values = np.frombuffer(data, dtype, count=points * len(names), offset=start)
        values = values.reshape(points, len(names))
        plots.append(_Plot(name, {n: values[:, i].copy() for i, n in enumerate(names)}))
        position = start + values.nbytes
    return plots


# -- running ---------------------------------------------------------------------------


def _run(deck: list[str], raw: Path, *, timeout: float, cwd: Path | None) -> tuple[list[_Plot], str]:
    """Run a deck whose control block writes the rawfile ``raw``; return its plots and ngspice's stderr."""
    path = raw.with_name("deck.cir")
    path.write_text("\n".join(deck) + "\n")
    result = _execute([_EXECUTABLE, "-b", str(path)], timeout=timeout, cwd=cwd or raw.parent, home=raw.parent)
    _check(result)
    if not raw.exists():
        raise NgspiceError("ngspice wrote no results", stdout=result.stdout, stderr=result.stderr)
    return _read_rawfile(raw.read_bytes()), result.stderr


def _check(result: subprocess.CompletedProcess) -> None:
    """Raise when ngspice exited with an error or reported one (it often exits 0 regardless)."""
    if result.returncode != 0 or _FAILURE.search(result.stderr):
        raise NgspiceError(
            f"ngspice failed (exit status {result.returncode})", stdout=result.stdout, stderr=result.stderr
        )


def _execute(command: list[str], *, timeout: float, cwd: Path, home: Path) -> subprocess.CompletedProcess:
    """Run ngspice without standard input, with ``HOME`` at ``home`` so no ``~/.spiceinit`` is read."""
    try:
        return subprocess.run(
            command,
            cwd=cwd,
            env={**os.environ, "HOME": str(home)},
            stdin=subprocess.DEVNULL,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired as exc:
        raise NgspiceError(f"ngspice did not finish within {timeout} s", stderr=_text(exc.stderr)) from exc


def _text(output: bytes | str | None) -> str:
    return output.decode(errors="replace") if isinstance(output, bytes) else output or ""


def _simulate(
    netlist_text: str,
    signals: Sequence[str],
    analyses: Sequence[str],
    *,
    plot_name: str,
    setup: Sequence[str] = (),
    timeout: float,
    cwd: Path | None,
) -> tuple[list[_Plot], dict[str, Probe]]:
    """Run ``analyses`` (control commands, each followed by a ``write``) after ``setup``.

    Checks that ngspice wrote one plot named ``plot_name`` per analysis.
    """
    title, cards, probes = prepare_deck(netlist_text, list(signals))
    with tempfile.TemporaryDirectory(prefix="netc-ngspice-") as tmp:
        raw = Path(tmp) / "out.raw"
        writes = [line for analysis in analyses for line in (analysis, f"write {raw}")]
        control = [".control", "set filetype=binary", "set appendwrite", *setup, *writes, "quit", ".endc"]
        plots, stderr = _run([title, *cards, *control, ".end"], raw, timeout=timeout, cwd=cwd)
    if len(plots) != len(analyses) or any(plot.name.lower() != plot_name.lower() for plot in plots):
        found = [plot.name for plot in plots]
        message = f"expected {len(analyses)} plot(s) {plot_name!r}, ngspice wrote {found}"
        raise NgspiceError(message, stderr=stderr)
    return plots, probes


def _values(plot: _Plot, probes: dict[str, Probe]) -> dict[str, np.ndarray]:
    """Each signal's vector in a plot (ground and missing terms of a difference read as zero)."""
    return {signal: _vector(plot, p.plus) - _vector(plot, p.minus) for signal, p in probes.items()}


def _vector(plot: _Plot, name: str | None) -> np.ndarray:
    if name is None:
        return np.zeros_like(plot.scale)
    if name not in plot.vectors:
        known = ", ".join(n for n in plot.vectors if n != next(iter(plot.vectors)))
        raise NgspiceError(f"ngspice has no vector {name} (it has {known})")
    return plot.vectors[name]


def _number(value: float) -> str:
    """A float as ngspice reads it back exactly (17 significant digits)."""
    return f"{float(value):.17g}"


# -- analyses -------------------------------------------------------------------------


def run_op(
    netlist_text: str, signals: Sequence[str], *, timeout: float = 60.0, cwd: Path | None = None
) -> dict[str, float]:
    """DC operating point of every signal, by ngspice's ``op``.

    Parameters
    ----------
    netlist_text : str
        The netlist (netc's dialect; its own analyses are ignored).
    signals : sequence of str
        ``v(n)``, ``v(a,b)``, ``i(X)``.
    timeout : float
        Seconds before ngspice is stopped.
    cwd : Path, optional
        Directory ngspice runs in (for relative ``.include`` paths); default the temporary one.

    Returns
    -------
    dict
        Signal -> value [V or A].

    Raises
    ------
    NgspiceError
        When ngspice fails, finds a singular matrix or times out.
    ValueError
        For a signal that cannot be read or names no element.
    """
    plots, probes = _simulate(netlist_text, signals, ["op"], plot_name="Operating Point", timeout=timeout, cwd=cwd)
    return {signal: float(value[0]) for signal, value in _values(plots[0], probes).items()}


def run_ac(
    netlist_text: str,
    signals: Sequence[str],
    sweep: tuple[str, int, float, float] | Sequence[float] | np.ndarray = ("dec", 10, 1.0, 1e6),
    *,
    timeout: float = 120.0,
    cwd: Path | None = None,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Small-signal AC response of every signal, by ngspice's ``ac``.

    Parameters
    ----------
    netlist_text : str
        The netlist; its sources' ``AC mag [phase]`` drive the response (SPICE semantics).
    signals : sequence of str
        ``v(n)``, ``v(a,b)``, ``i(X)``.
    sweep : tuple or sequence of float
        ``(kind, points, fstart, fstop)`` with kind ``"dec"``, ``"oct"`` or ``"lin"``
        (one ``ac`` analysis), or explicit frequencies [Hz] (one ``ac lin 1 f f`` each).
    timeout, cwd
        As for :func:`run_op`.

    Returns
    -------
    freqs : ndarray
        The frequencies ngspice used [Hz].
    responses : dict
        Signal -> complex ndarray over ``freqs``.

    Raises
    ------
    NgspiceError, ValueError
        As for :func:`run_op`.
    """
    if len(sweep) == 4 and isinstance(sweep[0], str):
        kind, points, fstart, fstop = sweep
        if kind.lower() not in _SWEEPS:
            raise ValueError(f"sweep kind {kind!r}: use one of {_SWEEPS}")
        commands = [f"ac {kind.lower()} {int(points)} {_number(fstart)} {_number(fstop)}"]
    else:
        commands = [f"ac lin 1 {_number(f)} {_number(f)}" for f in np.asarray(sweep, dtype=float)]
    plots, probes = _simulate(netlist_text, signals, commands, plot_name="AC Analysis", timeout=timeout, cwd=cwd)
    freqs = np.concatenate([plot.scale.real for plot in plots])
    values = [_values(plot, probes) for plot in plots]
    return freqs, {signal: np.concatenate([v[signal] for v in values]) for signal in probes}


def run_dc(
    netlist_text: str,
    signals: Sequence[str],
    source: str,
    start: float,
    stop: float,
    step: float,
    *,
    timeout: float = 60.0,
    cwd: Path | None = None,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """DC sweep of one independent source, by ngspice's ``dc``.

    Parameters
    ----------
    netlist_text, signals
        As for :func:`run_op`.
    source : str
        Name of the swept V or I source.
    start, stop, step : float
        Sweep of the source's DC value [V or A].
    timeout, cwd
        As for :func:`run_op`.

    Returns
    -------
    values : ndarray
        The source values ngspice used.
    responses : dict
        Signal -> ndarray over ``values``.
    """
    command = f"dc {source} {_number(start)} {_number(stop)} {_number(step)}"
    plots, probes = _simulate(
        netlist_text, signals, [command], plot_name="DC transfer characteristic", timeout=timeout, cwd=cwd
    )
    return plots[0].scale.copy(), _values(plots[0], probes)


def tran_grid(tstep: float, tstop: float, tstart: float = 0.0) -> np.ndarray:
    """The output grid of a transient run: ``tstart + k * tstep`` up to ``tstop`` [s]."""
    count = int(np.floor((tstop - tstart) / tstep + 1e-9)) + 1
    return np.minimum(tstart + tstep * np.arange(count), tstop)


def run_tran(
    netlist_text: str,
    signals: Sequence[str],
    tstep: float,
    tstop: float,
    tstart: float = 0.0,
    tmax: float | None = None,
    uic: bool = False,
    *,
    reltol: float = 1e-5,
    abstol: float = 1e-12,
    vntol: float = 1e-9,
    method: str = "gear",
    timeout: float = 300.0,
    cwd: Path | None = None,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Transient response of every signal on the exact ``tstep`` grid, by ngspice's ``tran``.

    ngspice runs ``tran tstep tstop 0 tmax [uic]`` (from 0 whatever ``tstart``, since
    ngspice's first saved point after a ``tstart`` is not ``tstart`` itself), and its
    accepted time points (PULSE and PWL corners among them, as ngspice breaks there)
    are interpolated linearly onto :func:`tran_grid` here; ngspice's ``linearize`` is
    not used. The defaults are a tight run (gear, reltol 1e-5, ``tmax = tstep / 100``).
    On 40 generated circuits (PULSE input, 500 points over five slowest time
    constants) it stays within 4e-5 of full scale of a run three times finer
    with reltol 1e-7; ``tmax = tstep / 10`` strays up to 2.4e-3 (gear's damping
    of lightly damped modes) and ngspice's defaults up to 2.7e-2. The step
    bound, not reltol, sets the accuracy: reltol 1e-6 gives the same numbers
    but makes ngspice abort ("Timestep too small") at PULSE corners on 4 of 60
    generated circuits with a capacitor straight across the pulsed source, as
    do reltol 1e-9 and a smaller ``trtol``. ``tstep`` is also what ngspice takes
    for a PULSE's omitted rise and fall times, so pass the netlist's own ``tstep``.

    Parameters
    ----------
    netlist_text, signals
        As for :func:`run_op`.
    tstep, tstop, tstart : float
        Output grid [s]: ``tstart + k * tstep`` up to ``tstop``.
    tmax : float, optional
        Largest internal step [s]; None gives ``tstep / 100`` (ngspice's own default
        is ``min(tstep, (tstop - tstart) / 50)``).
    uic : bool
        Start from ``IC=``/``.ic`` instead of the DC operating point.
    reltol, abstol, vntol : float
        ngspice's tolerances (relative; [A]; [V]); ngspice's defaults are 1e-3, 1e-12, 1e-6.
    method : {"gear", "trap"}
        ngspice's integration method (its default is trap).
    timeout, cwd
        As for :func:`run_op`.

    Returns
    -------
    time : ndarray
        :func:`tran_grid` ``(tstep, tstop, tstart)`` [s].
    responses : dict
        Signal -> ndarray over ``time``.
    """
    if method not in ("gear", "trap"):
        raise ValueError(f"method {method!r}: use 'gear' or 'trap'")
    tmax = tstep / 100 if tmax is None else tmax
    tolerances = f"reltol={_number(reltol)} abstol={_number(abstol)} vntol={_number(vntol)}"
    options = f"option {tolerances} method={method}"
    command = f"tran {_number(tstep)} {_number(tstop)} 0 {_number(tmax)}" + (" uic" if uic else "")
    plots, probes = _simulate(
        netlist_text,
        signals,
        [command],
        plot_name="Transient Analysis",
        setup=[options],
        timeout=timeout,
        cwd=cwd,
    )
    raw_time, grid = plots[0].scale, tran_grid(tstep, tstop, tstart)
    keep = np.append(np.diff(raw_time) > 0, True)  # a repeated time point keeps its last value
    return grid, {s: np.interp(grid, raw_time[keep], v[keep]) for s, v in _values(plots[0], probes).items()}


def timed(
    netlist_path: str | os.PathLike,
    analysis_lines: Sequence[str],
    *,
    repeat: int = 3,
    timeout: float = 600.0,
) -> float:
    """Whole-process wall time of ``ngspice -b`` on a netlist, median of ``repeat`` runs [s].

    The netlist's own analyses and outputs are replaced by ``analysis_lines``
    (dot cards such as ``".ac dec 100 1 1e6"``), op-amps are rewritten by
    :func:`to_ngspice`, and ngspice writes every vector to a binary rawfile
    (``-r``), as a simulator run that keeps its results does.

    Raises
    ------
    NgspiceError
        When a run fails or times out.
    """
    title, cards, _ = prepare_deck(Path(netlist_path).read_text(), [])
    with tempfile.TemporaryDirectory(prefix="netc-ngspice-") as tmp:
        path, raw = Path(tmp) / "deck.cir", Path(tmp) / "out.raw"
        path.write_text("\n".join([title, *cards, *analysis_lines, ".end", ""]))
        command = [_EXECUTABLE, "-b", "-r", str(raw), str(path)]
        cwd = Path(netlist_path).resolve().parent
        seconds = [_timed_run(command, timeout=timeout, cwd=cwd, home=Path(tmp)) for _ in range(repeat)]
    return statistics.median(seconds)


def _timed_run(command: list[str], *, timeout: float, cwd: Path, home: Path) -> float:
    start = time.perf_counter()
    result = _execute(command, timeout=timeout, cwd=cwd, home=home)
    seconds = time.perf_counter() - start
    _check(result)
    return seconds


# -- whole decks -----------------------------------------------------------------------

__all__ += ["DeckRun", "deck_cards", "run_deck"]

#: ngspice's analysis cards that :func:`prepare_deck` keeps but a whole-deck run must not run
_MORE_ANALYSES = frozenset({".sp", ".pss"})


def deck_cards(netlist_text: str, *, keep: Sequence[str] = ()) -> tuple[str, list[str]]:
    """The title and circuit cards of an ngspice deck as written, for :func:`run_deck`.

    ``+`` continuations are joined to their cards; control blocks, analyses,
    outputs and everything from ``.end`` on are dropped, except the first card
    of each dot card named in ``keep`` (such as ``".ac"``). Nothing is
    rewritten: netc's op-amp extension is not ngspice's dialect.

    Examples
    --------
    >>> deck_cards("rc\\nR1 1 0 1k\\n+ tc1=0\\n.ac dec 1 1 10\\n.tran 1 2\\n.end", keep=[".ac"])
    ('rc', ['R1 1 0 1k tc1=0', '.ac dec 1 1 10'])
    """
    title, cards = _logical_cards(netlist_text)
    kept, seen, in_control = [], set(), False
    for card in cards:
        keyword = _keyword(card)
        if keyword == ".end":
            break
        if keyword in (".control", ".endc"):
            in_control = keyword == ".control"
        elif in_control or ((keyword in _DROPPED_CARDS or keyword in _MORE_ANALYSES) and keyword not in keep):
            continue
        elif keyword in keep and keyword in seen:
            continue
        else:
            seen.add(keyword)
            kept.append(card)
    return title, kept


@dataclass(frozen=True)
class DeckRun:
    """What one ngspice run of a whole deck produced: its plots in order, what it printed, its exit status.

    ``plots`` holds ``(plot name, {vector name: values})`` pairs, vector names
    lower case as the rawfile has them (``v(n)``, ``i(v1)``, ``i(v.x1.v2)``).
    """

    plots: tuple[tuple[str, dict[str, np.ndarray]], ...]
    stdout: str
    stderr: str
    returncode: int

    @property
    def failure(self) -> str | None:
        """The first line that says ngspice failed (or its exit status), None when it did not."""
        for line in self.stderr.splitlines():
            if _FAILURE.search(line):
                return line.strip()
        return None if self.returncode == 0 else f"ngspice exited with status {self.returncode}"


def run_deck(
    title: str,
    cards: Sequence[str],
    analyses: Sequence[str],
    *,
    setup: Sequence[str] = (),
    timeout: float = 120.0,
    cwd: Path | None = None,
) -> DeckRun:
    """Run circuit cards as they are, then a control block; never raise for ngspice's own errors.

    Unlike :func:`run_op` and its siblings this neither rewrites the cards nor
    decides what counts as success: the caller reads :attr:`DeckRun.failure`,
    the plots and ngspice's output (``setup`` may be ``listing e``, which prints
    the flattened circuit on standard output). Every analysis command is
    followed by a ``write`` of all its vectors, so a run that fails part of
    the way keeps the plots written before.

    Parameters
    ----------
    title : str
        The deck's first line.
    cards : sequence of str
        Circuit cards, without a control block or ``.end`` (dot cards such as
        ``.ac`` may stay: an analysis command ``run`` runs them).
    analyses : sequence of str
        Control commands that each make one plot (``op``, ``run``, ``ac dec 10 1 1k``).
    setup : sequence of str
        Control commands run first, with no plot of their own.
    timeout, cwd
        As for :func:`run_op`.

    Raises
    ------
    NgspiceError
        Only when ngspice did not finish within ``timeout``.
    """
    with tempfile.TemporaryDirectory(prefix="netc-ngspice-") as tmp:
        raw, path = Path(tmp) / "out.raw", Path(tmp) / "deck.cir"
        writes = [line for analysis in analyses for line in (analysis, f"write {raw}")]
        control = [".control", "set filetype=binary", "set appendwrite", *setup, *writes, "quit", ".endc"]
        path.write_text("\n".join([title, *cards, *control, ".end"]) + "\n")
        result = _execute([_EXECUTABLE, "-b", str(path)], timeout=timeout, cwd=cwd or Path(tmp), home=Path(tmp))
        plots = _read_rawfile(raw.read_bytes()) if raw.exists() else []
    return DeckRun(tuple((p.name, p.vectors) for p in plots), result.stdout, result.stderr, result.returncode)
