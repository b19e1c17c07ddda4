"""Tolerance files of ``premo agent robustness``: what varies, by how much, and the readings.

The format (``examples/agents/tolerances/mems.yaml`` is a commented example)::

    distribution: uniform | normal    # normal: truncated at the tolerance, which is 3 sigma
    parameters:
      - parameter: air_gap | width | h_scale | gold_fraction       # per section
        sections: all | [name, ...]                                 # default all
        tolerance: 0.25 um     # +- this (units of the parameter), or
        relative: 0.1          # +- this fraction of the nominal value
        together: false        # true: one draw moves every listed one (one process step)
      - parameter: friction | adhesion                              # per contact
        contacts: all | [dimple, foot]
        relative: 0.1          # friction: mu_s and mu_d scaled together
      - parameter: absorptance | irradiance                         # of the laser drive
        relative: 0.05
    readings:                  # optional: the readings of the model to compare
      conduction: [half-sections, eq7.8]
      heat_transfer: [multiplier, gap]
    operating_frequencies: [800 Hz, 1600 Hz]   # optional (default 0.8 and 1.25 x crossover)

Each listed section or contact is drawn independently, unless ``together: true``: then one
draw (a fraction of each one's tolerance) moves them all. Every error names the file and the
field (``tol.yaml: parameters[2].tolerance: expected a non-negative ...``).
"""

from __future__ import annotations

import copy
import itertools
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.errors import ModelError
from premo.microagent.agentmodel import READINGS, AgentModel, Readings
from premo.units import parse_quantity
from premo.yamlfile import check_keys, parse_yaml, read_text

FloatArray = NDArray[np.float64]

#: parameter -> (what it belongs to, its SI unit, whether it must stay positive)
PARAMETERS: dict[str, tuple[str, str, bool]] = {
    "air_gap": ("sections", "m", True),
    "width": ("sections", "m", True),
    "h_scale": ("sections", "", True),
    "gold_fraction": ("sections", "", False),
    "friction": ("contacts", "", True),
    "adhesion": ("contacts", "N", False),
    "absorptance": ("drive", "", True),
    "irradiance": ("drive", "W/m^2", True),
}
#: the readings a robustness run may compare (rotation needs the time series)
SAMPLED_READINGS = ("conduction", "heat_transfer")
DISTRIBUTIONS = ("uniform", "normal")
_TOP = ("distribution", "parameters", "readings", "operating_frequencies")
_ENTRY = ("parameter", "sections", "contacts", "tolerance", "relative", "together")

__all__ = [
    "DISTRIBUTIONS",
    "PARAMETERS",
    "Factor",
    "Tolerances",
    "load_tolerances",
    "model_with",
    "nominal_absorptance",
]


@dataclass(frozen=True)
class Factor:
    """One drawn quantity: ``parameter`` of ``target`` (a section, a contact, or ``""``) in
    ``[low, high]`` around ``nominal`` (SI; friction: the factor on mu_s and mu_d)."""

    parameter: str
    target: str
    nominal: float
    low: float
    high: float
    #: index of the draw this factor follows (factors drawn together share one)
    draw: int = -1

    @property
    def name(self) -> str:
        """``parameter[target]``, or ``parameter`` for the drive."""
        return f"{self.parameter}[{self.target}]" if self.target else self.parameter


@dataclass(frozen=True)
class Tolerances:
    """A validated tolerance file."""

    source: str
    distribution: str
    factors: tuple[Factor, ...]
    readings: tuple[Readings, ...]
    operating_frequencies: tuple[float, ...]

    def draw(self, samples: int, seed: int) -> FloatArray:
        """Factor values, shape (samples, factors): uniform in the box, or normal with the
        tolerance as 3 sigma, truncated at it (every draw lies in the box)."""
        rng = np.random.default_rng(seed)
        k = 1 + max(f.draw for f in self.factors)
        if self.distribution == "uniform":
            u = rng.uniform(-1.0, 1.0, (samples, k))
        else:
            u = rng.standard_normal((samples, k)) / 3.0
            while np.any(bad := np.abs(u) > 1.0):
                u[bad] = rng.standard_normal(int(bad.sum())) / 3.0
        u = u[:, [f.draw for f in self.factors]]
        lo = np.array([f.low for f in self.factors])
        hi = np.array([f.high for f in self.factors])
        nom = np.array([f.nominal for f in self.factors])
        return np.where(u < 0, nom + u * (nom - lo), nom + u * (hi - nom))


