"""Magnetic agent files and driver path CSVs (thesis 7.7.2).

An agent file states the agent cube, the driver cylinder, the arena and the contact, every
dimensional value with its unit (``examples/agents/magnetic.yaml``). A path CSV has the
columns ``x [unit]``, ``y [unit]`` and optionally ``theta [unit]``: the driver's way points
in the stage frame. Every error is one :class:`premo.errors.ModelError` line.
"""

from __future__ import annotations

import copy
import csv
import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from premo.errors import ModelError
from premo.microagent.magnetic import ARRANGEMENTS, MagneticSetup
from premo.units import parse_quantity
from premo.yamlfile import check_keys, parse_yaml, read_text

__all__ = ["load_magnetic", "magnetic_from_dict", "read_path_csv"]

#: each mapping's keys, and for the quantities their SI unit
FIELDS: dict[str, dict[str, str]] = {
    "agent": {"side": "m", "remanence": "T", "mass": "kg"},
    "driver": {"diameter": "m", "height": "m", "remanence": "T"},
    "arena": {"thickness": "m", "size": "m"},
    "contact": {"static_friction": "", "kinetic_friction": "", "drag": "N*s/m"},
}
#: the set-up's attribute for each field
ATTRIBUTE = {
    "agent.side": "agent_side",
    "agent.remanence": "agent_remanence",
    "agent.mass": "agent_mass",
    "driver.diameter": "driver_diameter",
    "driver.height": "driver_height",
    "driver.remanence": "driver_remanence",
    "arena.thickness": "arena_thickness",
    "arena.size": "arena_size",
    "contact.static_friction": "friction_static",
    "contact.kinetic_friction": "friction_kinetic",
    "contact.drag": "drag",
}


def magnetic_from_dict(data: Any, source: str = "<dict>") -> MagneticSetup:
    """A :class:`MagneticSetup` from a parsed agent file; missing fields take the defaults."""
    if not isinstance(data, dict):
        raise ModelError(source, "(top level)", "expected a mapping")
    check_keys(data, ("name", "description", "arrangement", *FIELDS), source, "")
    values: dict[str, Any] = {}
    for key in ("name", "description"):
        if key in data and not isinstance(data[key], str):
            raise ModelError(source, key, f"expected text, got {type(data[key]).__name__}")
    if "arrangement" in data:
        if data["arrangement"] not in ARRANGEMENTS:
            raise ModelError(source, "arrangement", f"expected one of {', '.join(ARRANGEMENTS)}")
        values["arrangement"] = data["arrangement"]
    for group, units in FIELDS.items():
        raw = data.get(group, {})
        if not isinstance(raw, dict):
            raise ModelError(source, group, f"expected a mapping, got {type(raw).__name__}")
        check_keys(raw, units, source, group)
        for key, unit in units.items():
            if key in raw:
                path = f"{group}.{key}"
                value = parse_quantity(raw[key], unit, source, path)
                if not value > 0:
                    raise ModelError(source, path, f"expected a positive value, got {raw[key]!r}")
                values[ATTRIBUTE[path]] = value
    setup = MagneticSetup(**values)
    if setup.agent_side > setup.driver_diameter:
        # magpylib meshes the agent 4x4x4: against a finer mesh 0.6 % off at a side equal
        # to the driver's diameter, 8 % at twice it
        raise ModelError(source, "agent.side", "expected at most driver.diameter")
    if setup.friction_kinetic > setup.friction_static:
        raise ModelError(
            source, "contact.kinetic_friction", "expected at most contact.static_friction"
        )
    return setup


def load_magnetic(path: str | Path) -> MagneticSetup:
    """Read and validate a magnetic agent file."""
    source = str(path)
    text = read_text(path, source, "agent file")
    return magnetic_from_dict(copy.deepcopy(parse_yaml(text, source)), source)


_COLUMN = re.compile(r"^\s*(\w+)\s*\[(.+)\]\s*$")


def _header(header: list[str], source: str) -> list[tuple[str, float]]:
    """The columns' names and SI factors: ``x [mm], y [mm]`` and optionally ``theta [deg]``."""
    names = ("x", "y", "theta")
    out: list[tuple[str, float]] = []
    for k, col in enumerate(header):
        m = _COLUMN.match(col)
        if k >= 3 or m is None or m.group(1) != names[k]:
            raise ModelError(
                source,
                "header",
                f"expected columns 'x [unit]', 'y [unit]'[, 'theta [unit]'], got {col.strip()!r}",
            )
        unit = "m" if k < 2 else "rad"
        out.append(
            (names[k], parse_quantity(f"1 {m.group(2)}", unit, source, f"header.{names[k]}"))
        )
    if len(out) < 2:
        raise ModelError(source, "header", "expected at least the columns 'x [unit]', 'y [unit]'")
    return out


def read_path_csv(path: str | Path, arena_size: float) -> tuple[np.ndarray, np.ndarray]:
    """The driver's way points (n, 2) in m and turns (n,) in rad from a path CSV.

    Lines starting with ``#`` are comments. Every point must lie inside the square arena of
    side ``arena_size`` centred on the stage origin.
    """
    source = str(path)
    text = read_text(path, source, "path file")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    try:
        rows = list(csv.reader(lines))
    except csv.Error as exc:
        raise ModelError(source, "rows", f"expected CSV ({exc})") from None
    if not rows:
        raise ModelError(source, "header", "expected columns 'x [unit]', 'y [unit]'")
    columns = _header(rows[0], source)
    data = []
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(columns):
            raise ModelError(source, f"row {n}", f"expected {len(columns)} numbers")
        try:
            values = [float(v) * f for v, (_, f) in zip(row, columns, strict=True)]
        except ValueError:
            raise ModelError(source, f"row {n}", "expected numbers") from None
        if not all(math.isfinite(v) for v in values):
            raise ModelError(source, f"row {n}", "expected finite numbers")
        if max(abs(values[0]), abs(values[1])) > arena_size / 2:
            raise ModelError(
                source, f"row {n}", f"expected a point inside the arena (side {arena_size:g} m)"
            )
        data.append(values + [0.0] * (3 - len(values)))
    if len(data) < 2:
        raise ModelError(source, "rows", "expected at least two way points")
    table = np.array(data)
    return table[:, :2], table[:, 2]
