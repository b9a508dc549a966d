"""Reports: models, transfer functions and equations rendered for people, as text and LaTeX.

The theory modules (``netc.compiler.lti``) return data; this package turns
it into what ``netc`` prints. ``terms`` holds the one precision rule (ten
significant digits) and the one way to write signed sums, polynomials and
their factors, in text or LaTeX; the LaTeX layouts of models and transfer
functions are the ``latex`` exporter (``netc.compiler.exporters.latex``).

=============  ==============================================================
module         what it writes
=============  ==============================================================
``terms``      numbers, signed sums, polynomials, factors (text and LaTeX)
``model``      state-space models and MNA descriptors (``netc compile``)
``transfer``   transfer functions (``netc tf``, ``netc impedance``)
``ode``        differential equations (``netc ode``)
``kalman``     hidden modes and the Kalman decomposition (``netc realize``)
``discrete``   H(z), difference equations, sampled models (``netc discretize``)
=============  ==============================================================

Each name is imported from its module on first use, so a command loads only the
renderers it prints with.
"""

from netc.netlist.lazy import lazy_attributes

__all__ = [
    "DIGITS",
    "LATEX",
    "TEXT",
    "SHOWN_STATES",
    "number",
    "numbers",
    "complex_number",
    "signed_sum",
    "polynomial",
    "factor",
    "factors",
    "matrix_text",
    "model_text",
    "descriptor_text",
    "fraction_text",
    "natural_modes",
    "transfer_text",
    "ode_text",
    "hidden_mode_text",
    "kalman_text",
    "difference_equation",
    "discrete_transfer_text",
    "discrete_model_text",
]

_LAZY = {
    "difference_equation": ("netc.compiler.report.discrete", "difference_equation"),
    "discrete_model_text": ("netc.compiler.report.discrete", "discrete_model_text"),
    "discrete_transfer_text": ("netc.compiler.report.discrete", "discrete_transfer_text"),
    "hidden_mode_text": ("netc.compiler.report.kalman", "hidden_mode_text"),
    "kalman_text": ("netc.compiler.report.kalman", "kalman_text"),
    "SHOWN_STATES": ("netc.compiler.report.model", "SHOWN_STATES"),
    "descriptor_text": ("netc.compiler.report.model", "descriptor_text"),
    "matrix_text": ("netc.compiler.report.model", "matrix_text"),
    "model_text": ("netc.compiler.report.model", "model_text"),
    "ode_text": ("netc.compiler.report.ode", "ode_text"),
    "DIGITS": ("netc.compiler.report.terms", "DIGITS"),
    "LATEX": ("netc.compiler.report.terms", "LATEX"),
    "TEXT": ("netc.compiler.report.terms", "TEXT"),
    "complex_number": ("netc.compiler.report.terms", "complex_number"),
    "factor": ("netc.compiler.report.terms", "factor"),
    "factors": ("netc.compiler.report.terms", "factors"),
    "number": ("netc.compiler.report.terms", "number"),
    "numbers": ("netc.compiler.report.terms", "numbers"),
    "polynomial": ("netc.compiler.report.terms", "polynomial"),
    "signed_sum": ("netc.compiler.report.terms", "signed_sum"),
    "fraction_text": ("netc.compiler.report.transfer", "fraction_text"),
    "natural_modes": ("netc.compiler.report.transfer", "natural_modes"),
    "transfer_text": ("netc.compiler.report.transfer", "transfer_text"),
}

__getattr__ = lazy_attributes("netc.compiler.report", _LAZY)
