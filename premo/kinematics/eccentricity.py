"""Eccentricity of a revolute joint in model files: the axis point moves on a circle with
the joint angle.

``eccentricity: r`` (a length, or a ``[lo, hi]`` pair of radii) and ``eccentricity_phase: a``
(an angle; unknown, ``[-pi, pi]``, by default) on a revolute or helical joint make its axis
point ``q + r (cos(theta + a) u + sin(theta + a) v)``, with ``theta`` the joint angle and
``u``, ``v`` an orthonormal pair perpendicular to the nominal axis (``u`` along the
coordinate axis least aligned with it, projected). The joint rotates by ``theta`` about the
axis through that moving point: a runout that turns with the joint. Radius and phase are
chain parameters ``<joint>.eccentricity`` and ``<joint>.eccentricity_phase``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from premo.interval.exact import PI, Exact
from premo.kinematics.specs import Box

__all__ = ["basis", "offset", "read_eccentricity"]


def read_eccentricity(reader: Any, spec: Mapping[str, Any], path: str) -> tuple[Box, Box] | None:
    """The radius and phase boxes (model length unit, rad) of a joint entry, or None."""
    if "eccentricity" not in spec:
        if "eccentricity_phase" in spec:
            raise reader.fail(
                f"{path}.eccentricity_phase", "an eccentricity to go with it (none given)"
            )
        return None
    where = f"{path}.eccentricity"
    radius = reader.interval(spec["eccentricity"], where, "length")
    if radius.lo < 0:
        raise reader.fail(where, f"a radius >= 0 (got {spec['eccentricity']!r})")
    r_lo, r_hi = radius.enclose()
    if "eccentricity_phase" in spec:
        phase = reader.interval(spec["eccentricity_phase"], f"{path}.eccentricity_phase", "angle")
    else:
        phase = Exact(-PI.hi, PI.hi)
    p_lo, p_hi = phase.enclose()
    r_box = Box(np.array(r_lo), np.array(r_hi), mid=np.array(0.5 * r_lo + 0.5 * r_hi))
    p_box = Box(np.array(p_lo), np.array(p_hi), mid=np.array(0.5 * p_lo + 0.5 * p_hi))
    return r_box, p_box


def basis(axis: np.ndarray) -> tuple[list[float], list[float]]:
    """An orthonormal pair ``u``, ``v`` perpendicular to the (nominal) axis direction."""
    w = np.asarray(axis, dtype=float)
    w = w / np.linalg.norm(w)
    e = np.zeros(3)
    e[int(np.argmin(np.abs(w)))] = 1.0
    u = e - w * float(w @ e)
    u = u / np.linalg.norm(u)
    v = np.cross(w, u)
    return [float(c) for c in u], [float(c) for c in v]


def offset(
    ctx: Any, radius: Any, phase: Any, theta: Any, u: list[float], v: list[float]
) -> list[Any]:
    """``radius (cos(theta + phase) u + sin(theta + phase) v)`` on the context ``ctx``."""
    angle = theta + phase
    c = radius * ctx.cos(angle)
    s = radius * ctx.sin(angle)
    return [c * u[i] + s * v[i] for i in range(3)]
