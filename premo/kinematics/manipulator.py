"""The validated model of a serial manipulator: its parts, configurations in model and
internal units, and the table of its parameter intervals.

:func:`premo.kinematics.model.load_model_spec` reads one from a file (the format:
``docs/model-format.md``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.errors import PremoError
from premo.kinematics.compliance import Payload, joint_ranges
from premo.kinematics.expr import Expr
from premo.kinematics.specs import (
    ArrayFields,
    Box,
    Configurations,
    FixtureSpec,
    JointSpec,
    NamedParameter,
    ParameterRow,
    ToolSpec,
    readonly,
)
from premo.kinematics.values import read_configs
from premo.units import ANGLE_SCALES, angle_factor, unit_label

__all__ = ["Model"]


@dataclass(frozen=True, eq=False)
class Model(ArrayFields):
    """A validated manipulator model (the file format: ``docs/model-format.md``).

    Attributes
    ----------
    name : str
    source : str
        The file path as given, or ``"<dict>"``.
    length_unit : str
        ``"m"``, ``"mm"``, ``"um"``, ``"nm"`` or ``"unit"``.
    angle_unit : str
        ``"rad"``, ``"deg"``, ``"mrad"`` or ``"urad"``: the unit of revolute and helical joint
        values in configurations.
    joints : tuple of JointSpec
        Base to tool.
    tool : ToolSpec
    fixtures : tuple of FixtureSpec
    configs : numpy.ndarray
        ``(M, n_joints)`` configurations listed in the file, model units (``M`` may be 0):
        the floats nearest the values written.
    description : str
    config_box : Box
        ``(M, n_joints)`` enclosures of the exact configurations written, internal units
        (rad for angular joints); by default the enclosure of the floats `configs`.
    payload : Payload or None
        The wrench at the tool point that deflects joints with a stiffness
        (:mod:`premo.kinematics.compliance`); None without one.
    """

    name: str
    source: str
    length_unit: str
    angle_unit: str
    joints: tuple[JointSpec, ...]
    tool: ToolSpec
    fixtures: tuple[FixtureSpec, ...] = ()
    configs: np.ndarray = dataclasses.field(default_factory=lambda: readonly(np.zeros((0, 0))))
    description: str = ""
    parameters: tuple[NamedParameter, ...] = ()
    config_box: Box | None = None
    payload: Payload | None = None

    def __post_init__(self) -> None:
        if self.config_box is None:
            lo, hi = (
                self.config_enclosure(self.configs)
                if self.configs.size
                else (
                    self.configs,
                    self.configs,
                )
            )
            object.__setattr__(self, "config_box", Box(lo, hi))

    @property
    def n_joints(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, base to tool."""
        return tuple(j.name for j in self.joints)

    @property
    def units(self) -> dict[str, str]:
        """``{"length": ..., "angle": ...}`` as stated in the file."""
        return {"length": self.length_unit, "angle": self.angle_unit}

    def angle_scale(self) -> float:
        """Factor from the model's angle unit to radians."""
        return ANGLE_SCALES[self.angle_unit]

    def _column_scales(self) -> np.ndarray:
        scale = self.angle_scale()
        return np.array([scale if j.is_angular else 1.0 for j in self.joints])

    def _check_configs(self, configs: npt.ArrayLike) -> np.ndarray:
        try:
            array = np.array(configs, dtype=np.float64)
        except (TypeError, ValueError):
            raise PremoError(
                f"configurations must be numbers, shape (N, {self.n_joints})"
            ) from None
        if array.ndim == 1:
            array = array[np.newaxis, :]
        if array.ndim != 2 or array.shape[1] != self.n_joints:
            raise PremoError(
                f"configurations of model {self.name!r} need {self.n_joints} joint values "
                f"each ({', '.join(self.joint_names)}), got shape {np.shape(configs)}"
            )
        if not np.all(np.isfinite(array)):
            raise PremoError("configurations must be finite numbers")
        return array

    def configurations(self, configs: Any = None, option: str = "configs") -> Configurations:
        """Configurations with the enclosures of their exact values (see
        :meth:`_configurations`); under a payload, within the joints' limits, over which the
        deflections are enclosed (:mod:`premo.kinematics.compliance`).

        Raises
        ------
        PremoError
            A configuration outside a joint's limits of a model with a payload.
        """
        out = self._configurations(configs, option)
        if self.payload is None or not len(out):
            return out
        lower, upper = joint_ranges(self)
        for k, j in enumerate(self.joints):
            if j.limits is not None and (
                np.any(out.lo[:, k] < lower[k]) or np.any(out.hi[:, k] > upper[k])
            ):
                div = self.angle_scale() if j.is_angular else 1.0
                lo, hi = (v / div for v in j.limits)
                raise PremoError(
                    f"{option}: joint {j.name!r} must be within its limits [{lo:g}, {hi:g}] (the "
                    "payload's deflection is enclosed over the limits)"
                )
        return out

    def _configurations(self, configs: Any = None, option: str = "configs") -> Configurations:
        """Configurations with the enclosures of their exact values.

        Parameters
        ----------
        configs : None, Configurations, array_like or rows of strings
            ``None``: the model's own configurations (enclosing what the file says), or the
            zero configuration. Numbers: model units, each float the exact binary number it
            is. Rows containing strings (``"90 deg"``, ``"pi/4"``, ``"7.3"``): read exactly,
            as in a model file; errors name `option`.
        option : str
            How errors name the source (``"--config"``).
        """
        if isinstance(configs, Configurations):
            return configs
        if configs is None:
            if len(self.configs):
                box = self.config_box
                assert box is not None
                model = self.configs
                return Configurations(model, self.config_to_internal(model), box.lo, box.hi)
            configs = np.zeros((1, self.n_joints))
        if _has_text(configs):
            rows = [configs] if configs and not isinstance(configs[0], list | tuple) else configs
            units = (self.length_unit, self.angle_unit)
            model, box = read_configs(list(rows), self.joints, *units, where=option)
            return Configurations(model, self.config_to_internal(model), box.lo, box.hi)
        array = self._check_configs(configs)
        lo, hi = self.config_enclosure(array)
        return Configurations(readonly(array), self.config_to_internal(array), lo, hi)

    def config_to_internal(self, configs: npt.ArrayLike) -> np.ndarray:
        """Convert joint configurations from model units to internal units.

        Parameters
        ----------
        configs : array_like
            ``(N, n_joints)`` or ``(n_joints,)`` joint values: revolute and helical joints in
            the model's angle unit, prismatic joints in its length unit.

        Returns
        -------
        numpy.ndarray
            ``(N, n_joints)`` float64: rad for revolute and helical joints, model length unit
            for prismatic joints. ``value_offset`` is not added (the chain adds it).

        Raises
        ------
        PremoError
            If the shape does not match the joints or a value is not finite.
        """
        return self._check_configs(configs) * self._column_scales()

    def config_enclosure(self, configs: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Enclosures, internal units, of the exact joint values of configurations given as
        floats in model units (each float is taken as the exact binary number it is).

        The unit factor (``pi/180`` for degrees) is applied as a certified enclosure and the
        product rounded outward, so the exact value ``q * pi/180`` lies inside.

        Returns
        -------
        lo, hi : numpy.ndarray
            ``(N, n_joints)`` float64, ``lo <= hi``.
        """
        from premo.interval import Interval
        from premo.interval import arithmetic as ar

        array = self._check_configs(configs)
        factor = angle_factor(self.angle_unit).enclose()
        angular = np.array([j.is_angular for j in self.joints])
        scale = Interval(np.where(angular, factor[0], 1.0), np.where(angular, factor[1], 1.0))
        box = ar.mul(Interval(array, array.copy()), scale)
        return np.asarray(box.lo), np.asarray(box.hi)

    def config_from_internal(self, configs: npt.ArrayLike) -> np.ndarray:
        """Inverse of :meth:`config_to_internal`: ``(N, n_joints)`` in model units."""
        return self._check_configs(configs) / self._column_scales()

    def _expression_range(self, expr: Expr) -> tuple[float, float, float]:
        """An expression's value at the shared parameters' nominal values and an
        enclosure of its values over their box, internal units."""
        from premo.interval import Interval
        from premo.interval.ctx import fp, iv

        at = expr.evaluate(fp, {p.name: 0.5 * (p.lo + p.hi) for p in self.parameters})
        box = expr.evaluate(iv, {p.name: Interval(p.lo, p.hi) for p in self.parameters})
        box = box if isinstance(box, Interval) else Interval(box, box)
        return float(at), float(box.lo), float(box.hi)

    def parameter_table(self) -> tuple[ParameterRow, ...]:
        """Every parameter with its interval, in the model's units.

        Vectors give one row per component (``axis.x``, ``axis.y``, ...). Joint values give a
        ``value`` row: ``value_offset +/- value_tol``. Fixtures give their translational play
        ``d`` (x and y), rotational play ``theta`` and centre.
        """
        rows = [self._parameter_row(p) for p in self.parameters]
        for j in self.joints:
            rows += self._joint_rows(j)
        rows += self._box_rows("tool", "tool", "point", self.tool.point, self.length_unit)
        for f in self.fixtures:
            rows += self._fixture_rows(f)
        return tuple(rows)

    def _box_rows(
        self, name: str, kind: str, field: str, box: Box, unit: str
    ) -> list[ParameterRow]:
        """The rows of a box: one, or one per component of a vector."""
        if box.shape == ():
            comps: list[tuple[str, float, float]] = [(field, float(box.lo), float(box.hi))]
        else:
            comps = [
                (f"{field}.{axis}", float(box.lo[i]), float(box.hi[i]))
                for i, axis in enumerate("xyz")
            ]
        exprs = box.exprs or (None,) * len(comps)
        rows = []
        for (label, lo, hi), expr in zip(comps, exprs, strict=True):
            tol = 0.5 * (hi - lo)
            mid, text = 0.5 * (lo + hi), ""
            if expr is not None:
                # [lo, hi] is the tolerance box around the expression's value
                at, e_lo, e_hi = self._expression_range(expr)
                mid, lo, hi, text = mid + at, lo + e_lo, hi + e_hi, expr.text
            rows.append(ParameterRow(name, kind, label, mid, lo, hi, tol, unit, text))
        return rows

    def _parameter_row(self, p: NamedParameter) -> ParameterRow:
        div = self.angle_scale() if p.kind == "angle" else 1.0
        unit = {"length": self.length_unit, "angle": self.angle_unit}.get(p.kind, "1")
        lo, hi = p.lo / div, p.hi / div
        return ParameterRow(
            p.name, "parameter", "value", 0.5 * (lo + hi), lo, hi, 0.5 * (hi - lo), unit
        )

    def _joint_rows(self, j: JointSpec) -> list[ParameterRow]:
        length, angle = self.length_unit, self.angle_unit
        rows = self._box_rows(j.name, j.type, "axis", j.axis, "1")
        if j.type != "prismatic":
            rows += self._box_rows(j.name, j.type, "point", j.point, length)
        if j.type == "helical":
            pitch_unit = unit_label("pitch", length, angle)
            rows += self._box_rows(j.name, j.type, "pitch", j.pitch, pitch_unit)
        div = self.angle_scale() if j.is_angular else 1.0
        offset, tol = j.value_offset / div, j.value_tol / div
        unit = angle if j.is_angular else length
        rows.append(
            ParameterRow(j.name, j.type, "value", offset, offset - tol, offset + tol, tol, unit)
        )
        if j.eccentricity is not None:
            radius, phase = j.eccentricity
            r_lo, r_hi = float(radius.lo), float(radius.hi)
            rows.append(
                ParameterRow(
                    j.name,
                    j.type,
                    "eccentricity",
                    0.5 * (r_lo + r_hi),
                    r_lo,
                    r_hi,
                    0.5 * (r_hi - r_lo),
                    length,
                )
            )
            p_lo, p_hi = float(phase.lo) / div, float(phase.hi) / div
            rows.append(
                ParameterRow(
                    j.name,
                    j.type,
                    "eccentricity_phase",
                    0.5 * (p_lo + p_hi),
                    p_lo,
                    p_hi,
                    0.5 * (p_hi - p_lo),
                    angle,
                )
            )
        if j.stiffness is not None:
            # shown as the stiffness written (the box holds its inverse, the compliance)
            k_lo, k_hi = 1.0 / float(j.stiffness.hi), 1.0 / float(j.stiffness.lo)
            k_unit = "N*m/rad" if j.is_angular else "N/m"
            mid, half = 0.5 * (k_lo + k_hi), 0.5 * (k_hi - k_lo)
            half = half if half > 1e-9 * mid else 0.0  # one value: its inverse's rounding
            rows.append(ParameterRow(j.name, j.type, "stiffness", mid, k_lo, k_hi, half, k_unit))
        for field, box in (("backlash", j.backlash), ("tracking", j.tracking)):
            if box is not None:
                b_lo, b_hi, mid = float(box.lo) / div, float(box.hi) / div, float(box.nominal) / div
                rows.append(
                    ParameterRow(j.name, j.type, field, mid, b_lo, b_hi, 0.5 * (b_hi - b_lo), unit)
                )
        return rows

    def _fixture_rows(self, f: FixtureSpec) -> list[ParameterRow]:
        length, d = self.length_unit, f.d_max
        rows = [
            ParameterRow(f.name, "fixture", f"d.{axis}", 0.0, -d, d, d, length) for axis in "xy"
        ]
        theta = f.theta_max / self.angle_scale()
        rows.append(
            ParameterRow(f.name, "fixture", "theta", 0.0, -theta, theta, theta, self.angle_unit)
        )
        assert f.center_box is not None
        return rows + self._box_rows(f.name, "fixture", "center", f.center_box, length)


def _has_text(configs: Any) -> bool:
    """Whether configurations given as nested sequences contain a string anywhere."""
    if isinstance(configs, str):
        return True
    if isinstance(configs, list | tuple):
        return any(_has_text(c) for c in configs)
    return False
