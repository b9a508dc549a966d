"""Module attributes imported on first use, so that ``import netc`` stays light (no numpy, scipy or lark)."""

from __future__ import annotations

import importlib

__all__ = ["lazy_attributes"]


def lazy_attributes(package: str, table: dict[str, tuple[str, str]]):
    """A module ``__getattr__`` that imports ``table[name] = (module, attribute)`` when ``name`` is first asked for.

    >>> getattr_ = lazy_attributes("demo", {"sqrt": ("math", "sqrt")})
    >>> getattr_("sqrt")(4.0)
    2.0
    """

    def __getattr__(name: str):
        if name in table:
            module, attribute = table[name]
            return getattr(importlib.import_module(module), attribute)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__
