"""Compliance under load in model files: joint stiffnesses and a payload give joint
deflections.

A joint with ``stiffness: k`` (N m/rad for revolute and helical joints, N/m for prismatic
ones; one value or a ``[lo, hi]`` pair) gives way under the generalised force that the
payload exerts on it: ``delta = tau / k`` with ``tau = J^T W``, the Jacobian transpose applied
to the payload's wrench. The model-level ``payload:`` section states that wrench at the tool
point in the base frame: ``force`` (three components, N), ``mass`` with ``gravity`` (default
``[0, 0, -9.80665] m/s^2``; the force ``m g`` is added to ``force``) and ``moment`` (N m, about
the tool point). For the joint with unit axis ``w`` through ``q`` (current configuration, base
frame) and the tool point ``p``

    revolute   tau = w . ((p - q) x F) + w . M        (helical: + pitch w . F)
    prismatic  tau = w . F

The deflection becomes a chain parameter ``<joint>.compliance`` of its own, added to the joint
value like backlash, so that analysis, design and calibration use it unchanged. Its box is the
hull of ``tau / k`` over the model's parameter box and over every joint's whole range (its
``limits``, or a full turn for a revolute joint without them), evaluated in interval
arithmetic on sub-boxes of that range (in the frame of the link before each joint, with the
payload rotated back into it, so that the rotations the lever arm and the axis share do not
widen it): sound for any configuration within the limits (the model refuses others under a
payload), and wider than the deflection at one configuration. The Jacobian is the undeflected
one (linear compliance: the deflection's own effect on the lever arms is second order and left
out).

Forces and stiffnesses are physics values read by pint (:mod:`premo.units.physics`); each
float is widened outward by a few ulps to cover pint's unit conversion.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from premo.errors import ModelError
from premo.interval import Interval, linalg, sets
from premo.interval import arithmetic as ar
from premo.interval import rounding as r
from premo.interval.ctx import iv
from premo.interval.exact import PI
from premo.kinematics import joints as J
from premo.kinematics.specs import ArrayFields, Box
from premo.units.fields import parse_exact
from premo.units.physics import parse_quantity

__all__ = ["Payload", "deflection_bounds", "read_payload", "read_stiffness"]

#: the standard acceleration of gravity, m/s^2 (exact by definition), along -z
STANDARD_GRAVITY = ("0 m/s^2", "0 m/s^2", "-9.80665 m/s^2")
#: sub-boxes of the joint ranges over which the generalised forces are enclosed, in all
_PIECES = 4096


@dataclass(frozen=True, eq=False)
class Payload(ArrayFields):
    """The payload's wrench at the tool point, base frame, SI.

    Attributes
    ----------
    force : Box
        ``(3,)`` N.
    moment : Box
        ``(3,)`` N m, about the tool point.
    """

    force: Box
    moment: Box

    def wrench(self) -> tuple[Interval, Interval]:
        """Force and moment as interval vectors, shape (3,) each."""
        return Interval(self.force.lo, self.force.hi), Interval(self.moment.lo, self.moment.hi)


# one decimal, then a unit whose only numbers are exponents ('m/s^2', 'N*m/rad', 'kg*m**-1')
_PLAIN = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*(?P<unit>[^\s\d+\-.].*?)\s*$")
_EXPONENT = re.compile(r"(\^|\*\*)\s*-?\d+")


def _plain(text: str) -> bool:
    """One number and a unit: pint would evaluate '1.1 N - 1 N' in floats, and the
    cancellation escapes any widening."""
    match = _PLAIN.match(text)
    return match is not None and not re.search(r"[\d+\-]", _EXPONENT.sub("", match["unit"]))


def _widened(lo: float, hi: float) -> tuple[float, float]:
    """``[lo, hi]`` widened by four steps each way (pint's conversion is a few roundings)."""
    for _ in range(4):
        lo, hi = r.step_down_scalar(lo), r.step_up_scalar(hi)
    return lo, hi


def _quantity(source: str, obj: Any, unit: str, path: str) -> tuple[float, float]:
    """One physics value or a ``[lo, hi]`` pair of them, in ``unit``, widened outward."""
    if isinstance(obj, list | tuple):
        if len(obj) != 2:
            raise ModelError(source, path, f"a quantity or a [lo, hi] pair (got {obj!r})")
        lo = _quantity(source, obj[0], unit, f"{path}[0]")[0]
        hi = _quantity(source, obj[1], unit, f"{path}[1]")[1]
        if lo > hi:
            raise ModelError(source, path, f"an interval [lo, hi] with lo <= hi (got {obj!r})")
        return lo, hi
    if not isinstance(obj, str):
        # a bare number has no unit, and a zero would hide a missing one as well
        raise ModelError(source, path, f"a quantity with its unit, e.g. '1 {unit}' (got {obj!r})")
    if not _plain(obj):
        raise ModelError(
            source, path, f"one number and its unit, e.g. '1.5 {unit}', no arithmetic (got {obj!r})"
        )
    value = parse_quantity(obj, unit, source, path)
    return _widened(value, value)


def read_stiffness(reader: Any, spec: Mapping[str, Any], path: str, angular: bool) -> Box | None:
    """The joint's compliance ``1/k`` (rad/(N m) or m/N) as a box, or None."""
    if "stiffness" not in spec:
        return None
    unit = "N*m/rad" if angular else "N/m"
    where = f"{path}.stiffness"
    lo, hi = _quantity(reader.source, spec["stiffness"], unit, where)
    if lo <= 0:
        raise reader.fail(where, f"a stiffness > 0 {unit} (got {spec['stiffness']!r})")
    c = ar.div(1.0, Interval(lo, hi))
    return Box(np.array(c.lo), np.array(c.hi), mid=np.array(0.5 * (c.lo + c.hi)))


def _vector(source: str, obj: Any, unit: str, path: str) -> Interval:
    if not isinstance(obj, list | tuple) or len(obj) != 3:
        raise ModelError(source, path, f"a list of 3 components in {unit} (got {obj!r})")
    pairs = [_quantity(source, c, unit, f"{path}[{i}]") for i, c in enumerate(obj)]
    return Interval(np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs]))


