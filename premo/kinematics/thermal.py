"""Thermal expansion in model files: a shared temperature scales link lengths and axis points.

The ``thermal:`` section of a model file (``docs/model-format.md``) states the temperature at
which the lengths were written, the machine's temperature interval, expansion coefficients
per material and the material of each link (``base``: from the origin to the first axis
point; ``<joint>``: the link after that joint). A link may have its own temperature interval.

The reader turns it into what the format already has: one shared parameter per temperature
(``dT``, ``dT_<link>``: the deviation in K from the reference) and, for every axis point and
the tool point, the expression ``sum over links (1 + alpha_l dT_l) s_l`` of the link vectors
``s_l`` leading to it (consecutive points at the zero configuration, read exactly). Links of
one material and temperature are summed first, so a chain of one material is ``(1 + alpha dT)
q`` with ``dT`` once. Everything downstream (bounds, Monte Carlo, sensitivity, design,
calibration) then sees a shared parameter, so the correlation between links is kept. A point's
own tolerance stays a tolerance around the scaled point. Axis directions, pitches, joint
travels and fixtures are not scaled.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from decimal import Decimal, localcontext
from fractions import Fraction
from typing import Any

from premo.errors import ModelError

__all__ = ["expand_thermal", "reference_kelvin"]

_TEMP = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(degC|°C|K)\s*$")
_COEF = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(/K|1/K|ppm/K)\s*$")
_KELVIN_OFFSET = Fraction(27315, 100)


def _decimal(q: Fraction) -> str:
    """``q`` as exact text: a decimal where it has one, else a parenthesised quotient."""
    den = q.denominator
    while den % 2 == 0:
        den //= 2
    while den % 5 == 0:
        den //= 5
    if den != 1:
        return f"({q.numerator}/{q.denominator})"
    with localcontext() as ctx:
        ctx.prec = 200
        text = format(Decimal(q.numerator) / Decimal(q.denominator), "f")
    return f"({text})" if text.startswith("-") else text


class _Thermal:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, path: str, expected: str) -> ModelError:
        return ModelError(self.source, path, expected)

    def temperature(self, obj: Any, path: str, absolute: bool = True) -> Fraction:
        """A temperature in K (``"20 degC"``, ``"293.15 K"``) or, not absolute, a
        difference (``"5 K"``)."""
        m = _TEMP.match(obj) if isinstance(obj, str) else None
        if m is None or (not absolute and m.group(2) != "K"):
            what = "a temperature such as '20 degC' or '293.15 K'" if absolute else "'5 K'"
            raise self.fail(path, f"{what} (got {obj!r})")
        value = Fraction(m.group(1))
        return value + _KELVIN_OFFSET if absolute and m.group(2) != "K" else value

    def interval(self, obj: Any, path: str, ref: Fraction) -> tuple[Fraction, Fraction]:
        """A temperature interval (``[15 degC, 25 degC]`` or ``{nominal, tol}``) as
        deviations from the reference."""
        if isinstance(obj, Mapping):
            extra = set(obj) - {"nominal", "tol"}
            if extra or "nominal" not in obj:
                raise self.fail(path, "a mapping {nominal: '20 degC', tol: '5 K'}")
            nom = self.temperature(obj["nominal"], f"{path}.nominal")
            tol = self.temperature(obj.get("tol", "0 K"), f"{path}.tol", absolute=False)
            if tol < 0:
                raise self.fail(f"{path}.tol", f"a tolerance >= 0 K (got {obj['tol']!r})")
            return nom - tol - ref, nom + tol - ref
        if not isinstance(obj, list | tuple) or len(obj) != 2:
            raise self.fail(
                path, f"[low, high] temperatures such as [15 degC, 25 degC] (got {obj!r})"
            )
        lo = self.temperature(obj[0], f"{path}[0]")
        hi = self.temperature(obj[1], f"{path}[1]")
        if lo > hi:
            raise self.fail(path, f"low <= high (got {obj!r})")
        return lo - ref, hi - ref

    def coefficient(self, obj: Any, path: str) -> Fraction:
        m = _COEF.match(obj) if isinstance(obj, str) else None
        if m is None:
            raise self.fail(path, f"an expansion coefficient such as '11.5e-6 /K' (got {obj!r})")
        value = Fraction(m.group(1))
        return value / 10**6 if m.group(2) == "ppm/K" else value


def reference_kelvin(text: Any) -> Fraction:
    """A temperature of the thermal section (``"20 degC"``) in K, exactly."""
    return _Thermal("").temperature(text, "thermal.reference")


def _parameter_name(link: str, taken: set[str]) -> str:
    name = "dT_" + re.sub(r"\W", "_", link)
    while name in taken:
        name += "_"
    return name


def _links(
    t: _Thermal, section: Mapping[str, Any], spec: Mapping[str, Any], ref: Fraction
) -> tuple[dict[str, tuple[Fraction, str]], dict[str, tuple[Fraction, Fraction]]]:
    """Per link: (coefficient, temperature parameter); and the new parameters."""
    materials_obj = section.get("materials", {})
    if not isinstance(materials_obj, Mapping):
        raise t.fail("thermal.materials", "a mapping of material names to coefficients")
    materials = {
        str(k): t.coefficient(v, f"thermal.materials.{k}") for k, v in materials_obj.items()
    }
    params = {"dT": t.interval(section["temperature"], "thermal.temperature", ref)}
    own = spec.get("parameters") or {}
    taken = set(own) | {"dT"}
    if "dT" in own:
        raise t.fail("parameters.dT", "a name other than dT (the thermal section uses it)")
    joints = [j.get("name") for j in _joint_list(spec) if isinstance(j, Mapping)]
    links_obj = section.get("links", {})
    if not isinstance(links_obj, Mapping):
        raise t.fail("thermal.links", "a mapping of links (base or a joint name) to materials")
    out: dict[str, tuple[Fraction, str]] = {}
    for link, value in links_obj.items():
        path = f"thermal.links.{link}"
        if link != "base" and link not in joints:
            raise t.fail(path, f"base or a joint name ({', '.join(map(str, joints))})")
        material, temp = value, "dT"
        if isinstance(value, Mapping):
            extra = set(value) - {"material", "temperature"}
            if extra or "material" not in value:
                raise t.fail(path, "a material name or {material: ..., temperature: [...]}")
            material = value["material"]
            if "temperature" in value:
                temp = _parameter_name(str(link), taken)
                taken.add(temp)
                params[temp] = t.interval(value["temperature"], f"{path}.temperature", ref)
        if material not in materials:
            raise t.fail(path, f"one of the materials {', '.join(materials)} (got {material!r})")
        out[str(link)] = (materials[material], temp)
    # every link says what it is made of: one left out is not silently rigid
    for link in ["base", *map(str, joints)]:
        if link not in out:
            raise t.fail(
                f"thermal.links.{link}",
                "a required entry (missing): every link (base and the one after each joint) "
                "names its material (a material of '0 /K' for one that does not expand)",
            )
    return out, params


def _joint_list(spec: Mapping[str, Any]) -> list[Any]:
    """The joints as written, if a list (the reader refuses anything else later)."""
    joints = spec.get("joints")
    return list(joints) if isinstance(joints, list | tuple) else []


def _point_sequence(spec: Mapping[str, Any]) -> list[tuple[str, str, Any]]:
    """(link the segment to it belongs to, path, the mapping holding ``point``) of every
    axis point and the tool point, base to tool."""
    seq: list[tuple[str, str, Any]] = []
    previous = "base"
    for i, j in enumerate(_joint_list(spec)):
        if isinstance(j, Mapping) and "point" in j and j.get("type") != "prismatic":
            seq.append((previous, f"joints[{i}]", j))
        if isinstance(j, Mapping):
            previous = str(j.get("name"))
    tool = spec.get("tool")
    if isinstance(tool, Mapping) and "point" in tool:
        seq.append((previous, "tool", tool))
    return seq


def expand_thermal(
    reader: Any, spec: Mapping[str, Any]
) -> tuple[dict[str, Any], dict[str, list[str]]]:
    """The model mapping with its ``thermal`` section turned into scaled points, and the
    shared temperature parameters they use (see the module docstring). ``reader`` reads the
    exact values of the points (a :class:`~premo.kinematics.values.ValueReader` with its
    units and the file's own parameters read)."""
    t = _Thermal(reader.source)
    section = spec["thermal"]
    if not isinstance(section, Mapping):
        raise t.fail("thermal", "a mapping with reference, temperature, materials and links")
    unknown = set(section) - {"reference", "temperature", "materials", "links"}
    if unknown:
        raise t.fail(
            f"thermal.{sorted(unknown)[0]}", "one of reference, temperature, materials, links"
        )
    for key in ("reference", "temperature"):
        if key not in section:
            raise t.fail(f"thermal.{key}", "a required entry (missing)")
    ref = t.temperature(section["reference"], "thermal.reference")
    links, params = _links(t, section, spec, ref)
    out = copy.deepcopy(dict(spec))
    del out["thermal"]
    temperatures = {name: [_decimal(lo), _decimal(hi)] for name, (lo, hi) in params.items()}
    seq = _point_sequence(out)
    last = [Fraction(0)] * 3
    # the sum of the link vectors so far, grouped by (coefficient, temperature)
    groups: list[dict[tuple[Fraction, str] | None, Fraction]] = [{}, {}, {}]
    for link, path, holder in seq:
        owner = links.get(link)
        if not isinstance(holder["point"], list | tuple) or len(holder["point"]) != 3:
            raise t.fail(f"{path}.point", f"a list of 3 components (got {holder['point']!r})")
        point = list(holder["point"])
        tol = holder.get("point_tol", 0)
        tols = list(tol) if isinstance(tol, list | tuple) else [tol, tol, tol]
        for c in range(3):
            where = f"{path}.point[{c}]"
            value, half = _exact_point(reader, point[c], where, t)
            seg = value - last[c]
            last[c] = value
            groups[c][owner] = groups[c].get(owner, Fraction(0)) + seg
            point[c] = _expression(groups[c])
            if half:
                own = reader.tolerance(tols[c], f"{path}.point_tol", "length") if tols[c] else None
                total = half + (own.hi if own is not None else 0)
                tols[c] = _decimal(total)
        holder["point"] = point
        if any(tols):
            holder["point_tol"] = tols
    return out, temperatures


def _exact_point(reader: Any, obj: Any, where: str, t: _Thermal) -> tuple[Fraction, Fraction]:
    """A point component's exact value (the midpoint of a ``[lo, hi]`` pair) and its
    half-width."""
    if isinstance(obj, str) and reader.expression(obj, where) is not None:
        raise t.fail(where, "a number (thermal expansion scales written points, not expressions)")
    pair = isinstance(obj, list | tuple)
    exact = reader.interval(obj, where, "length") if pair else reader.exact(obj, where, "length")
    if not pair and exact.lo != exact.hi:
        raise t.fail(where, "a decimal length (thermal expansion needs its exact value)")
    return (exact.lo + exact.hi) / 2, (exact.hi - exact.lo) / 2


def _expression(group: dict[tuple[Fraction, str] | None, Fraction]) -> str:
    terms = []
    for key, total in group.items():
        if total == 0:
            continue
        if key is None:
            terms.append(_decimal(total))
        else:
            alpha, temp = key
            terms.append(f"{_decimal(total)} * (1 + {_decimal(alpha)} * {temp})")
    return " + ".join(terms) if terms else "0"
