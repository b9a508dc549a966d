"""The ``csv`` export of responses: one row per time or frequency point, one or two columns per signal."""

from __future__ import annotations

import csv
import io
from collections.abc import Mapping

import numpy as np

from .numbers import exact_all

__all__ = ["responses_csv", "COMPLEX_FORMS"]

#: how a complex response is split into columns: column suffixes
COMPLEX_FORMS = {"re_im": ("re", "im"), "db_deg": ("mag_db", "phase_deg")}


def _complex_columns(values: np.ndarray, form: str) -> tuple[np.ndarray, np.ndarray]:
    if form == "re_im":
        return values.real, values.imag
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(np.abs(values)), np.degrees(np.angle(values))


def responses_csv(x, responses: Mapping[str, np.ndarray], x_name: str, *, complex_as: str = "re_im") -> str:
    """Responses as CSV text: a header row, then one row per point of ``x``.

    The first column is ``x`` under the header ``x_name`` (``time`` [s] or
    ``freq`` [Hz]). A real response is one column headed by its signal
    (``v(out)``); a complex one (any complex dtype, as AC responses are) is
    two columns, ``SIG re`` and ``SIG im`` for ``complex_as="re_im"``, or
    ``SIG mag_db`` (20 log10 |H|, ``-inf`` at 0) and ``SIG phase_deg``
    (the angle in (-180, 180], not unwrapped) for ``complex_as="db_deg"``.
    Numbers are written exactly; signal names are unchanged (the csv module
    quotes ``v(a,b)``).

    Parameters
    ----------
    x : 1-D array of float, the times [s] or frequencies [Hz]
    responses : signal name -> 1-D array over ``x``, real or complex
    x_name : the first column's header
    complex_as : ``"re_im"`` or ``"db_deg"``

    Returns
    -------
    str
        CSV text with ``\\n`` line ends.

    Raises
    ------
    ValueError
        For an unknown ``complex_as`` or a response whose length is not ``len(x)``.

    Examples
    --------
    >>> import numpy as np
    >>> print(responses_csv([1.0, 1e3], {"v(2)": np.array([1 + 0j, 0.5 - 0.5j])}, "freq"), end="")
    freq,v(2) re,v(2) im
    1.0,1.0,0.0
    1000.0,0.5,-0.5
    """
    if complex_as not in COMPLEX_FORMS:
        raise ValueError(f"complex_as={complex_as!r}: use one of {', '.join(COMPLEX_FORMS)}")
    x = np.asarray(x, dtype=float).reshape(-1)
    header, columns = [x_name], [x]
    for signal, values in responses.items():
        values = np.asarray(values).reshape(-1)
        if values.size != x.size:
            raise ValueError(f"{signal} has {values.size} points, {x_name} has {x.size}")
        if np.iscomplexobj(values):
            header += [f"{signal} {suffix}" for suffix in COMPLEX_FORMS[complex_as]]
            columns += list(_complex_columns(values, complex_as))
        else:
            header.append(signal)
            columns.append(values.astype(float))
    stream = io.StringIO()
    csv.writer(stream, lineterminator="\n").writerow(header)
    rows = zip(*(exact_all(column) for column in columns))  # numbers need no quoting
    stream.write("".join(",".join(row) + "\n" for row in rows))
    return stream.getvalue()
