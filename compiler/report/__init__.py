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
"""

from .discrete import difference_equation, discrete_model_text, discrete_transfer_text
from .kalman import hidden_mode_text, kalman_text
from .model import SHOWN_STATES, descriptor_text, matrix_text, model_text
from .ode import ode_text
from .terms import DIGITS, LATEX, TEXT, complex_number, factor, factors, number, polynomial, signed_sum
from .transfer import fraction_text, natural_modes, transfer_text

__all__ = [
    "DIGITS",
    "LATEX",
    "TEXT",
    "SHOWN_STATES",
    "number",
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
