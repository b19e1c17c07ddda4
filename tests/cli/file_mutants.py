"""Seeded mutations of valid model and agent files, each one known to be invalid (or, for a
deleted optional key, known to stay valid).

The schemas below are written from the documented formats (``docs/model-format.md`` and
the ``premo/microagent/agentfile.py`` docstring), not read from the code under test: a
mutant is invalid because the format says so. Every operator states why its mutants break
the format; operators that cannot know this for a node leave the node alone.
"""

from __future__ import annotations

import copy
import random
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import yaml

Path_ = tuple[str | int, ...]


@dataclass(frozen=True)
class Mutant:
    """One mutated file: its bytes, what was done, and whether it must stay valid."""

    data: bytes
    what: str
    valid: bool = False


@dataclass(frozen=True)
class Schema:
    """What a file kind's format says about its fields (``*`` matches any key or index)."""

    kind: str
    #: leaves that are names or keywords, not numbers or quantities
    strings: tuple[str, ...]
    #: keys whose deletion keeps the file valid (documented defaults)
    optional: tuple[str, ...]
    #: subtrees no operator touches (user-chosen names other fields refer to)
    frozen: tuple[str, ...]
    #: numeric leaves that must be > 0 (a tiny negative or a zero breaks them)
    positive: Callable[[Path_], bool]
    #: where a zero breaks the field (an underflow to 0): whole lists or single leaves
    nonzero: Callable[[Path_], bool]


def _match(path: Path_, pattern: str) -> bool:
    parts = [p for p in re.split(r"\.|\[|\]", pattern) if p]
    if len(parts) != len(path):
        return False
    return all(p == "*" or p == str(k) for p, k in zip(parts, path, strict=True))


def matches(path: Path_, patterns: tuple[str, ...]) -> bool:
    """Whether ``path`` matches one of ``patterns`` (``joints[*].axis``)."""
    return any(_match(path, p) for p in patterns)


def _under(path: Path_, patterns: tuple[str, ...]) -> bool:
    return any(matches(path[:n], patterns) for n in range(len(path) + 1))


def _is_tol(path: Path_) -> bool:
    return any(isinstance(k, str) and (k.endswith("_tol") or k == "tol") for k in path)


MODEL = Schema(
    kind="model",
    strings=(
        "name",
        "description",
        "units.length",
        "units.angle",
        "joints[*].name",
        "joints[*].type",
        "fixtures[*].name",
        "fixtures[*].at",
    ),
    optional=(
        "description",
        "configs",
        "fixtures",
        "joints[*].axis_tol",
        "joints[*].value_tol",
        "joints[*].value_offset",
        "joints[*].point_tol",
        "joints[*].pitch_tol",
        "joints[*].limits",
        "tool.point_tol",
        "thermal",
        "thermal.links.*.temperature",
        "tool.rotation",
        "parameters.*.tol",
    ),
    frozen=("parameters", "joints[*].name", "fixtures[*].name"),
    # tolerances are half-widths >= 0: only a negative one is wrong, and every length of
    # a fixture is a positive size; a joint stiffness is > 0
    positive=lambda p: matches(p, ("joints[*].stiffness", "joints[*].stiffness[*]")),
    nonzero=lambda p: matches(p, ("joints[*].axis",)),
)

AGENT_POSITIVE = (
    "thickness",
    "ambient",
    "max_temperature",
    "material.density",
    "material.specific_heat",
    "material.conductivity",
    "material.youngs_modulus",
    "material.thermal_expansion",
    "material.absorption",
    "material.air_conductivity",
    "sections[*].length",
    "sections[*].width",
    "sections[*].air_gap",
    "sections[*].h_scale",
    "sections[*].count",
    "actuators.initial_angle",
    "body.track",
    "body.leg_length",
    "body.shuttle_width",
    "laser.irradiance",
    "laser.period",
    "laser.frequency",
    "laser.duty",
)
AGENT = Schema(
    kind="agent",
    strings=(
        "name",
        "sections[*].name",
        "sections[*].group",
        "sections[*].side",
        "links[*][*]",
        "air_links[*].between[*]",
        "actuators.left",
        "actuators.right",
    ),
    optional=(
        "name",
        "max_temperature",
        "sections[*].count",
        "sections[*].h_scale",
        "sections[*].gold_fraction",
        "links",
        "air_links",
        "contacts.*.adhesion",
        "contacts.tilt_contracted",
    ),
    frozen=("sections[*].name", "links", "air_links", "actuators.left", "actuators.right"),
    positive=lambda p: matches(p, AGENT_POSITIVE),
    nonzero=lambda p: matches(p, AGENT_POSITIVE),
)


