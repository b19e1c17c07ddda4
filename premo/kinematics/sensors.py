"""Sensor and controller errors in model files: encoder quantisation, a controller's
tracking band and a camera's resolution, as intervals on the joints and the tool.

- ``encoder_counts: N`` (revolute and helical joints, counts per revolution) or
  ``encoder_step: s`` (prismatic joints, a length): the encoder reads the joint to half a
  count, ``pi/N`` (or ``s/2``); it widens the joint's ``value`` tolerance, which is what
  encoder synthesis (``premo design resolution``) designs.
- ``tracking_tol: t``: the controller holds the joint within ``+- t`` of its command; a chain
  parameter ``<joint>.tracking`` of its own (kept by encoder synthesis).
- ``tool.camera_resolution: r`` (one length or three, the size of a pixel on the object):
  a tool position measured by a camera is known to half a pixel; it widens the tool point.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import numpy as np

from premo.interval import Interval
from premo.interval import arithmetic as ar
from premo.interval.exact import PI, Exact
from premo.kinematics.specs import Box

__all__ = ["camera_widened", "quantisation", "read_tracking"]

_ZERO = Exact(Fraction(0), Fraction(0))


def quantisation(reader: Any, spec: Mapping[str, Any], path: str, angular: bool) -> Exact:
    """Half a count of the joint's encoder, internal units (0 without an encoder entry)."""
    if angular and "encoder_counts" in spec:
        n = spec["encoder_counts"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise reader.fail(
                f"{path}.encoder_counts",
                f"a whole number of counts per revolution >= 1 (got {n!r})",
            )
        return PI / Exact.of(n)
    if not angular and "encoder_step" in spec:
        step = reader.exact(spec["encoder_step"], f"{path}.encoder_step", "length")
        if step.lo <= 0:
            raise reader.fail(f"{path}.encoder_step", f"a step > 0 (got {spec['encoder_step']!r})")
        return step / Exact.of(2)
    return _ZERO


def read_tracking(reader: Any, spec: Mapping[str, Any], path: str, angular: bool) -> Box | None:
    """The tracking band's box ``+- tracking_tol`` (internal units), or None."""
    if "tracking_tol" not in spec:
        return None
    kind = "angle" if angular else "length"
    tol = reader.tolerance(spec["tracking_tol"], f"{path}.tracking_tol", kind)
    lo, hi = (_ZERO + Exact(-tol.hi, tol.hi)).enclose()
    return Box(np.array(lo), np.array(hi), mid=np.array(0.0))


def camera_widened(reader: Any, obj: Any, point: Box) -> Box:
    """The tool point box widened by half a camera pixel per component."""
    path = "tool.camera_resolution"
    items = obj if isinstance(obj, list | tuple) else [obj, obj, obj]
    if len(items) != 3:
        raise reader.fail(path, f"one pixel size or a list of 3 (got {len(items)})")
    halves = []
    for i, item in enumerate(items):
        size = reader.tolerance(item, f"{path}[{i}]" if items is obj else path, "length")
        halves.append((size / Exact.of(2)).enclose()[1])
    h = np.array(halves)
    wide = ar.add(Interval(point.lo, point.hi), Interval(-h, h))
    fixed = np.asarray(point.fixed) & (h == 0)
    return Box(wide.lo, wide.hi, point.exprs, mid=point.nominal, fixed=fixed)