def read_payload(reader: Any, obj: Any) -> Payload:
    """The ``payload:`` section (see the module docstring)."""
    spec = reader.mapping(obj, "payload", (), ("force", "mass", "gravity", "moment"))
    if "gravity" in spec and "mass" not in spec:
        raise reader.fail("payload.gravity", "a mass to go with it (no mass given)")
    if not {"force", "mass", "moment"} & set(spec):
        raise reader.fail("payload", "a force, a mass or a moment (none given)")
    if reader.length_unit == "unit":
        raise reader.fail("units.length", "a physical length unit (m, mm, um, nm) for a payload")
    zero = Interval(np.zeros(3), np.zeros(3))
    src = reader.source
    force = _vector(src, spec["force"], "N", "payload.force") if "force" in spec else zero
    if "mass" in spec:
        lo, hi = _quantity(src, spec["mass"], "kg", "payload.mass")
        if lo < 0:
            raise reader.fail("payload.mass", f"a mass >= 0 kg (got {spec['mass']!r})")
        g = _vector(src, spec.get("gravity", list(STANDARD_GRAVITY)), "m/s^2", "payload.gravity")
        force = force + Interval(lo, hi) * g
    moment = _vector(src, spec["moment"], "N*m", "payload.moment") if "moment" in spec else zero
    return Payload(*(Box(v.lo, v.hi, mid=0.5 * v.lo + 0.5 * v.hi) for v in (force, moment)))


_SLACK_ULPS = 8