def nominal_absorptance(model: AgentModel) -> float:
    """Absorbed share of the irradiance on bare silicon: ``material.absorptance`` or eq. 7.4."""
    mat = model.material
    if mat.absorptance is not None:
        return mat.absorptance
    return (1.0 - mat.reflectivity) * -math.expm1(-mat.absorption * model.thickness)


def _nominal(model: AgentModel, parameter: str, target: str) -> float:
    if parameter in ("air_gap", "width", "h_scale", "gold_fraction"):
        return float(getattr(model.section(target), parameter))
    if parameter == "friction":
        return 1.0
    if parameter == "adhesion":
        return float(getattr(model, target).adhesion)
    if parameter == "absorptance":
        return nominal_absorptance(model)
    return model.drive.irradiance


def model_with(model: AgentModel, factors: tuple[Factor, ...], values: FloatArray) -> AgentModel:
    """``model`` with every factor set to its value in ``values`` (shape (factors,))."""
    sections = {s.name: s for s in model.sections}
    contacts = {"dimple": model.dimple, "foot": model.foot}
    material, drive = model.material, model.drive
    for f, v in zip(factors, values, strict=True):
        v = float(v)
        if f.parameter in ("air_gap", "width", "h_scale", "gold_fraction"):
            changed: dict[str, Any] = {f.parameter: v}
            sections[f.target] = replace(sections[f.target], **changed)
        elif f.parameter == "friction":
            c = contacts[f.target]
            contacts[f.target] = replace(
                c, static_friction=c.static_friction * v, dynamic_friction=c.dynamic_friction * v
            )
        elif f.parameter == "adhesion":
            contacts[f.target] = replace(contacts[f.target], adhesion=v)
        elif f.parameter == "absorptance":
            material = replace(material, absorptance=v)
        else:
            drive = replace(drive, irradiance=v)
    return replace(
        model,
        sections=tuple(sections[s.name] for s in model.sections),
        dimple=contacts["dimple"],
        foot=contacts["foot"],
        material=material,
        drive=drive,
    )


class _Reader:
    def __init__(self, source: str, model: AgentModel) -> None:
        self.source, self.model = source, model
        self.draws = 0

    def fail(self, field: str, expected: str) -> ModelError:
        return ModelError(self.source, field, expected)

    def mapping(self, data: Any, field: str, keys: tuple[str, ...]) -> dict[str, Any]:
        if not isinstance(data, dict):
            raise self.fail(field, f"expected a mapping, got {type(data).__name__}")
        check_keys(data, keys, self.source, "" if field == "(top level)" else field)
        return data

    def targets(self, d: dict[str, Any], kind: str, field: str) -> list[str]:
        known = [s.name for s in self.model.sections] if kind == "sections" else ["dimple", "foot"]
        other = "contacts" if kind == "sections" else "sections"
        if other in d:
            raise self.fail(f"{field}.{other}", f"this parameter is set per {kind[:-1]}")
        raw = d.get(kind, "all")
        if raw == "all":
            return known
        if not isinstance(raw, list) or not raw or not all(isinstance(t, str) for t in raw):
            raise self.fail(f"{field}.{kind}", f"expected 'all' or a list of {kind} names")
        for t in raw:
            if t not in known:
                raise self.fail(f"{field}.{kind}", f"unknown {kind[:-1]} {t!r}")
        if len(set(raw)) != len(raw):
            raise self.fail(f"{field}.{kind}", "each name at most once")
        return list(raw)

    def entry(self, raw: Any, field: str) -> list[Factor]:
        d = self.mapping(raw, field, _ENTRY)
        name = d.get("parameter")
        if name not in PARAMETERS:
            raise self.fail(
                f"{field}.parameter", f"expected one of {', '.join(PARAMETERS)}, got {name!r}"
            )
        kind, unit, positive = PARAMETERS[name]
        if kind == "drive":
            for key in ("sections", "contacts"):
                if key in d:
                    raise self.fail(f"{field}.{key}", f"{name} belongs to the laser drive")
            targets = [""]
        else:
            targets = self.targets(d, kind, field)
        if ("tolerance" in d) == ("relative" in d):
            raise self.fail(field, "expected exactly one of 'tolerance' and 'relative'")
        key = "tolerance" if "tolerance" in d else "relative"
        tol = parse_quantity(
            d[key], unit if key == "tolerance" else "", self.source, f"{field}.{key}"
        )
        if not (math.isfinite(tol) and tol >= 0):
            raise self.fail(f"{field}.{key}", f"expected a non-negative tolerance, got {d[key]!r}")
        if name == "friction" and key == "tolerance":
            raise self.fail(f"{field}.tolerance", "friction takes a 'relative' tolerance")
        together = d.get("together", False)
        if not isinstance(together, bool):
            raise self.fail(f"{field}.together", f"expected true or false, got {together!r}")
        out = []
        for t in targets:
            nom = _nominal(self.model, name, t)
            half = tol * abs(nom) if key == "relative" else tol
            low, high = nom - half, nom + half
            if (positive and not low > 0) or low < 0:
                what = f"{name} of {t}" if t else name
                raise self.fail(
                    f"{field}.{key}",
                    f"{what} would reach {low:.6g} (nominal {nom:.6g}): expected a "
                    f"{'positive' if positive else 'non-negative'} range",
                )
            if name in ("gold_fraction", "absorptance") and high > 1.0:
                raise self.fail(f"{field}.{key}", f"{name} of {t or 'the film'} would pass 1")
            out.append(Factor(name, t, nom, low, high, self.draws))
            self.draws += 0 if together else 1
        self.draws += 1 if together else 0
        return out


