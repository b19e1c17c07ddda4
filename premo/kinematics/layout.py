"""The parameter vector of a chain: where each uncertain quantity of a model lives in it.

Shared named parameters come first, then per joint its axis, axis point (revolute and
helical), pitch (helical) and joint-value deviation, then the tool point, then per fixture
its translational play ``d`` (x, y) and rotational play ``theta``. :class:`ParameterLayout`
builds that order from a model; :class:`~premo.kinematics.chain.Chain` evaluates it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from premo.kinematics.model import Model


@dataclass(frozen=True)
class Field:
    """Where a model field lives in the parameter vector: one index per component, and per
    component an optional expression over the named parameters added to it."""

    index: tuple[int, ...]
    exprs: tuple[Any, ...]


@dataclass(frozen=True)
class Parameter:
    """One scalar uncertain parameter of a chain.

    Attributes
    ----------
    name : str
        ``"<element>.<field>[.<component>]"``, e.g. ``"theta.axis.x"``, ``"x.value"``.
    element : str
        The joint, ``"tool"`` or the fixture it belongs to.
    kind : str
        ``"direction"``, ``"length"``, ``"angle"`` or ``"pitch"`` (length per rad).
    lo, hi : float
        The box, internal units (rad for angles; joint values are deviations from the
        commanded configuration): an outward enclosure of the exact values written.
    nominal : float
        The float nearest the value written (the midpoint of a ``[lo, hi]`` pair).
    fixed : bool
        Whether the exact value written is one number: the box is then only its binary64
        enclosure, and the parameter is not one a user varies (no tolerance).
    """

    name: str
    element: str
    kind: str
    lo: float
    hi: float
    nominal: float
    fixed: bool = False


class ParameterLayout:
    """The parameters of ``model`` in chain order, and where each field is.

    Attributes
    ----------
    parameters : list of Parameter
    named : dict
        Shared parameter name to its index.
    joints : list of dict
        Per joint: ``spec`` (the joint), ``axis``, ``point`` and ``pitch`` (:class:`Field`,
        where the joint has them) and ``value`` (an index).
    tool : Field
        The tool point.
    fixtures : list of dict
        Per fixture: ``spec`` and the indices ``dx``, ``dy``, ``phi``.
    """

    def __init__(self, model: Model) -> None:
        self.parameters: list[Parameter] = []
        # shared named parameters first; a field component written as an expression over
        # them is evaluated from P, plus its own tolerance parameter
        self.named: dict[str, int] = {}
        for npar in model.parameters:
            self.named[npar.name] = len(self.parameters)
            nominal = 0.5 * npar.lo + 0.5 * npar.hi if npar.nominal is None else npar.nominal
            self.parameters.append(
                Parameter(npar.name, "parameters", npar.kind, npar.lo, npar.hi, nominal, npar.fixed)
            )
        #: (parameter index, joint index) of every joint deflection under the payload; their
        #: boxes are [0, 0] here, the chain encloses them (:mod:`premo.kinematics.compliance`)
        self.compliance: list[tuple[int, int]] = []
        self._loaded = model.payload is not None
        self.joints: list[dict[str, Any]] = [self._joint(j, k) for k, j in enumerate(model.joints)]
        self.tool = self._vector("tool", "point", "length", model.tool.point)
        self.fixtures: list[dict[str, Any]] = [
            {
                "spec": f,
                "dx": self._scalar(f.name, "d.x", "length", -f.d_max, f.d_max),
                "dy": self._scalar(f.name, "d.y", "length", -f.d_max, f.d_max),
                "phi": self._scalar(f.name, "theta", "angle", -f.theta_max, f.theta_max),
            }
            for f in model.fixtures
        ]

    def _vector(self, element: str, field: str, kind: str, box: Any) -> Field:
        out = []
        for i, c in enumerate("xyz"):
            out.append(len(self.parameters))
            self.parameters.append(
                Parameter(
                    f"{element}.{field}.{c}",
                    element,
                    kind,
                    float(box.lo[i]),
                    float(box.hi[i]),
                    float(box.nominal[i]),
                    bool(box.fixed[i]),
                )
            )
        exprs = tuple(box.exprs) if box.exprs else (None, None, None)
        return Field(tuple(out), exprs)

    def _scalar(
        self,
        element: str,
        field: str,
        kind: str,
        lo: float,
        hi: float,
        nominal: float = 0.0,
        fixed: bool = False,
    ) -> int:
        self.parameters.append(
            Parameter(f"{element}.{field}", element, kind, float(lo), float(hi), nominal, fixed)
        )
        return len(self.parameters) - 1

    def _boxed(self, element: str, field: str, kind: str, box: Any) -> int:
        """A scalar parameter from a model box (its enclosure, nominal and fixedness)."""
        lo, hi, nominal = float(box.lo), float(box.hi), float(box.nominal)
        return self._scalar(element, field, kind, lo, hi, nominal, bool(box.fixed))

    def _joint(self, j: Any, k: int) -> dict[str, Any]:
        entry: dict[str, Any] = {"spec": j}
        entry["axis"] = self._vector(j.name, "axis", "direction", j.axis)
        if j.type != "prismatic":
            entry["point"] = self._vector(j.name, "point", "length", j.point)
        if j.type == "helical":
            k_pitch = self._boxed(j.name, "pitch", "pitch", j.pitch)
            entry["pitch"] = Field((k_pitch,), tuple(j.pitch.exprs) or (None,))
        assert j.value is not None
        kind = "angle" if j.type != "prismatic" else "length"
        entry["value"] = self._boxed(j.name, "value", kind, j.value)
        # further terms of the joint value, each a parameter of its own (so that encoder
        # synthesis, which replaces ``value``, keeps them)
        extras = [
            self._boxed(j.name, field, kind, box)
            for field, box in (("backlash", j.backlash), ("tracking", j.tracking))
            if box is not None
        ]
        if self._loaded and j.stiffness is not None:
            self.compliance.append((len(self.parameters), k))
            extras.append(self._scalar(j.name, "compliance", kind, 0.0, 0.0))
        if extras:
            entry["extras"] = tuple(extras)
        if j.eccentricity is not None:
            from premo.kinematics.eccentricity import basis

            radius, phase = j.eccentricity
            r = self._boxed(j.name, "eccentricity", "length", radius)
            a = self._boxed(j.name, "eccentricity_phase", "angle", phase)
            entry["eccentricity"] = (r, a, *basis(j.axis.nominal))
        return entry


__all__ = ["Field", "Parameter", "ParameterLayout"]