def joint_ranges(model: Any) -> tuple[np.ndarray, np.ndarray]:
    """Per joint the commanded range over which deflections are enclosed, internal units:
    the limits, or a full turn, widened by a few ulps.

    The slack lets a configuration written as a limit pass the model's check although its
    enclosure and the limits' enclosure of the same number come from different exact
    computations and may differ in the last bits; the deflection is enclosed over the widened
    range, so whatever passes the check is covered.
    """
    turn = PI.enclose()
    lo = np.array([j.limits[0] if j.limits else -turn[1] for j in model.joints], dtype=float)
    hi = np.array([j.limits[1] if j.limits else turn[1] for j in model.joints], dtype=float)
    for _ in range(_SLACK_ULPS):
        lo, hi = r.next_down(lo), r.next_up(hi)
    return lo, hi


def configuration_boxes(model: Any, pieces: int = _PIECES) -> Interval:
    """The joint ranges cut into a grid of sub-boxes, ``(N, n_joints)``, N <= ``pieces``."""
    lo, hi = joint_ranges(model)
    n = len(lo)
    per = max(1, int(np.floor(pieces ** (1.0 / max(n, 1)) + 1e-9)))
    cuts = [
        np.linspace(a, b, per + 1) if b > a else np.array([a, b])
        for a, b in zip(lo, hi, strict=True)
    ]
    cells = np.meshgrid(*[np.arange(len(c) - 1) for c in cuts], indexing="ij")
    idx = [c.reshape(-1) for c in cells]
    # adjacent cells share their float cut points, so the cells cover the whole range
    q_lo = np.stack([cuts[k][idx[k]] for k in range(n)], axis=-1)
    q_hi = np.stack([cuts[k][idx[k] + 1] for k in range(n)], axis=-1)
    return Interval(q_lo, q_hi)


def _stack(v: Sequence[Any]) -> Interval:
    return iv.stack([x if isinstance(x, Interval) else Interval(x, x) for x in v], axis=-1)


def deflection_bounds(chain: Any, joints: Sequence[int], Q: Interval | None = None) -> Interval:
    """Enclosures of the deflections ``tau / k`` of the joints ``joints`` (indices), internal
    units (rad, model length unit), shape ``(len(joints),)``.

    Parameters
    ----------
    chain : Chain
        The chain (its deflection parameters are taken as 0: the undeflected Jacobian).
    joints : sequence of int
    Q : Interval, optional
        ``(N, n_joints)`` configuration boxes; the joint ranges' grid by default.
    """
    model = chain.model
    force, moment = model.payload.wrench()
    Q = configuration_boxes(model) if Q is None else Q
    P = chain.parameter_box()
    # the undeflected Jacobian: every deflection at 0 (placeholders while the chain is built)
    for j in model.joints:
        if f"{j.name}.compliance" in chain.names:
            i = chain.names.index(f"{j.name}.compliance")
            P.lo[i] = P.hi[i] = 0.0
    metre = parse_exact("1 m", "length", model.length_unit, "rad").enclose()
    to_m = ar.div(1.0, Interval(*metre))  # metres per model length unit
    out = []
    for k in joints:
        # in the frame of the link before the joint: the joint as written and the payload
        # rotated back, so that the rotations shared by lever arm and axis do not enter
        rot = chain.link_transform(iv, P, Q, None, k - 1)[0]
        back = [[rot[j][i] for j in range(3)] for i in range(3)]
        f = _stack(J.matvec(back, [force[i] for i in range(3)]))
        m = _stack(J.matvec(back, [moment[i] for i in range(3)]))
        jtype, w, q, pitch = chain.joint_axis(iv, P, Q, k)
        axis = _stack(w)
        tau = linalg.dot(axis, f)
        if jtype != "prismatic":
            arm = (_stack(chain.position(iv, P, Q, start=k - 1)) - _stack(q)) * to_m
            pushed = linalg.dot(axis, linalg.cross(arm, f) + m)
            tau = pushed if pitch is None else pushed + tau * (pitch * to_m)
        defl = tau * Interval(model.joints[k].stiffness.lo, model.joints[k].stiffness.hi)
        if jtype == "prismatic":
            defl = ar.div(defl, to_m)
        out.append(sets.hull(defl, axis=None))
    return iv.stack(out, axis=-1) if out else Interval(np.zeros(0), np.zeros(0))
