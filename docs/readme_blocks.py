"""Generated blocks of README.md and of the documentation pages: find, render, rewrite and
check them.

A block sits between ``<!-- figures:NAME -->`` and ``<!-- /figures:NAME -->`` lines, in
README.md or in a page ``docs/*.md`` (:data:`FILES`; a block may appear in more than one).
Its text comes from a script (``docs/readme_figures.py`` or a benchmark run with
``--readme``); the script's output replaces every copy of the block when written and must
equal each when checked.

Measured times differ from run to run. A generator marks them with :func:`timing`; such a
value is written as it is, but a check accepts any value in its place, so a block that holds
both results and times is checked on its results alone.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def files() -> list[Path]:
    """The files that may hold generated blocks: README.md and the documentation pages."""
    return [README, *sorted((ROOT / "docs").glob("*.md"))]


_OPEN, _CLOSE = "\x00", "\x01"
#: a block: its markers each on a line of their own
_BLOCK = re.compile(
    r"^(?P<head><!-- figures:(?P<name>[\w.-]+) -->\n)(?P<body>.*?)"
    r"^(?P<tail><!-- /figures:(?P=name) -->)$",
    re.S | re.M,
)


def timing(text: object) -> str:
    """Mark ``text`` (a measured time, or a ratio of times) as free to change between runs."""
    return f"{_OPEN}{text}{_CLOSE}"


def render(generated: str) -> str:
    """The block text as written to the README (timing marks removed)."""
    return generated.replace(_OPEN, "").replace(_CLOSE, "")


def _literal(text: str) -> str:
    """``text`` as a regex in which every run of white space matches any other run (prose
    is wrapped anew when a measured time changes length)."""
    return r"\s+".join(re.escape(w) for w in re.split(r"\s+", text))


def _pattern(generated: str) -> re.Pattern[str]:
    parts = re.split(f"{_OPEN}.*?{_CLOSE}", generated.strip(), flags=re.S)
    return re.compile(r"[^|\n]+?".join(_literal(p) for p in parts), re.S)


def wrap(paragraph: str, width: int = 92, indent: str = "") -> str:
    """A prose paragraph wrapped like the rest of the README, continued lines indented by
    ``indent`` (for list items); ends with a newline."""
    import textwrap

    text = textwrap.fill(
        paragraph,
        width,
        subsequent_indent=indent,
        break_long_words=False,
        break_on_hyphens=False,
    )
    return text + "\n"


def table(header: Sequence[str], align: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A markdown table; ``align`` holds ``"l"`` or ``"r"`` per column."""
    rule = ["---:" if a == "r" else "---" for a in align]
    lines = [header, rule, *[[str(c) for c in r] for r in rows]]
    return "\n".join("| " + " | ".join(line) + " |" for line in lines) + "\n"


def blocks(text: str) -> dict[str, str]:
    """The bodies of the generated blocks of ``text`` by name."""
    return {m["name"]: m["body"] for m in _BLOCK.finditer(text)}


def every_block() -> dict[str, list[tuple[Path, str]]]:
    """Each block's copies across :func:`files`: name to (file, body) pairs."""
    found: dict[str, list[tuple[Path, str]]] = {}
    for path in files():
        for name, body in blocks(path.read_text(encoding="utf-8")).items():
            found.setdefault(name, []).append((path, body))
    return found


def replace(text: str, name: str, generated: str) -> str:
    """``text`` with the body of block ``name`` replaced by ``generated`` (rendered)."""
    body = render(generated)
    if not body.endswith("\n"):
        body += "\n"
    found = False

    def swap(m: re.Match[str]) -> str:
        nonlocal found
        if m["name"] != name:
            return m.group(0)
        found = True
        return m["head"] + body + m["tail"]

    out = _BLOCK.sub(swap, text)
    if not found:
        raise KeyError(f"README has no block <!-- figures:{name} -->")
    return out


def matches(readme_body: str, generated: str) -> bool:
    """Whether a README block equals the generated text, measured times and line breaks
    within prose aside."""
    return _pattern(generated).fullmatch(readme_body.strip()) is not None


def diff(readme_body: str, generated: str, name: str) -> str:
    """A unified diff from the README's block to the generated one."""
    return "".join(
        difflib.unified_diff(
            readme_body.splitlines(keepends=True),
            render(generated).splitlines(keepends=True),
            f"README.md ({name})",
            f"generated ({name})",
        )
    )


def write(updates: dict[str, str], path: Path | None = None) -> None:
    """Rewrite the named blocks in the file at ``path``, or (by default) every copy of them
    in :func:`files`; a block found nowhere is a KeyError."""
    targets = [path] if path is not None else files()
    left = set(updates)
    for target in targets:
        text = target.read_text(encoding="utf-8")
        # a file named explicitly must hold every block (replace() names a missing one)
        held = (
            updates if path is not None else {n: g for n, g in updates.items() if n in blocks(text)}
        )
        for name, generated in held.items():
            text = replace(text, name, generated)
        if held:
            target.write_text(text, encoding="utf-8")
        left -= set(held)
    if left:
        raise KeyError(f"no file holds the blocks {', '.join(sorted(left))}")
