"""Precision design, the inverse of precision analysis (thesis chapter 6).

:func:`~premo.design.paving.pave` is the set-inversion engine (SIVIA over a batched
frontier) and :class:`~premo.design.paving.Paving` its result, with the geometry of box
unions in :mod:`premo.design.boxes`;
:mod:`premo.design.graph` holds expression graphs with their natural and centered
(mean-value) evaluation, :mod:`premo.design.contractors` their forward-backward contraction
and inverse problems on them (the planar two-link arm of the thesis is built in
``examples/two_link_arm.py``). Dask execution lives in :mod:`premo.design.distributed` and
is imported only when asked.
"""

import warnings
from typing import Any

from premo.design.boxes import box_difference, largest_box_in_union
from premo.design.contractors import InverseProblem, contract
from premo.design.graph import Function, Node, constant, cos, sin, sqr, variables
from premo.design.paving import MODES, Paving, PavingProgress, pave

__all__ = [
    "MODES",
    "Function",
    "InverseProblem",
    "Node",
    "Paving",
    "PavingProgress",
    "box_difference",
    "constant",
    "contract",
    "cos",
    "largest_box_in_union",
    "pave",
    "sin",
    "sqr",
    "variables",
]


def __getattr__(name: str) -> Any:
    if name == "Expr":
        warnings.warn(
            "premo.design.Expr is deprecated: it is premo.design.Node (premo.kinematics.expr"
            ".Expr is the parsed expression of model files)",
            DeprecationWarning,
            stacklevel=2,
        )
        return Node
    if name == "planar_two_link":
        raise AttributeError(
            "premo.design.planar_two_link moved to the examples: examples/two_link_arm.py "
            "builds the arm of thesis section 6.1 from premo.design's graph nodes"
        )
    raise AttributeError(f"module 'premo.design' has no attribute {name!r}")
