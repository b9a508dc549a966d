"""Exporters: a compiled model in the formats other tools read.

``EXPORTERS`` maps a ``netc compile --format`` name to ``(function, binary)``:
the function takes a ``StateSpace`` and returns text (``binary`` False) or
bytes. ``DESCRIPTOR_EXPORTERS`` does the same for the MNA ``Descriptor``
(``--form descriptor``). Each exporter imports its optional dependency inside
the function and maps names a target refuses at the boundary
(``netc.compiler.exporters.names``). A format that is not a model's:
``responses.responses_csv(x, responses, x_name)``, AC and transient responses.

=========  =============================================  =======
format     what                                           module
=========  =============================================  =======
json       DESIGN.md's ``compile`` shape                  (model.to_json)
npz        NumPy arrays, ``allow_pickle=False``           npz
mat        MATLAB/Octave struct (scipy.io)                mat
matlab     ``.m`` script: ``ss(...)`` / ``dss(...)``      matlab
modelica   ``Modelica.Blocks.Continuous.StateSpace``      modelica
latex      state equations and matrices                   latex
spice      the flattened netlist; a reduced model: a      spice, macromodel
           ``.subckt`` of its state equations
=========  =============================================  =======
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

from .jsontext import json_text

__all__ = ["EXPORTERS", "DESCRIPTOR_EXPORTERS", "export", "export_descriptor", "json_text"]


def _deferred(module: str, name: str) -> Callable:
    """The function ``name`` of the exporter ``module``, imported when it is first called.

    Most commands write JSON or text: the other formats' modules (and their
    numpy and scipy imports) are not loaded until one of them is asked for.
    """

    def exporter(item):
        return getattr(importlib.import_module(f"{__name__}.{module}"), name)(item)

    exporter.__name__ = exporter.__qualname__ = name
    exporter.__doc__ = f"``{module}.{name}``, imported on first use."
    return exporter


def _json(model) -> str:
    return json_text(model.to_json())


def _spice(model) -> str:
    """A circuit's model as its flattened netlist; a model without one (a reduced model) as a subcircuit of its
    state equations (``macromodel.model_spice``)."""
    if getattr(model, "circuit", None) is None:
        from .macromodel import model_spice

        return model_spice(model)
    from .spice import circuit_spice

    return circuit_spice(model.circuit)


def _descriptor_json(descriptor) -> str:
    return json_text(descriptor.to_json())


#: format name -> (exporter of a StateSpace, writes bytes)
EXPORTERS: dict[str, tuple[Callable, bool]] = {
    "json": (_json, False),
    "npz": (_deferred("npz", "model_npz"), True),
    "mat": (_deferred("mat", "model_mat"), True),
    "matlab": (_deferred("matlab", "model_matlab"), False),
    "modelica": (_deferred("modelica", "model_modelica"), False),
    "latex": (_deferred("latex", "model_latex"), False),
    "spice": (_spice, False),
}

#: the formats that write every matrix entry as text (refused beyond ``numbers.DENSE_TEXT_LIMIT``;
#: latex writes the corners of a large matrix only)
DENSE_TEXT = frozenset({"json", "modelica"})

#: format name -> (exporter of a Descriptor, writes bytes)
DESCRIPTOR_EXPORTERS: dict[str, tuple[Callable, bool]] = {
    "json": (_descriptor_json, False),
    "matlab": (_deferred("matlab", "descriptor_matlab"), False),
}


def export(model, fmt: str):
    """``model`` (a ``StateSpace``) in format ``fmt``: a str, or bytes for binary formats."""
    function, _ = EXPORTERS[fmt]
    if fmt in DENSE_TEXT:
        from .numbers import check_dense_text

        check_dense_text(model, fmt)
    return function(model)


def export_descriptor(descriptor, fmt: str):
    """``descriptor`` (a ``Descriptor``) in format ``fmt`` of ``DESCRIPTOR_EXPORTERS``."""
    function, _ = DESCRIPTOR_EXPORTERS[fmt]
    return function(descriptor)
