"""The agent position error that the driver stage's own precision guarantees (thesis 7.7.2).

The driver magnet rides on the tool of an xy-theta stage model: the tool frame is the
driver's, its origin the centre of the driver's top face and its z axis the driver's axis.
premo's interval analysis bounds that tool's pose over the stage's tolerances. At a given
gap the field moves rigidly with the driver, so the agent's centre keeps its place
``q = (r, h)`` in the driver's frame: ``r`` the equilibrium's offset from the axis, enclosed from
magpylib's force (:func:`premo.microagent.magnetic.equilibrium_box`), ``h`` the centre's
height above the top face. The agent's position error in the stage plane is then the x, y
part of ``(p - p0) + (R - R0) q + R0 (q - q0)`` for the tool's position ``p`` and rotation
``R`` (nominal ``p0``, ``R0``) and the centre's place ``q0`` at the nominal gap. Two
enclosures of it are computed in interval arithmetic and intersected: one with the transform
box's rotation entries, one with ``|(R - R0) q| <= |delta| |q|`` for the rotation-error
vector ``delta`` of ``R R0^T``. Lengths go into the model's unit and back by the unit's
exact factor. The box holds every error the stage's tolerances allow, for every
configuration of the model and every offset in the equilibrium boxes.

A tilt of the driver moves the agent through the lever ``h``, which overstates what a tilted
magnet does to the equilibrium on the flat arena (magpylib: 0.16 um per 10 mrad on the
axis, against 7.5 um for the lever). A change of the gap (the tool's z error) lowers ``h``
and moves the equilibria themselves: the caller gives their boxes over the gap's range
(:func:`premo.microagent.magnetic.gap_box`).

This lives in the command line's layer because it joins :mod:`premo.analysis` and
:mod:`premo.microagent`, which are independent of each other.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

import premo.interval as interval
from premo.errors import PremoError
from premo.interval.exact import Exact

__all__ = ["stage_error"]

Box2 = tuple[np.ndarray, np.ndarray]
#: for a range of the driver's rise (m), each equilibrium's box at the nominal gap and its
#: box over every gap of the range
Offsets = Callable[[float, float], Sequence[tuple[Box2, Box2]]]


def _metres(unit: str, model: str | Path) -> Exact:
    """The exact number of metres in one model length unit."""
    from premo.units import LENGTH_UNITS, parse_exact

    if LENGTH_UNITS.get(unit) is None:
        raise PremoError(f"{model}: units.length: expected m, mm, um or nm, got {unit!r}")
    return parse_exact(f"1 {unit}", "length", "m", "rad")


def _offset(box: Box2, height: tuple[float, float], factor: Exact) -> interval.Interval:
    """The agent centre's enclosure (3,) in the driver's frame, in model units."""
    lo = [*box[0], height[0]]
    hi = [*box[1], height[1]]
    # the floats themselves, exactly (not the decimals they print as)
    pairs = [
        (Exact(Fraction(float(a)), Fraction(float(b))) / factor).enclose()
        for a, b in zip(lo, hi, strict=True)
    ]
    return interval.interval([p[0] for p in pairs], [p[1] for p in pairs])


def _error(b: Any, q: interval.Interval, q0: interval.Interval) -> interval.Interval:
    """The agent's error box (N, 2), model units, for the offset enclosures (3,) ``q`` of
    the actual agent and ``q0`` of the nominal one: ``(p - p0) + (R - R0) q + R0 (q - q0)``."""
    r0 = np.asarray(b.nominal)[:, :3, :3]
    moved = interval.sub(b.position, np.asarray(b.nominal)[:, :3, 3])
    moved = interval.add(moved, interval.matmul(r0, interval.sub(q, q0)))
    turned = interval.sub(b.transform[:, :3, :3], r0)
    by_entries = interval.add(moved, interval.matmul(turned, q))
    # |R R0^T - I| <= |delta| on any vector, here R0 q (R0 is orthogonal to rounding only)
    angle = interval.norm2(b.orientation_error)
    reach = interval.sup(interval.mul(angle, interval.norm2(interval.matmul(r0, q))))
    by_norm = interval.add(moved, interval.interval(-reach[:, None], reach[:, None]))
    return interval.intersection(by_entries, by_norm)[:, :2]


def stage_error(model: str | Path, offsets: Offsets, height: float = 0.0) -> dict[str, Any] | None:
    """Guaranteed agent position error (m) from the stage model's tolerances.

    Parameters
    ----------
    model : path
        A premo model file of the stage; its tool frame is the driver's (module docstring).
    offsets : callable
        ``offsets(low, high)``: for each equilibrium the agent may sit in, its box
        ``(lo, hi)`` (m, driver frame) at the nominal gap and the box that holds it while
        the driver rises by ``low`` to ``high`` (m) above its nominal height (the tool's z
        error), which changes the gap.
    height : float
        Nominal height of the agent's centre above the driver's top face (m); the driver's
        rise lowers it.

    Returns
    -------
    dict
        ``x_m``, ``y_m``: the error intervals ``[lo, hi]`` over every configuration and
        offset; ``radius_m``: an upper bound of the distance; ``angle_rad``: the bound on
        the tool's rotation error; ``z_m``: the tool's z error; ``stage``; ``configurations``.
        None where ``offsets`` gives no box.
    """
    from premo.analysis.chain import load_model

    chain = load_model(str(model))
    factor = _metres(chain.model.units["length"], model)
    scale = interval.interval(*factor.enclose())
    b = chain.bounds(method="auto")
    z = interval.mul(
        interval.hull(interval.sub(b.position[:, 2], np.asarray(b.nominal)[:, 2, 3])), scale
    )
    rise = (float(z.lo), float(z.hi))
    offsets_now = offsets(*rise)
    if not offsets_now:
        return None
    # the agent stays on the arena while the driver rises: its centre sits lower above it
    lever = (
        float(interval.sub(height, rise[1]).lo),
        float(interval.sub(height, rise[0]).hi),
    )
    nominal = (height, height)
    boxes = [
        _error(b, _offset(moved, lever, factor), _offset(box, nominal, factor))
        for box, moved in offsets_now
    ]
    error = interval.mul(interval.hull(interval.stack(boxes), axis=(0, 1)), scale)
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
