"""Backlash of a joint in model files: a dead band on the joint value, signed by the
direction of approach.

A joint with ``backlash: b`` (the full width of its dead band, >= 0; an angle for revolute
and helical joints, a length for prismatic ones) stands somewhere in ``commanded +- b/2`` when
the direction from which it reached its value is unknown. With ``approach: increasing`` (the
joint came from below, the driven side lags) it stands at ``commanded - b/2``; with
``approach: decreasing`` at ``commanded + b/2``: a signed shift, not an interval. The reader
makes it a chain parameter ``<joint>.backlash`` of its own, added to the joint value, so that
analysis, design (which replaces the encoder tolerance ``value`` only) and calibration keep it.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import numpy as np

from premo.interval.exact import Exact
from premo.kinematics.specs import Box

__all__ = ["APPROACHES", "read_backlash"]

APPROACHES = ("unknown", "increasing", "decreasing")


def read_backlash(reader: Any, spec: Mapping[str, Any], path: str, angular: bool) -> Box | None:
    """The backlash parameter's box (internal units) of a joint entry, or None."""
    if "backlash" not in spec:
        if "approach" in spec:
            raise reader.fail(f"{path}.approach", "a backlash to go with it (no backlash given)")
        return None
    kind = "angle" if angular else "length"
    band = reader.tolerance(spec["backlash"], f"{path}.backlash", kind)
    approach = spec.get("approach", "unknown")
    if approach not in APPROACHES:
        raise reader.fail(f"{path}.approach", f"one of {', '.join(APPROACHES)} (got {approach!r})")
    half = band / Exact.of(2)
    zero = Exact(Fraction(0), Fraction(0))
    value = {
        "unknown": zero + Exact(-half.hi, half.hi),
        "increasing": -half,
        "decreasing": half,
    }[approach]
    lo, hi = value.enclose()
    mid = {"unknown": 0.0, "increasing": -half.nearest(), "decreasing": half.nearest()}[approach]
    fixed = approach != "unknown" and half.lo == half.hi
    return Box(np.array(lo), np.array(hi), mid=np.array(mid), fixed=np.array(fixed))
