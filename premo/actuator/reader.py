"""The strict reader of netlist files (see :mod:`premo.actuator.netlist`).

Same rules as model files: the shared YAML reader (:mod:`premo.yamlfile`), unknown keys
refused with the closest known one, ``parameters:`` usable in any numeric field through
arithmetic expressions (:mod:`premo.kinematics.expr`), and every error one
``FILE: FIELD: expected ...`` line. Bare numbers are in the file's units (``units:``);
temperatures in K; material constants must state their units.

The parsed document is kept on the netlist, so that a sweep changes a parameter and
re-evaluates the expressions without reading the file or pint again (quantity strings and
expressions are parsed once, then cached).
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import Any

from premo.actuator.fields import MAX_ELEMENTS, FieldReader, show
from premo.actuator.parts import (
    Beam,
    FixedTemperature,
    Heat,
    JouleCurrent,
    LaserSpot,
    Material,
    Netlist,
    Parameter,
    Source,
)
from premo.actuator.units import (
    ANGLE_UNITS,
    FORCE_UNITS,
    LENGTH_UNITS,
    QuantityError,
    quantity_si,
    registry,
    si_dimension,
)
from premo.errors import ModelError, PremoError
from premo.kinematics.expr import FUNCTIONS
from premo.yamlfile import check_keys, read_yaml

__all__ = ["MAX_ELEMENTS", "build", "read_document", "written_value"]

TOP_KEYS = (
    "name",
    "units",
    "material",
    "thickness",
    "elements",
    "parameters",
    "nodes",
    "anchors",
    "beams",
    "loads",
    "springs",
    "heat",
)
MATERIAL_KEYS = ("E", "nu", "density", "alpha", "k", "resistivity")
BEAM_KEYS = ("from", "to", "width", "thickness", "elements", "temperature_rise", "name")
_MATERIAL_KINDS = {
    "E": "pressure",
    "nu": "number",
    "density": "density",
    "alpha": "expansion",
    "k": "conductivity",
    "resistivity": "resistivity",
}


def read_document(source: str | os.PathLike[str] | Mapping[str, Any]) -> tuple[Any, str]:
    """The parsed YAML document of a netlist and the name errors give it."""
    if isinstance(source, Mapping):
        return source, "<dict>"
    name = os.fspath(source)
    return read_yaml(source, "netlist file", name), name


@lru_cache(maxsize=1024)
def _quantity_parts(text: str) -> tuple[str, float, float, str] | None:
    """Kind, SI value, written magnitude and written unit of a quantity string (None for a
    bare number or an unknown kind); cached, as sweeps rebuild the same parameters."""
    found = si_dimension(text)
    if found is None:
        return None
    q: Any = registry().Quantity(text)
    return found[0], found[1], float(q.magnitude), f"{q.units:~P}"


class _Reader(FieldReader):
    """The sections of one netlist document."""

    def read_units(self, obj: Any) -> None:
        spec = self.mapping(obj, "units", ("length", "force", "angle"))
        tables = (("length", LENGTH_UNITS), ("force", FORCE_UNITS), ("angle", ANGLE_UNITS))
        for key, table in tables:
            if key in spec:
                unit = spec[key]
                if not isinstance(unit, str) or unit not in table:
                    known = ", ".join(table)
                    raise self.fail(f"units.{key}", f"one of {known} (got {show(unit)})")
                self.units[key] = unit
                self.scales[key] = table[unit]

    def read_parameters(self, obj: Any, overrides: Mapping[str, float | str]) -> None:
        if not isinstance(obj, Mapping):
            raise self.fail("parameters", f"a mapping of names to values (got {show(obj)})")
        for name, value in obj.items():
            path = f"parameters.{name}"
            if not isinstance(name, str) or not name.isidentifier() or name in (*FUNCTIONS, "pi"):
                raise self.fail(path, "a name that is an identifier other than sin, cos, sqrt, pi")
            self.params[name] = self.parameter(value, path)
            if name in overrides:
                self.params[name] = self.override(self.params[name], overrides[name], name)
        unknown = sorted(set(overrides) - set(self.params))
        if unknown:
            known = ", ".join(self.params) or "none"
            raise ModelError(
                self.source, f"parameters.{unknown[0]}", f"a parameter of the netlist ({known})"
            )

    def parameter(self, value: Any, path: str) -> Parameter:
        if isinstance(value, str) and self.expression(value, path) is not None:
            return Parameter(self.value(value, path, "number"))
        if isinstance(value, str):
            found = _quantity_parts(value)
            if found is not None:
                kind, si, written, unit = found
                v = si / self.scales.get(kind, 1.0)
                return Parameter(v, unit, v / written if written else 1.0, kind)
        return Parameter(self.value(value, path, "number"))

    def override(self, param: Parameter, value: float | str, name: str) -> Parameter:
        option = f"parameters.{name}"
        if isinstance(value, str):
            try:
                si = quantity_si(value, param.kind, self.scales.get(param.kind, 1.0) * param.scale)
            except QuantityError as exc:
                raise ModelError(self.source, option, f"expected {exc}") from None
            v = si / self.scales.get(param.kind, 1.0)
        else:
            v = float(value) * param.scale
        if not math.isfinite(v):
            raise ModelError(self.source, option, f"expected a finite value (got {value!r})")
        return Parameter(v, param.unit, param.scale, param.kind)

    def material(self, obj: Any) -> Material:
        spec = self.mapping(obj, "material", MATERIAL_KEYS, MATERIAL_KEYS[:5])
        vals = {
            key: self.positive(spec[key], f"material.{key}", _MATERIAL_KINDS[key], key == "nu")
            for key in MATERIAL_KEYS
            if key in spec
        }
        if not vals["nu"] < 0.5:
            raise self.fail("material.nu", f"a Poisson's ratio below 0.5 (got {spec['nu']!r})")
        return Material(**vals)

    def nodes(self, obj: Any) -> dict[str, tuple[float, float]]:
        if not isinstance(obj, Mapping) or not obj:
            raise self.fail("nodes", f"a mapping of node names to [x, y] (got {show(obj)})")
        out: dict[str, tuple[float, float]] = {}
        for name, xy in obj.items():
            if not isinstance(name, str) or not name:
                raise self.fail("nodes", f"node names that are strings (got {name!r})")
            out[name] = self.vector(xy, f"nodes.{name}", "length")
        return out

    def beam(self, obj: Any, path: str, doc: Mapping[str, Any], nodes: Mapping[str, Any]) -> Beam:
        spec = self.mapping(obj, path, BEAM_KEYS, ("from", "to", "width"))
        start = self.node(spec["from"], f"{path}.from", nodes)
        end = self.node(spec["to"], f"{path}.to", nodes)
        if start == end:
            raise self.fail(f"{path}.to", f"a node other than its start {start!r}")
        (x0, y0), (x1, y1) = nodes[start], nodes[end]
        if math.hypot(x1 - x0, y1 - y0) == 0.0:
            raise self.fail(path, f"a beam of non-zero length ({start!r} and {end!r} coincide)")
        if "thickness" in spec:
            thickness = self.positive(spec["thickness"], f"{path}.thickness", "length")
        elif "thickness" in doc:
            thickness = self.positive(doc["thickness"], "thickness", "length")
        else:
            raise self.fail(f"{path}.thickness", "a thickness here or at the top level")
        n_el = spec.get("elements", doc.get("elements", 8))
        elements = self.count(n_el, f"{path}.elements" if "elements" in spec else "elements")
        rise = spec.get("temperature_rise")
        name = spec.get("name", "")
        if not isinstance(name, str):
            raise self.fail(f"{path}.name", f"a string (got {show(name)})")
        return Beam(
            start,
            end,
            self.positive(spec["width"], f"{path}.width", "length"),
            thickness,
            elements,
            None if rise is None else self.value(rise, f"{path}.temperature_rise", "temperature"),
            name,
        )

    def attached(
        self, obj: Any, path: str, key: str, kind: str, nodes: Mapping[str, Any]
    ) -> list[tuple[str, tuple[float, float]]]:
        out = []
        for i, item in enumerate(self.sequence(obj, path, f"{{node: ..., {key}: [x, y]}}")):
            at = f"{path}[{i}]"
            spec = self.mapping(item, at, ("node", key), ("node", key))
            node = self.node(spec["node"], f"{at}.node", nodes)
            vec = self.vector(spec[key], f"{at}.{key}", kind)
            if kind == "stiffness" and min(vec) < 0:
                raise self.fail(f"{at}.{key}", "stiffnesses >= 0")
            out.append((node, vec))
        return out

    def heat(self, obj: Any, nodes: Mapping[str, Any], anchors: Sequence[str]) -> Heat:
        spec = self.mapping(obj, "heat", ("gap", "air_conductivity", "sources"), ("gap",))
        gap = self.positive(spec["gap"], "heat.gap", "length")
        air = spec.get("air_conductivity", "0.026 W/m/K")
        k_air = self.positive(air, "heat.air_conductivity", "conductivity")
        sources = self.sequence(spec.get("sources", []), "heat.sources", "heat sources")
        out = tuple(
            self.heat_source(s, f"heat.sources[{i}]", nodes, anchors) for i, s in enumerate(sources)
        )
        return Heat(gap, k_air, out)

    def heat_source(
        self, obj: Any, path: str, nodes: Mapping[str, Any], anchors: Sequence[str]
    ) -> Source:
        kinds = ("laser", "current", "fixed")
        if not isinstance(obj, Mapping) or len(obj) != 1:
            one = ", ".join(kinds)
            raise self.fail(path, f"a mapping with one key of {one} (got {show(obj)})")
        check_keys(obj, kinds, self.source, path)
        kind, spec = next(iter(obj.items()))
        at = f"{path}.{kind}"
        if kind == "laser":
            keys = ("at", "power", "radius", "reflectivity", "absorption")
            spec = self.mapping(spec, at, keys, keys[:3])
            centre = spec["at"]
            xy = (
                nodes[self.node(centre, f"{at}.at", nodes)]
                if isinstance(centre, str)
                else (self.vector(centre, f"{at}.at", "length"))
            )
            refl = self.value(spec.get("reflectivity", 0.3), f"{at}.reflectivity", "number")
            if not 0.0 <= refl <= 1.0:
                raise self.fail(f"{at}.reflectivity", f"a share in [0, 1] (got {refl})")
            return LaserSpot(
                xy,
                self.positive(spec["power"], f"{at}.power", "power", zero=True),
                self.positive(spec["radius"], f"{at}.radius", "length"),
                refl,
                self.positive(spec.get("absorption", "1e5 /m"), f"{at}.absorption", "absorption"),
            )
        if kind == "current":
            spec = self.mapping(spec, at, ("current", "between"), ("current", "between"))
            pair = spec["between"]
            if not isinstance(pair, list | tuple) or len(pair) != 2:
                raise self.fail(f"{at}.between", f"two anchors [a, b] (got {show(pair)})")
            a, b = (self.node(n, f"{at}.between[{j}]", nodes) for j, n in enumerate(pair))
            for j, n in enumerate((a, b)):
                if n not in anchors:
                    raise self.fail(f"{at}.between[{j}]", f"an anchor ({', '.join(anchors)})")
            if a == b:
                raise self.fail(f"{at}.between", "two different anchors")
            return JouleCurrent(self.value(spec["current"], f"{at}.current", "current"), (a, b))
        spec = self.mapping(spec, at, ("node", "temperature_rise"), ("node", "temperature_rise"))
        node = self.node(spec["node"], f"{at}.node", nodes)
        rise = self.value(spec["temperature_rise"], f"{at}.temperature_rise", "temperature")
        return FixedTemperature(node, rise)


def build(doc: Any, source: str, overrides: Mapping[str, float | str]) -> Netlist:
    """A :class:`Netlist` from a parsed document, some parameters replaced.

    Raises
    ------
    premo.errors.ModelError
        The first problem found, naming ``source`` and the field.
    """
    r = _Reader(source)
    spec = r.mapping(doc, "", TOP_KEYS, ("material", "nodes", "anchors", "beams"))
    if "units" in spec:
        r.read_units(spec["units"])
    r.read_parameters(spec.get("parameters", {}), overrides)
    name = spec.get("name", os.path.basename(source))
    if not isinstance(name, str):
        raise r.fail("name", f"a string (got {show(name)})")
    material = r.material(spec["material"])
    nodes = r.nodes(spec["nodes"])
    anchor_list = r.sequence(spec["anchors"], "anchors", "node names")
    if not anchor_list:
        raise r.fail("anchors", "at least one clamped node (an actuator must be held somewhere)")
    anchors = tuple(r.node(a, f"anchors[{i}]", nodes) for i, a in enumerate(anchor_list))
    beam_list = r.sequence(spec["beams"], "beams", "beams {from, to, width}")
    if not beam_list:
        raise r.fail("beams", "at least one beam")
    beams = tuple(r.beam(b, f"beams[{i}]", spec, nodes) for i, b in enumerate(beam_list))
    used = {n for b in beams for n in (b.start, b.end)}
    for n in nodes:
        if n not in used:
            raise r.fail(f"nodes.{n}", "a node that some beam starts or ends at")
    heat = r.heat(spec["heat"], nodes, anchors) if "heat" in spec else None
    if heat is not None and material.resistivity is None:
        for i, s in enumerate(heat.sources):
            if isinstance(s, JouleCurrent):
                raise r.fail(
                    "material.resistivity", f"a resistivity for the current of heat.sources[{i}]"
                )
    return Netlist(
        name=name,
        source=source,
        material=material,
        nodes=nodes,
        anchors=anchors,
        beams=beams,
        loads=tuple(r.attached(spec.get("loads", []), "loads", "force", "force", nodes)),
        springs=tuple(
            r.attached(spec.get("springs", []), "springs", "stiffness", "stiffness", nodes)
        ),
        heat=heat,
        parameters=dict(r.params),
        units=dict(r.units),
        document=doc,
        rebuild=functools.partial(build, doc, source),
    )


def written_value(netlist: Netlist, name: str, text: str, option: str) -> float:
    """A value for parameter ``name`` in the unit it was written in: a bare number as is, a
    quantity string converted (``--from "0.5 deg"``).

    Raises
    ------
    premo.errors.PremoError
        Text that is not a number or a quantity of the parameter's dimension.
    """
    param = netlist.parameters[name]
    try:
        value = float(text)
    except ValueError:
        tables = {"length": LENGTH_UNITS, "force": FORCE_UNITS, "angle": ANGLE_UNITS}
        table = tables.get(param.kind)
        factor = table.get(netlist.units.get(param.kind, ""), 1.0) if table else 1.0
        try:
            si = quantity_si(text, param.kind, factor * param.scale)
        except QuantityError as exc:
            raise PremoError(f"{option}: expected {exc}") from None
        value = si / factor / param.scale
    if not math.isfinite(value):
        raise PremoError(f"{option}: expected a finite number (got {text!r})")
    return value