# ----------------------------------------------------------------------------- the tree
def nodes(tree: Any, path: Path_ = ()) -> Iterator[tuple[Path_, Any]]:
    """Every node below the root with its path, depth first."""
    if isinstance(tree, dict):
        items: Any = tree.items()
    elif isinstance(tree, list):
        items = enumerate(tree)
    else:
        return
    for k, v in items:
        yield (*path, k), v
        yield from nodes(v, (*path, k))


def _parent(tree: Any, path: Path_) -> Any:
    for k in path[:-1]:
        tree = tree[k]
    return tree


def _set(tree: Any, path: Path_, value: Any) -> Any:
    out = copy.deepcopy(tree)
    _parent(out, path)[path[-1]] = value
    return out


def _delete(tree: Any, path: Path_) -> Any:
    out = copy.deepcopy(tree)
    del _parent(out, path)[path[-1]]
    return out


def _rename(tree: Any, path: Path_, new: str) -> Any:
    out = copy.deepcopy(tree)
    parent = _parent(out, path)
    # keep the key order: rebuild the mapping
    items = [(new if k == path[-1] else k, v) for k, v in parent.items()]
    parent.clear()
    parent.update(items)
    return out


def dump(tree: Any) -> bytes:
    """The tree as YAML text (UTF-8)."""
    return yaml.safe_dump(tree, allow_unicode=True, sort_keys=False).encode("utf-8")


def _leaf(value: Any) -> bool:
    return not isinstance(value, dict | list)


def _numeric(schema: Schema, path: Path_, value: Any) -> bool:
    return _leaf(value) and not matches(path, schema.strings)


def _unit_of(value: Any) -> str:
    """The unit part of a quantity string (``"2.75 um"`` -> ``"um"``), else ``""``."""
    m = re.fullmatch(r"\s*[-+0-9.eE]+\s*(.*)", str(value))
    return m.group(1) if m else ""


# ----------------------------------------------------------------------------- operators
_WRONG_TYPES: tuple[Any, ...] = ({"zz": 1}, [1, 2, 3], True)
_HUGE = (float("inf"), float("-inf"), float("nan"), "1e999", "-1e999", "nan")
_EXPR_OVERFLOW = ("2**99999", "10**400")
_WRONG_UNITS = ("2 kg", "3 A", "4 mol")
_UNICODE = ("\u2603", "\u00e9", "\U0001f600", "\u202e")
_BINARY = (b"\x00", b"\xff", b"\xfe\xfe", b"\x80", b"\xc3\x28", b"\x07", b"\x1b")


