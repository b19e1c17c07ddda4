"""The agent position error that the driver stage's own precision guarantees (thesis 7.7.2).

The driver magnet rides on the tool of an xy-theta stage model; premo's interval analysis
bounds that tool's position and orientation error. The magnetic equilibrium moves rigidly
with the driver (the driver's field is the same in its own frame wherever it is), so its
sensitivity is known exactly: an agent at the offset ``r`` from the driver's axis moves by
the driver's displacement plus the rotation error applied to ``r``, and
``|R(delta) r - r| <= |delta| |r|``. The composition is done in interval arithmetic, so the
box returned holds every agent position error the stage's tolerances allow. It lives in the
command line's layer because it joins :mod:`premo.analysis` and :mod:`premo.microagent`,
which are independent of each other.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

import premo.interval as interval
from premo.errors import PremoError

__all__ = ["stage_error"]

#: metres per model length unit
_METRES = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "nm": 1e-9}


def stage_error(model: str | Path, offset: np.ndarray) -> dict[str, Any]:
    """Guaranteed agent position error (m) from the stage model's tolerances.

    Parameters
    ----------
    model : path
        A premo model file of the stage; its tool is the driver's axis.
    offset : ndarray, shape (2,)
        The agent's equilibrium offset from the driver's axis (m).

    Returns
    -------
    dict
        ``x_m``, ``y_m``: the error intervals ``[lo, hi]``; ``radius_m``: the largest
        distance; ``angle_rad``: the bound on the tool's rotation error; ``stage``.
    """
    from premo.analysis.chain import load_model

    chain = load_model(str(model))
    unit = chain.model.units["length"]
    if unit not in _METRES:
        raise PremoError(f"{model}: units.length: expected m, mm, um or nm, got {unit!r}")
    b = chain.bounds(method="auto")
    nominal = np.asarray(b.nominal)[0, :2, 3]
    moved = interval.sub(b.position[0, :2], nominal)
    # |delta| over the whole rotation-error vector: tilts count too
    angle = interval.sup(interval.norm2(b.orientation_error[0]))
    radius = float(np.hypot(*offset)) / _METRES[unit]
    swing = interval.sup(interval.mul(interval.interval(float(angle)), interval.interval(radius)))
    error = interval.add(moved, interval.interval(-float(swing), float(swing)))
    scale = interval.interval(_METRES[unit])
    error = interval.mul(error, scale)
    lo, hi = np.asarray(error.lo), np.asarray(error.hi)
    far = interval.sup(interval.norm2(interval.interval(np.maximum(abs(lo), abs(hi)))))
    return {
        "stage": chain.model.name,
        "x_m": [float(lo[0]), float(hi[0])],
        "y_m": [float(lo[1]), float(hi[1])],
        "radius_m": float(far),
        "angle_rad": float(angle),
    }
