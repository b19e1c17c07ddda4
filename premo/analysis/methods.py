"""The names of the bounding methods, apart from their code.

:mod:`premo.analysis.forms` implements them and re-exports these names; they live here so
that the command line can list them in ``premo analyze --help`` without importing the
interval core (numba), which the forms need.
"""

from __future__ import annotations

__all__ = ["DEPRECATED_METHODS", "METHODS"]

#: the bounding methods
METHODS = ("auto", "natural", "mean-value", "expm", "taylor")
#: old names of methods, each the same code path as its new one
DEPRECATED_METHODS = {"rodrigues": "natural", "adaptive": "auto"}
