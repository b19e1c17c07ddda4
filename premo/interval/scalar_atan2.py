"""Compiled ``atan2`` of an interval box (endpoint pairs), the twin of
:func:`premo.interval.elementary.atan2`.

The angle is monotone on each quadrant, so the extreme angles of a box are at its corners
(libm's ``atan2`` widened by :func:`~premo.interval.rounding.libm_down_scalar` /
:func:`~premo.interval.rounding.libm_up_scalar`), unless the box meets the branch cut or
contains the origin; the quadrants met then bound the result.
"""

from __future__ import annotations

from premo.interval import rounding as r
from premo.interval.jit import kernel
from premo.interval.scalar_elem import (
    ATAN2,
    HALF_PI_HI,
    HALF_PI_LO,
    NAN,
    PI_HI,
    PI_LO,
    _max,
    _min,
    libm,
)

__all__ = ["atan2_ii"]


@kernel
def _corner_angle(yy: float, xx: float) -> tuple[float, float]:
    """Enclosure of the angle of the point ``(xx, yy)``; a zero ``yy`` of either sign is 0.

    Points on the axes get the tightest enclosures of 0, pi/2, pi, -pi/2 (libm's value
    widened would be looser, and ``atan2(-0.0, x < 0) = -pi`` is the angle of no point).
    """
    if yy == 0:
        return (PI_LO, PI_HI) if xx < 0 else (0.0, 0.0)
    if xx == 0:
        return (HALF_PI_LO, HALF_PI_HI) if yy > 0 else (-HALF_PI_HI, -HALF_PI_LO)
    c = libm(ATAN2, yy, xx)
    return r.libm_down_scalar(c), r.libm_up_scalar(c)


@kernel
def _atan2_origin(ylo: float, yhi: float, xlo: float, xhi: float) -> tuple[float, float]:
    """Angle hull of a box containing the origin (but not crossing the branch cut)."""
    x_left, x_right = xlo < 0, xhi > 0
    if ylo >= 0:  # upper half-plane: from 0 (x > 0 side) or pi/2 up to pi (x < 0 side)
        lo = 0.0 if x_right else (HALF_PI_LO if yhi > 0 else PI_LO)
        hi = PI_HI if x_left else (HALF_PI_HI if yhi > 0 else 0.0)
        return lo, hi
    if yhi <= 0:  # lower half-plane; y = 0 with x < 0 has the angle +pi
        lo = -PI_HI if x_left else (-HALF_PI_HI if ylo < 0 else 0.0)
        hi = 0.0 if x_right else (-HALF_PI_LO if ylo < 0 else PI_HI)
        if x_left and yhi == 0:
            hi = PI_HI
        return lo, hi
    return -HALF_PI_HI, HALF_PI_HI  # y straddles 0 with x >= 0 only


@kernel
def atan2_ii(ylo: float, yhi: float, xlo: float, xhi: float) -> tuple[float, float]:
    """``atan2([ylo, yhi], [xlo, xhi])``: the hull of the angles of the points of the box.

    Values lie in ``[-pi, pi]``; ``[0, 0] x [0, 0]`` is empty (``atan2(0, 0)`` is
    undefined). A box meeting the negative real axis (the branch cut) gives ``[-pi, pi]``.
    """
    if ylo != ylo or xlo != xlo or (ylo == 0 and yhi == 0 and xlo == 0 and xhi == 0):
        return NAN, NAN
    # the angle is monotone on each quadrant: the extreme angles of the box are at its
    # corners, unless the box meets the branch cut or contains the origin
    c0l, c0h = _corner_angle(ylo, xlo)
    c1l, c1h = _corner_angle(ylo, xhi)
    c2l, c2h = _corner_angle(yhi, xlo)
    c3l, c3h = _corner_angle(yhi, xhi)
    lo = _max(_min(_min(c0l, c1l), _min(c2l, c3l)), -PI_HI)
    hi = _min(_max(_max(c0h, c1h), _max(c2h, c3h)), PI_HI)
    cut = ylo < 0 and yhi >= 0 and xlo < 0
    if ylo == 0 and xlo < 0:  # touches y = 0 from above on the negative x side: pi
        hi = PI_HI
    if cut:
        lo, hi = -PI_HI, PI_HI
    elif ylo <= 0 and yhi >= 0 and xlo <= 0 and xhi >= 0:
        lo, hi = _atan2_origin(ylo, yhi, xlo, xhi)
    # the quadrants met bound the angles; intersecting with them keeps widened libm values
    # from poking past pi/2 or 0 (which also keeps the result isotone)
    right = xlo >= 0
    if right:
        lo, hi = _max(lo, -HALF_PI_HI), _min(hi, HALF_PI_HI)
    if ylo >= 0:
        lo = _max(lo, 0.0)
    if (xhi <= 0 and ylo > 0) or (xhi < 0 and ylo >= 0):
        lo = _max(lo, HALF_PI_LO)
    if xhi <= 0 and yhi < 0:
        hi = _min(hi, -HALF_PI_LO)
    if yhi < 0 or (yhi <= 0 and right):
        hi = _min(hi, 0.0)
    return lo, hi
