"""Precision design, the inverse of precision analysis (thesis chapter 6).

:func:`~premo.design.paving.pave` is the set-inversion engine (SIVIA over a batched
frontier) and :class:`~premo.design.paving.Paving` its result;
:mod:`premo.design.contractors` holds expression graphs with natural, centered
(mean-value) and forward-backward evaluation, and the planar two-link arm of the thesis.
Dask execution lives in :mod:`premo.design.distributed` and is imported only when asked.
"""

from premo.design.contractors import (
    Expr,
    Function,
    InverseProblem,
    constant,
    planar_two_link,
    variables,
)
from premo.design.paving import MODES, Paving, box_difference, largest_box_in_union, pave

__all__ = [
    "MODES",
    "Expr",
    "Function",
    "InverseProblem",
    "Paving",
    "box_difference",
    "constant",
    "largest_box_in_union",
    "pave",
    "planar_two_link",
    "variables",
]
