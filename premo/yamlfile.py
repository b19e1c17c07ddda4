"""One strict reader for premo's YAML files (models, agents and any later kind).

Every file kind reads the same way, so every error reads the same way:

- the file itself: ``FILE: (file): expected an existing model file (not found)``, also for a
  directory, a file that is not UTF-8 text or one with binary (NUL) bytes;
- its YAML: ``FILE: line L, column C: expected well-formed YAML (...)``, with the line and
  column of the problem, PyYAML's reason on the same line;
- a key given twice in one mapping (PyYAML silently keeps the last):
  ``FILE: line L, column C: expected well-formed YAML (duplicate key 'sections[2].h_scale',
  first given at line K)``;
- a key the file kind does not know (:func:`check_keys`), with the closest known key:
  ``FILE: sections[2].h_scal: unknown key 'h_scal' (did you mean 'h_scale'?)``.

The module sits beside :mod:`premo.errors` and imports nothing else of premo, so that every
layer (kinematics, microagent) may use it.
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from premo.errors import ModelError
from premo.interval.exact import DecimalFloat

__all__ = ["MAX_DEPTH", "check_keys", "parse_yaml", "read_text", "read_yaml", "unknown_key"]

#: deepest nesting of mappings and lists accepted; premo's formats need a handful of levels,
#: and far deeper documents would exhaust the recursion of the parser and of later copies
MAX_DEPTH = 64

_MERGE_TAG = "tag:yaml.org,2002:merge"


class _DuplicateKey(yaml.MarkedYAMLError):
    """A key repeated in one mapping; ``problem`` names it with its path."""


class _TooDeep(yaml.MarkedYAMLError):
    """Nesting beyond :data:`MAX_DEPTH`."""


class _StrictLoader(yaml.SafeLoader):
    """The YAML safe loader, refusing duplicate keys and reporting where they are.

    After composing the document it records the field path of every node (``joints[1]``,
    ``sections[2].air_gap``), so that a duplicate key can be named by its full path.
    Constructor failures that PyYAML lets escape unmarked (``!!float abc``, a date with
    month 13) are re-raised with the position of their node.
    """

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._paths: dict[int, str] = {}

    def compose_document(self) -> yaml.Node | None:
        node = super().compose_document()
        if node is not None:
            self._index(node)
        return node

    def _index(self, root: yaml.Node) -> None:
        # iterative: a document deep enough to matter must not exhaust the Python stack here
        stack: list[tuple[yaml.Node, str, int]] = [(root, "", 0)]
        while stack:
            node, path, depth = stack.pop()
            if id(node) in self._paths:
                continue  # an alias: keep the path of its anchor
            if depth > MAX_DEPTH:
                raise _TooDeep(
                    None, None, f"nested deeper than {MAX_DEPTH} levels", node.start_mark
                )
            self._paths[id(node)] = path
            if isinstance(node, yaml.MappingNode):
                for key_node, value_node in node.value:
                    label = key_node.value if isinstance(key_node, yaml.ScalarNode) else "?"
                    stack.append((value_node, f"{path}.{label}" if path else str(label), depth + 1))
            elif isinstance(node, yaml.SequenceNode):
                for i, item in enumerate(node.value):
                    stack.append((item, f"{path}[{i}]", depth + 1))

    def construct_object(self, node: yaml.Node, deep: bool = False) -> Any:
        try:
            return super().construct_object(node, deep=deep)
        except (ValueError, TypeError, OverflowError) as exc:
            text = repr(node.value) if isinstance(node, yaml.ScalarNode) else "this node"
            kind = node.tag.rsplit(":", 1)[-1]
            raise yaml.constructor.ConstructorError(
                None, None, f"{text} is not a valid {kind} ({exc})", node.start_mark
            ) from None

    def construct_yaml_float(self, node: yaml.Node) -> Any:
        """A float that keeps its decimal text (``0.4318`` is 4318/10000 to premo, not the
        binary float PyYAML would make of it); ``.inf``, ``.nan`` and sexagesimal floats
        stay plain floats."""
        value = super().construct_yaml_float(node)  # type: ignore[arg-type]
        text = str(node.value).strip()
        if math.isfinite(value) and ":" not in text:
            try:
                return DecimalFloat(text)
            except ValueError:
                return value
        return value

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        first: dict[Any, yaml.Node] = {}
        for key_node, _ in node.value:
            if key_node.tag == _MERGE_TAG:
                continue  # '<<: *base' keys may be overridden by the mapping's own keys
            key = self.construct_object(key_node, deep=deep)
            try:
                earlier = first.get(key)
            except TypeError:  # an unhashable key: PyYAML refuses it below
                continue
            if earlier is not None:
                where = self._paths.get(id(node), "")
                name = f"{where}.{key}" if where else str(key)
                raise _DuplicateKey(
                    None,
                    None,
                    f"duplicate key {name!r}, first given at line {earlier.start_mark.line + 1}",
                    key_node.start_mark,
                )
            first[key] = key_node
        return super().construct_mapping(node, deep=deep)


_StrictLoader.add_constructor("tag:yaml.org,2002:float", _StrictLoader.construct_yaml_float)


def read_text(path: str | os.PathLike[str], source: str, what: str) -> str:
    """The UTF-8 text of a file; any failure is one :class:`ModelError` line.

    Parameters
    ----------
    path : str or path-like
        The file.
    source : str
        How errors name the file (usually the path as the user gave it).
    what : str
        The kind of file in words, e.g. ``"model file"``.

    Raises
    ------
    premo.errors.ModelError
        ``SOURCE: (file): expected ...`` for a missing file, a directory, a file that is not
        UTF-8 text or that holds NUL bytes, or any other failure to read it.
    """
    a = "an" if what[:1] in "aeiou" else "a"
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise ModelError(source, "(file)", f"expected an existing {what} (not found)") from None
    except IsADirectoryError:
        raise ModelError(source, "(file)", f"expected {a} {what}, not a directory") from None
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ModelError(source, "(file)", f"expected a readable {what} ({reason})") from None
    nul = data.find(b"\0")
    if nul >= 0:
        raise ModelError(
            source,
            "(file)",
            f"expected {a} {what} in UTF-8 text, not binary data (a NUL byte at offset {nul})",
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ModelError(
            source,
            "(file)",
            f"expected {a} {what} in UTF-8 text (the byte 0x{data[exc.start]:02x} at offset "
            f"{exc.start} is not UTF-8)",
        ) from None


def _position(text: str, index: int) -> str:
    line = text.count("\n", 0, index) + 1
    column = index - (text.rfind("\n", 0, index) + 1) + 1
    return f"line {line}, column {column}"


def parse_yaml(text: str, source: str) -> Any:
    """Parse YAML text strictly (safe loader, no duplicate keys, bounded nesting).

    Raises
    ------
    premo.errors.ModelError
        ``SOURCE: line L, column C: expected well-formed YAML (reason)``; the position is
        ``(file)`` only where PyYAML gives none.
    """
    try:
        return yaml.load(text, Loader=_StrictLoader)  # a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "(file)"
        problem = " ".join((exc.problem or exc.context or "syntax error").split())
        raise ModelError(source, where, f"expected well-formed YAML ({problem})") from None
    except yaml.reader.ReaderError as exc:
        # characters YAML forbids (control characters): PyYAML gives an offset, not a line
        raise ModelError(
            source,
            _position(text, exc.position),
            f"expected well-formed YAML (character #x{exc.character:04x} is not allowed)",
        ) from None
    except yaml.YAMLError as exc:
        reason = " ".join(str(exc).split())
        raise ModelError(source, "(file)", f"expected well-formed YAML ({reason})") from None
    except RecursionError:
        raise ModelError(
            source, "(file)", f"expected well-formed YAML (nested deeper than {MAX_DEPTH} levels)"
        ) from None


def read_yaml(path: str | os.PathLike[str], what: str, source: str | None = None) -> Any:
    """Read and parse a YAML file: :func:`read_text` then :func:`parse_yaml`.

    Parameters
    ----------
    path : str or path-like
        The file.
    what : str
        The kind of file in words, e.g. ``"agent file"``.
    source : str, optional
        How errors name the file (default: `path` as given).
    """
    name = os.fspath(path) if source is None else source
    return parse_yaml(read_text(path, name, what), name)


def unknown_key(key: str, allowed: Iterable[str]) -> str:
    """The message for an unknown key, suggesting the closest allowed one.

    ``unknown_key("h_scal", ["h_scale", ...])`` is
    ``"unknown key 'h_scal' (did you mean 'h_scale'?)"``, and a key cut short is completed
    (``'gold'``: ``'gold_fraction'``); without a close match the allowed keys are listed.
    """
    choices = list(allowed)
    # compare case-insensitively ('Name' is 'name' mistyped) but suggest the real spelling
    lowered = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(key.lower(), list(lowered), n=1, cutoff=0.6)
    if not close and len(key) >= 3:
        # a key cut short ('gold' for 'gold_fraction') is too short for difflib's ratio
        close = [c for c in lowered if c.startswith(key.lower())]
    if close:
        names = " or ".join(repr(lowered[c]) for c in close)
        return f"unknown key {key!r} (did you mean {names}?)"
    if not choices:
        return f"unknown key {key!r} (this mapping takes no keys)"
    return f"unknown key {key!r} (known keys: {', '.join(choices)})"


def check_keys(obj: Mapping[Any, Any], allowed: Iterable[str], source: str, path: str) -> None:
    """Refuse keys of `obj` that are not strings or not in `allowed`.

    Parameters
    ----------
    obj : mapping
        A mapping read from the file.
    allowed : iterable of str
        Its valid keys.
    source : str
        The file, as errors name it.
    path : str
        The field path of `obj` (``""`` for the top level).

    Raises
    ------
    premo.errors.ModelError
        ``SOURCE: PATH.KEY: unknown key 'KEY' (did you mean 'CLOSEST'?)``.
    """
    choices = tuple(allowed)
    prefix = f"{path}." if path else ""
    for key in obj:
        if not isinstance(key, str):
            raise ModelError(source, path or "(top level)", f"string keys (got key {key!r})")
        if key not in choices:
            raise ModelError(source, f"{prefix}{key}", unknown_key(key, choices))