def _readings(r: _Reader, data: Any) -> tuple[Readings, ...]:
    if data is None:
        return (r.model.readings,)
    d = r.mapping(data, "readings", SAMPLED_READINGS)
    choices: list[tuple[str, ...]] = []
    for key in SAMPLED_READINGS:
        raw = d.get(key, [getattr(r.model.readings, key)])
        if not isinstance(raw, list) or not raw or any(v not in READINGS[key] for v in raw):
            raise r.fail(
                f"readings.{key}", f"expected a list of {', '.join(READINGS[key])}, got {raw!r}"
            )
        choices.append(tuple(dict.fromkeys(raw)))
    base = r.model.readings
    return tuple(
        replace(base, **dict(zip(SAMPLED_READINGS, combo, strict=True)))
        for combo in itertools.product(*choices)
    )


def _frequencies(r: _Reader, data: Any) -> tuple[float, ...]:
    if data is None:
        return ()
    if not isinstance(data, list) or not data:
        raise r.fail("operating_frequencies", "expected a list of frequencies, e.g. [800 Hz]")
    out = []
    for i, v in enumerate(data):
        f = parse_quantity(v, "Hz", r.source, f"operating_frequencies[{i}]")
        if not (math.isfinite(f) and f > 0):
            raise r.fail(f"operating_frequencies[{i}]", f"expected a positive frequency, got {v!r}")
        out.append(f)
    return tuple(out)


def tolerances_from_dict(data: Any, model: AgentModel, source: str = "<dict>") -> Tolerances:
    """Validate a parsed tolerance file against the agent it perturbs."""
    r = _Reader(source, model)
    top = r.mapping(data, "(top level)", _TOP)
    dist = top.get("distribution", "uniform")
    if dist not in DISTRIBUTIONS:
        raise r.fail("distribution", f"expected one of {', '.join(DISTRIBUTIONS)}, got {dist!r}")
    raw = top.get("parameters")
    if not isinstance(raw, list) or not raw:
        raise r.fail("parameters", "expected a non-empty list of parameter entries")
    factors = [f for i, e in enumerate(raw) for f in r.entry(e, f"parameters[{i}]")]
    seen: set[str] = set()
    for f in factors:
        if f.name in seen:
            raise r.fail("parameters", f"{f.name} is listed twice")
        seen.add(f.name)
    return Tolerances(
        source=source,
        distribution=dist,
        factors=tuple(factors),
        readings=_readings(r, top.get("readings")),
        operating_frequencies=_frequencies(r, top.get("operating_frequencies")),
    )


def load_tolerances(path: str | Path, model: AgentModel) -> Tolerances:
    """Read and validate a tolerance file for ``model``.

    Raises
    ------
    premo.errors.ModelError
        One line naming the file and the field.
    """
    source = str(path)
    text = read_text(path, source, "tolerance file")
    return tolerances_from_dict(copy.deepcopy(parse_yaml(text, source)), model, source)
