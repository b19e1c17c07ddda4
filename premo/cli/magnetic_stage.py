"""The agent position error that the driver stage's own precision guarantees (thesis 7.7.2).

The driver magnet rides on the tool of an xy-theta stage model: the tool frame is the
driver's, its origin the centre of the driver's top face and its z axis the driver's axis.
premo's interval analysis bounds that tool's pose over the stage's tolerances. The field
moves rigidly with the driver, so the agent's centre keeps its place ``q = (r, h)`` in the
driver's frame: ``r`` the equilibrium's offset from the axis, enclosed from magpylib's force
(:func:`premo.microagent.magnetic.equilibrium_box`), ``h`` the centre's height above the
top face. The agent's position error in the stage plane is then the x, y part of
``(p - p0) + (R - R0) q`` for the tool's position ``p`` and rotation ``R`` (nominal ``p0``,
``R0``). Two enclosures of it are computed in interval arithmetic and intersected: one with
the transform box's rotation entries, one with ``|(R - R0) q| <= |delta| |q|`` for the
rotation-error vector ``delta`` of ``R R0^T``. Lengths go into the model's unit and back by
the unit's exact factor. The box holds every error the stage's tolerances allow, for every
configuration of the model and every offset in the equilibrium boxes.

A tilt of the driver moves the agent through the lever ``h``, which overstates what a tilted
magnet does to the equilibrium on the flat arena (magpylib: 0.16 um per 10 mrad on the
axis, against 7.5 um for the lever). A change of the gap (the tool's z error) is not
counted: for vertical poles it moves no equilibrium (axisymmetry); for horizontal poles it
moves the two minima along the axis, and the report gives the tool's z error so that it
can be judged.

This lives in the command line's layer because it joins :mod:`premo.analysis` and
:mod:`premo.microagent`, which are independent of each other.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

import premo.interval as interval
from premo.errors import PremoError
from premo.interval.exact import Exact

__all__ = ["stage_error"]

Box2 = tuple[np.ndarray, np.ndarray]


def _metres(unit: str, model: str | Path) -> Exact:
    """The exact number of metres in one model length unit."""
    from premo.units import LENGTH_UNITS, parse_exact

    if LENGTH_UNITS.get(unit) is None:
        raise PremoError(f"{model}: units.length: expected m, mm, um or nm, got {unit!r}")
    return parse_exact(f"1 {unit}", "length", "m", "rad")


def _offset(box: Box2, height: float, factor: Exact) -> interval.Interval:
    """The agent centre's enclosure (3,) in the driver's frame, in model units."""
    lo = [*box[0], height]
    hi = [*box[1], height]
    # the floats themselves, exactly (not the decimals they print as)
    pairs = [
        (Exact(Fraction(float(a)), Fraction(float(b))) / factor).enclose()
        for a, b in zip(lo, hi, strict=True)
    ]
    return interval.interval([p[0] for p in pairs], [p[1] for p in pairs])


def _error(b: Any, q: interval.Interval) -> interval.Interval:
    """The agent's error box (N, 2), model units, for one offset enclosure ``q`` (3,)."""
    r0 = np.asarray(b.nominal)[:, :3, :3]
    moved = interval.sub(b.position, np.asarray(b.nominal)[:, :3, 3])
    turned = interval.sub(b.transform[:, :3, :3], r0)
    by_entries = interval.add(moved, interval.matmul(turned, q))
    # |R R0^T - I| <= |delta| on any vector, here R0 q (R0 is orthogonal to rounding only)
    angle = interval.norm2(b.orientation_error)
    reach = interval.sup(interval.mul(angle, interval.norm2(interval.matmul(r0, q))))
    by_norm = interval.add(moved, interval.interval(-reach[:, None], reach[:, None]))
    return interval.intersection(by_entries, by_norm)[:, :2]


def stage_error(model: str | Path, offsets: Sequence[Box2], height: float = 0.0) -> dict[str, Any]:
    """Guaranteed agent position error (m) from the stage model's tolerances.

    Parameters
    ----------
    model : path
        A premo model file of the stage; its tool frame is the driver's (module docstring).
    offsets : sequence of (ndarray (2,), ndarray (2,))
        Boxes ``(lo, hi)`` (m) that hold the equilibria the agent may sit in, driver frame.
    height : float
        Height of the agent's centre above the driver's top face (m).

    Returns
    -------
    dict
        ``x_m``, ``y_m``: the error intervals ``[lo, hi]`` over every configuration and
        offset; ``radius_m``: an upper bound of the distance; ``angle_rad``: the bound on
        the tool's rotation error; ``z_m``: the tool's z error; ``stage``; ``configurations``.
    """
    from premo.analysis.chain import load_model

    chain = load_model(str(model))
    factor = _metres(chain.model.units["length"], model)
    scale = interval.interval(*factor.enclose())
    b = chain.bounds(method="auto")
    boxes = [_error(b, _offset(box, height, factor)) for box in offsets]
    error = interval.mul(interval.hull(interval.stack(boxes), axis=(0, 1)), scale)
    z = interval.mul(
        interval.hull(interval.sub(b.position[:, 2], np.asarray(b.nominal)[:, 2, 3])), scale
    )
    lo, hi = np.asarray(error.lo), np.asarray(error.hi)
    far = interval.sup(interval.norm2(interval.interval(np.maximum(abs(lo), abs(hi)))))
    return {
        "stage": chain.model.name,
        "configurations": int(np.asarray(b.nominal).shape[0]),
        "x_m": [float(lo[0]), float(hi[0])],
        "y_m": [float(lo[1]), float(hi[1])],
        "radius_m": float(far),
        "angle_rad": float(interval.sup(interval.hull(interval.norm2(b.orientation_error)))),
        "z_m": [float(z.lo), float(z.hi)],
    }