def mutants(schema: Schema, text: bytes, rng: random.Random) -> Iterator[Mutant]:
    """An endless stream of mutants of one valid file, drawn with ``rng``."""
    tree = yaml.safe_load(text)
    every = [(p, v) for p, v in nodes(tree) if not _under(p, schema.frozen)]
    keys = [(p, v) for p, v in every if isinstance(p[-1], str)]
    numbers = [(p, v) for p, v in every if _numeric(schema, p, v)]
    strings = [(p, v) for p, v in every if _leaf(v) and matches(p, schema.strings)]
    lines = text.decode("utf-8").splitlines(keepends=True)
    blocks = [i for i, ln in enumerate(lines) if re.match(r"^\s*[A-Za-z_]\w*:\s*[^\s#]", ln)]
    ops: list[Callable[[], Mutant | None]] = []

    def delete_key() -> Mutant | None:
        p, _ = rng.choice(keys)
        valid = matches(p, schema.optional)
        return Mutant(dump(_delete(tree, p)), f"delete {_fmt(p)}", valid=valid)

    def wrong_type() -> Mutant | None:
        p, v = rng.choice(every)
        new = rng.choice(_WRONG_TYPES)
        if new is True and not _numeric(schema, p, v):
            new = {"zz": 1}
        if isinstance(new, list) and (
            isinstance(v, list) or (isinstance(p[-1], str) and p[-1].endswith("_tol"))
        ):
            new = {"zz": 1}  # a tolerance may be one number or one per component
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r} (was {_short(v)})")

    def unicode_key() -> Mutant | None:
        p, _ = rng.choice(keys)
        ch = rng.choice(_UNICODE)
        name = str(p[-1])
        cut = rng.randrange(len(name) + 1)
        new = name[:cut] + ch + name[cut:]
        return Mutant(dump(_rename(tree, p, new)), f"key {_fmt(p)} -> {new!r}")

    def unicode_value() -> Mutant | None:
        p, v = rng.choice(numbers)
        new = f"{v}{rng.choice(_UNICODE)}"
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r}")

    def binary() -> Mutant | None:
        at = rng.randrange(len(text) + 1)
        junk = rng.choice(_BINARY)
        return Mutant(text[:at] + junk + text[at:], f"bytes {junk!r} at offset {at}")

    def huge() -> Mutant | None:
        p, v = rng.choice(numbers)
        new: Any = rng.choice(_HUGE)
        unit = _unit_of(v)
        if isinstance(new, str) and unit:
            new = f"{new} {unit}"
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r}")

    def overflow_expression() -> Mutant | None:
        if schema.kind != "model":
            return None  # agent values are quantities, not expressions
        p, _ = rng.choice(numbers)
        new = rng.choice(_EXPR_OVERFLOW)
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r}")

    def tiny() -> Mutant | None:
        # a zero axis, a negative tolerance, a zero or negative positive quantity
        cands = [
            (p, v)
            for p, v in every
            if schema.nonzero(p) or (_numeric(schema, p, v) and (_is_tol(p) or schema.positive(p)))
        ]
        if not cands:
            return None
        p, v = rng.choice(cands)
        unit = _unit_of(v) if _leaf(v) else ""
        if isinstance(v, list):
            new: Any = ["1e-400"] * len(v)
        elif schema.nonzero(p) and rng.random() < 0.5:
            new = f"1e-400 {unit}".strip()
        else:
            new = f"-5e-324 {unit}".strip()
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r} (was {_short(v)})")

    def wrong_unit() -> Mutant | None:
        p, _ = rng.choice(numbers)
        new = rng.choice(_WRONG_UNITS)
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r}")

    def empty() -> Mutant | None:
        required = [(p, v) for p, v in keys if not matches(p, schema.optional)]
        p, v = rng.choice(required + numbers)
        if p == ("joints",):
            return None  # [] is a model of fixtures alone
        new = rng.choice((None, "", [], {}))
        if new == [] and isinstance(v, list) and p[-1] == "links":
            return None
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r} (was {_short(v)})")

    def duplicate_key() -> Mutant | None:
        if not blocks:
            return None
        i = rng.choice(blocks)
        out = "".join([*lines[: i + 1], lines[i], *lines[i + 1 :]]).encode("utf-8")
        return Mutant(out, f"line {i + 1} given twice ({lines[i].strip()!r})")

    def bad_string() -> Mutant | None:
        if not strings:
            return None
        p, v = rng.choice(strings)
        if p[-1] in ("name", "description"):
            return None  # any text is a name
        new = f"{v}{rng.choice(_UNICODE)}"
        return Mutant(dump(_set(tree, p, new)), f"{_fmt(p)} = {new!r}")

    ops = [
        delete_key,
        wrong_type,
        unicode_key,
        unicode_value,
        binary,
        huge,
        overflow_expression,
        tiny,
        wrong_unit,
        empty,
        duplicate_key,
        bad_string,
    ]
    while True:
        m = rng.choice(ops)()
        if m is not None:
            yield m


def _fmt(path: Path_) -> str:
    out = ""
    for k in path:
        out += f"[{k}]" if isinstance(k, int) else (f".{k}" if out else str(k))
    return out


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
