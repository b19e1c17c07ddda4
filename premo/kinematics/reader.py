"""The model-file reader: the parts of a model (units, joints, the tool and its rotation,
fixtures) built from a validated mapping, on top of the number handling of
:mod:`premo.kinematics.values`. The format is ``docs/model-format.md``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, cast

import numpy as np

from premo.interval.exact import Exact
from premo.kinematics.backlash import read_backlash
from premo.kinematics.compliance import Payload, read_payload, read_stiffness
from premo.kinematics.eccentricity import read_eccentricity
from premo.kinematics.manipulator import Model
from premo.kinematics.sensors import camera_widened, quantisation, read_tracking
from premo.kinematics.specs import (
    JOINT_TYPES,
    Box,
    FixtureSpec,
    JointSpec,
    JointType,
    ToolSpec,
    readonly,
)
from premo.kinematics.values import ZERO, ValueReader, describe, exact_box, fixed_mask, tol_box
from premo.units import ANGLE_UNITS, LENGTH_UNITS, Kind

__all__ = ["ModelReader"]

#: how far from orthonormal a tool rotation may be before it is rejected
_ROTATION_TOL = 1e-6


def _asin_up(x: float) -> float:
    """An upper bound of ``asin(x)`` for ``0 <= x``, ``pi/2`` (rounded up) beyond 1."""
    from premo.interval import Interval
    from premo.interval import elementary as el

    if x >= 1.0:
        return float(el.asin(Interval(1.0, 1.0)).hi)
    return float(el.asin(Interval(x, x)).hi)


class ModelReader(ValueReader):
    """Validates the parts of one model file; every error names source and field path."""

    def units(self, obj: Any) -> None:
        spec = self.mapping(obj, "units", ("length", "angle"))
        length, angle = spec["length"], spec["angle"]
        if not isinstance(length, str) or length not in LENGTH_UNITS:
            raise self.fail(
                "units.length", f"one of {', '.join(LENGTH_UNITS)} (got {describe(length)})"
            )
        if not isinstance(angle, str) or angle not in ANGLE_UNITS:
            raise self.fail(
                "units.angle", f"one of {', '.join(ANGLE_UNITS)} (got {describe(angle)})"
            )
        self.length_unit, self.angle_unit = length, angle

    def joint(self, obj: Any, path: str) -> JointSpec:
        if not isinstance(obj, Mapping):
            raise self.fail(path, f"a mapping describing a joint (got {describe(obj)})")
        if "type" not in obj:
            raise self.fail(
                f"{path}.type", f"a required entry (missing): one of {', '.join(JOINT_TYPES)}"
            )
        if obj["type"] not in JOINT_TYPES:
            raise self.fail(
                f"{path}.type", f"one of {', '.join(JOINT_TYPES)} (got {describe(obj['type'])})"
            )
        jtype = cast(JointType, obj["type"])
        spec = self.mapping(obj, path, *self._joint_keys(obj, path, jtype))
        name = self.string(spec["name"], f"{path}.name")
        axis = self.box(spec, "axis", path, "number", vector=True)
        axis_lo, axis_hi = self.enclosure(axis)
        if np.all((axis_lo <= 0.0) & (axis_hi >= 0.0)):
            raise self.fail(
                f"{path}.axis",
                "a direction box that excludes the zero vector (this one contains it, so it "
                "contains no direction)",
            )
        point = (
            self.box(spec, "point", path, "length", vector=True)
            if jtype != "prismatic"
            else Box.point(np.zeros(3))
        )
        pitch = (
            self.box(spec, "pitch", path, "pitch", vector=False)
            if jtype == "helical"
            else Box.point(0.0)
        )
        value_tol, offset, value = self._joint_value(spec, path, jtype)
        limits = self._limits(spec, path, jtype) if "limits" in spec else None
        backlash = read_backlash(self, spec, path, jtype != "prismatic")
        tracking = read_tracking(self, spec, path, jtype != "prismatic")
        runout = read_eccentricity(self, spec, path)
        stiffness = read_stiffness(self, spec, path, jtype != "prismatic")
        return JointSpec(
            name,
            jtype,
            axis,
            point,
            pitch,
            value_tol,
            offset,
            value,
            limits,
            backlash,
            tracking,
            runout,
            stiffness,
        )

    def _limits(self, spec: Mapping[str, Any], path: str, jtype: JointType) -> tuple[float, float]:
        """``limits: [lower, upper]`` of the commanded value, enclosed outward, internal
        units."""
        where = f"{path}.limits"
        obj = spec["limits"]
        if not isinstance(obj, list | tuple) or len(obj) != 2:
            raise self.fail(where, f"a [lower, upper] pair (got {describe(obj)})")
        kind: Kind = "length" if jtype == "prismatic" else "angle"
        lo = self.exact(obj[0], f"{where}[0]", kind).enclose()[0]
        hi = self.exact(obj[1], f"{where}[1]", kind).enclose()[1]
        if lo > hi:
            raise self.fail(where, f"lower <= upper (got {describe(obj)})")
        return lo, hi

    def _joint_keys(
        self, obj: Mapping[str, Any], path: str, jtype: JointType
    ) -> tuple[tuple[str, ...], list[str]]:
        """The required and optional keys of a joint of type `jtype`; a key that only
        other types have is refused as such."""
        common = ("name", "type", "axis")
        optional = ["axis_tol", "value_tol", "value_offset", "limits", "backlash", "approach"]
        optional += ["tracking_tol", "encoder_step" if jtype == "prismatic" else "encoder_counts"]
        optional.append("stiffness")
        if jtype != "prismatic":
            optional += ["eccentricity", "eccentricity_phase"]
        required: tuple[str, ...] = common
        if jtype in ("revolute", "helical"):
            required = (*required, "point")
            optional.append("point_tol")
        if jtype == "helical":
            required = (*required, "pitch")
            optional.append("pitch_tol")
        for key in ("point", "point_tol", "pitch", "pitch_tol"):
            if key in obj and key not in (*required, *optional):
                raise self.fail(
                    f"{path}.{key}", f"unknown key {key!r} for a {jtype} joint (it has no {key})"
                )
        return required, optional

    def _joint_value(
        self, spec: Mapping[str, Any], path: str, jtype: JointType
    ) -> tuple[float, float, Box]:
        """``value_tol`` (rounded up), the nominal ``value_offset`` and the enclosure of
        ``value_offset +- value_tol``, internal units."""
        value_kind: Kind = "length" if jtype == "prismatic" else "angle"
        tol = (
            self.tolerance(spec["value_tol"], f"{path}.value_tol", value_kind)
            if "value_tol" in spec
            else ZERO
        )
        # the encoder's quantisation: half a count (or step) more error on the value
        tol = tol + quantisation(self, spec, path, jtype != "prismatic")
        offset = (
            self.exact(spec["value_offset"], f"{path}.value_offset", value_kind)
            if "value_offset" in spec
            else ZERO
        )
        widened = tol_box(offset, tol)
        lo, hi, mid = exact_box([widened], [offset])
        fixed = fixed_mask([widened]).reshape(())
        value = Box(lo.reshape(()), hi.reshape(()), mid=mid.reshape(()), fixed=fixed)
        value_tol = tol.enclose()[1]
        return value_tol, float(mid[0]), value

    def tool(self, obj: Any) -> ToolSpec:
        spec = self.mapping(obj, "tool", ("point",), ("point_tol", "rotation", "camera_resolution"))
        point = self.box(spec, "point", "tool", "length", vector=True)
        if "camera_resolution" in spec:
            point = camera_widened(self, spec["camera_resolution"], point)
        if "rotation" not in spec:
            return ToolSpec(point, readonly(np.eye(3)))
        nominal, box = self.rotation(spec["rotation"])
        return ToolSpec(point, readonly(nominal), box)

    def rotation(self, obj: Any) -> tuple[np.ndarray, Box]:
        """The nominal rotation and an enclosure of the nearest rotation of every matrix
        in the entrywise enclosure of what is written (a certified polar factor)."""
        path = "tool.rotation"
        rows = self.sequence(obj, path, "a 3x3 rotation matrix (a list of 3 rows)")
        if len(rows) != 3:
            raise self.fail(path, f"a 3x3 rotation matrix (got {len(rows)} rows)")
        entries: list[Exact] = []
        for i, row in enumerate(rows):
            items = self.sequence(row, f"{path}[{i}]", "a row of 3 numbers")
            if len(items) != 3:
                raise self.fail(f"{path}[{i}]", f"a row of 3 numbers (got {len(items)})")
            entries.extend(
                self.exact(item, f"{path}[{i}][{k}]", "number") for k, item in enumerate(items)
            )
        lo, hi, mid = (a.reshape(3, 3) for a in exact_box(entries, entries))
        matrix = mid
        error = float(np.max(np.abs(matrix.T @ matrix - np.eye(3))))
        if error > _ROTATION_TOL or np.linalg.det(matrix) <= 0:
            raise self.fail(
                path,
                f"a rotation matrix: orthonormal to {_ROTATION_TOL:g} with determinant +1 "
                f"(got |R^T R - I| = {error:.3g}, det = {np.linalg.det(matrix):.6g})",
            )
        from premo.interval import Interval
        from premo.interval.polar import polar_enclosure

        enclosure = polar_enclosure(Interval(lo, hi))
        # the nominal: the nearest rotation, so that entries rounded to a few digits give one
        u, _, vt = np.linalg.svd(matrix)
        nominal = np.clip(u @ vt, enclosure.lo, enclosure.hi)
        return nominal, Box(enclosure.lo, enclosure.hi, mid=nominal)

    def fixture(self, obj: Any, path: str, joint_names: Sequence[str]) -> FixtureSpec:
        keys = ("name", "at", "hole_diameter", "screw_diameter", "thread_tol", "span", "center")
        spec = self.mapping(obj, path, keys)
        name = self.string(spec["name"], f"{path}.name")
        at = spec["at"]
        valid = isinstance(at, str) and (
            at in ("base", "tool")
            or (at.startswith("after:") and at.removeprefix("after:") in joint_names)
        )
        if not valid:
            raise self.fail(
                f"{path}.at",
                f"'base', 'tool' or 'after:<joint name>' with one of the joints "
                f"{', '.join(joint_names)} (got {describe(at)})",
            )
        shown, d_max, theta_max = self._play(spec, path)
        items = self.sequence(spec["center"], f"{path}.center", "a list of 3 coordinates")
        if len(items) != 3:
            raise self.fail(f"{path}.center", f"a list of 3 coordinates (got {len(items)})")
        coords = [self.exact(v, f"{path}.center[{i}]", "length") for i, v in enumerate(items)]
        lo, hi, mid = exact_box(coords, coords)
        return FixtureSpec(
            name,
            at,
            shown["hole_diameter"],
            shown["screw_diameter"],
            shown["thread_tol"],
            shown["span"],
            readonly(mid),
            d_max,
            theta_max,
            Box(lo, hi, mid=mid),
        )

    def _play(self, spec: Mapping[str, Any], path: str) -> tuple[dict[str, float], float, float]:
        """A fixture's dimensions (nearest floats), ``d_max`` and ``theta_max`` (rounded
        up), after the checks that make the play a play."""
        dims: dict[str, Exact] = {}
        for key in ("hole_diameter", "screw_diameter", "thread_tol", "span"):
            if isinstance(spec[key], list | tuple):
                raise self.fail(
                    f"{path}.{key}",
                    f"a single length, not an interval (got {describe(spec[key])})",
                )
            dims[key] = self.exact(spec[key], f"{path}.{key}", "length")
        hole, screw = dims["hole_diameter"], dims["screw_diameter"]
        thread, span = dims["thread_tol"], dims["span"]
        shown = {k: v.nearest() for k, v in dims.items()}
        if screw.lo <= 0:
            raise self.fail(
                f"{path}.screw_diameter", f"a diameter > 0 (got {shown['screw_diameter']})"
            )
        if hole.lo <= screw.hi:
            raise self.fail(
                f"{path}.hole_diameter",
                f"a clearance hole wider than the screw (hole {shown['hole_diameter']} <= "
                f"screw {shown['screw_diameter']})",
            )
        if thread.lo < 0:
            raise self.fail(f"{path}.thread_tol", f"a tolerance >= 0 (got {shown['thread_tol']})")
        play = (hole - screw) / Exact.of(2) + thread
        if span.lo <= play.hi:
            raise self.fail(
                f"{path}.span",
                f"a span longer than the play d_max = (hole - screw)/2 + thread_tol = "
                f"{play.nearest():g} (got span {shown['span']})",
            )
        d_max = play.enclose()[1]
        theta_max = _asin_up((play / span).enclose()[1]) * 2.0  # doubling is exact
        return shown, d_max, theta_max

    def model(self, obj: Any) -> Model:
        spec = self.mapping(
            obj,
            "",
            ("name", "units", "joints", "tool"),
            ("description", "fixtures", "configs", "parameters", "thermal", "payload"),
        )
        name = self.string(spec["name"], "name")
        description = (
            self.string(spec["description"], "description") if "description" in spec else ""
        )
        self.units(spec["units"])
        if "parameters" in spec:
            self.parameters(spec["parameters"])
        if "thermal" in spec:
            from premo.kinematics.thermal import expand_thermal

            # temperatures become shared parameters and the points expressions over them
            spec, temperatures = expand_thermal(self, spec)
            self.parameters(temperatures)
        # no joints is a valid model: a stack-up of fastened plates (thesis 5.5)
        items = self.sequence(spec["joints"], "joints", "a list of joints (may be empty)")
        joints: list[JointSpec] = []
        names: dict[str, str] = {}
        for i, item in enumerate(items):
            joint = self.joint(item, f"joints[{i}]")
            self.unique(joint.name, f"joints[{i}]", names)
            joints.append(joint)
        tool = self.tool(spec["tool"])
        payload = self._payload(spec, joints)
        fixtures: list[FixtureSpec] = []
        if "fixtures" in spec:
            entries = self.sequence(spec["fixtures"], "fixtures", "a list of fixtures")
            joint_names = [j.name for j in joints]
            for i, item in enumerate(entries):
                fixture = self.fixture(item, f"fixtures[{i}]", joint_names)
                self.unique(fixture.name, f"fixtures[{i}]", names)
                fixtures.append(fixture)
        configs, config_box = (
            self.configs(spec["configs"], joints)
            if "configs" in spec
            else (readonly(np.zeros((0, len(joints)))), None)
        )
        return Model(
            name=name,
            source=self.source,
            length_unit=self.length_unit,
            angle_unit=self.angle_unit,
            joints=tuple(joints),
            tool=tool,
            fixtures=tuple(fixtures),
            configs=configs,
            description=description,
            parameters=tuple(self.params.values()),
            config_box=config_box,
            payload=payload,
        )

    def _payload(self, spec: Mapping[str, Any], joints: Sequence[JointSpec]) -> Payload | None:
        """The payload section, checked against the joints: each needs the other, and the
        deflection is enclosed over every joint's range (a prismatic or helical one has no
        natural range, so it states its limits)."""
        stiff = [i for i, j in enumerate(joints) if j.stiffness is not None]
        if "payload" not in spec:
            if stiff:
                raise self.fail(f"joints[{stiff[0]}].stiffness", "a payload section to load it")
            return None
        payload = read_payload(self, spec["payload"])
        if not stiff:
            raise self.fail("payload", "a joint with a stiffness to deflect (none has one)")
        for i, j in enumerate(joints):
            if j.type != "revolute" and j.limits is None:
                raise self.fail(
                    f"joints[{i}].limits",
                    f"limits on the {j.type} joint (a payload's deflection is enclosed over "
                    "every joint's range)",
                )
        return payload

    def unique(self, name: str, path: str, names: dict[str, str]) -> None:
        if name == "tool":
            raise self.fail(f"{path}.name", "a name other than 'tool' (reserved for the tool)")
        if name in names:
            raise self.fail(
                f"{path}.name", f"a unique name ({name!r} is already used by {names[name]})"
            )
        names[name] = path
