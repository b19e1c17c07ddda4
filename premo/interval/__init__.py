"""premo's rigorous, vectorized interval core (IEEE Std 1788-2015, set-based, bare).

An :class:`Interval` is an array of closed real intervals held as two float64 endpoint
arrays; every operation of this package returns an enclosure of the exact set image, with
endpoints rounded outward in :mod:`premo.interval.rounding` (and only there). This package
imports numpy and nothing else of premo (scipy only in the float context's matrix
exponential, on use). The arithmetic contexts (:mod:`premo.interval.ctx`) and the dual
numbers (:mod:`premo.interval.dual`, :mod:`premo.interval.sparse_dual`) run code written
once on floats, intervals and derivatives.

Operation names follow the standard: ``add sub mul div recip sqr sqrt pown exp log sin cos
tan asin acos atan atan2 abs min max``, ``intersection convex_hull``, predicates ``is_empty
is_entire subset interior disjoint equal contains``, numeric ``inf sup mid rad wid mag mig``.
"""

from premo.interval.arithmetic import (
    abs,
    add,
    div,
    fma,
    mag,
    max,
    mig,
    min,
    mul,
    neg,
    pos,
    pown,
    recip,
    sqr,
    sqrt,
    sub,
    sum,
)
from premo.interval.array import (
    Interval,
    as_interval,
    broadcast_arrays,
    concatenate,
    stack,
    where,
)
from premo.interval.elementary import acos, asin, atan, atan2, cos, exp, log, sin, tan
from premo.interval.rounding import get_rounding, rounding_mode, set_rounding
from premo.interval.sets import (
    bisect,
    contains,
    convex_hull,
    disjoint,
    empty,
    entire,
    equal,
    hull,
    hull_of_points,
    inf,
    interior,
    intersection,
    interval,
    is_empty,
    is_entire,
    is_singleton,
    mid,
    rad,
    subdivide,
    subset,
    sup,
    volume,
    wid,
    widest_component,
)

__all__ = [
    "Interval",
    "abs",
    "acos",
    "add",
    "as_interval",
    "asin",
    "atan",
    "atan2",
    "bisect",
    "broadcast_arrays",
    "concatenate",
    "contains",
    "convex_hull",
    "cos",
    "disjoint",
    "div",
    "empty",
    "entire",
    "equal",
    "exp",
    "fma",
    "get_rounding",
    "hull",
    "hull_of_points",
    "inf",
    "interior",
    "intersection",
    "interval",
    "is_empty",
    "is_entire",
    "is_singleton",
    "log",
    "mag",
    "max",
    "mid",
    "mig",
    "min",
    "mul",
    "neg",
    "pos",
    "pown",
    "rad",
    "recip",
    "rounding_mode",
    "set_rounding",
    "sin",
    "sqr",
    "sqrt",
    "stack",
    "sub",
    "subdivide",
    "subset",
    "sum",
    "sup",
    "tan",
    "volume",
    "where",
    "wid",
    "widest_component",
]

# ---- reverse operations (IEEE 1788 10.5.4), for contractors: premo.interval.reverse ----
from premo.interval.reverse import (
    abs_rev,
    add_rev,
    cos_rev,
    mul_rev,
    mul_rev_to_pair,
    neg_rev,
    sin_rev,
    sqr_rev,
    sub_rev1,
    sub_rev2,
)

__all__ += [
    "abs_rev",
    "add_rev",
    "cos_rev",
    "mul_rev",
    "mul_rev_to_pair",
    "neg_rev",
    "sin_rev",
    "sqr_rev",
    "sub_rev1",
    "sub_rev2",
]

# ---- interval linear algebra and the matrix exponential: premo.interval.linalg, .expm ----
from premo.interval.expm import expm  # noqa: E402
from premo.interval.linalg import cross, dot, eye, hat, matmul, matmul_midrad, norm2, vee  # noqa: E402

__all__ += [
    "cross",
    "dot",
    "expm",
    "eye",
    "hat",
    "matmul",
    "matmul_midrad",
    "norm2",
    "vee",
]

# the notebook form of Interval (installed by the module, like the operators)
from premo.interval import html as _html  # noqa: E402, F401
