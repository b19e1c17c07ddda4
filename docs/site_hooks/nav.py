"""MkDocs hook: every page of docs/ is in the navigation.

Pages that ``mkdocs.yml`` does not list (a guide another change just added) are appended:
``guide-*.md`` to the user guide, ``*-format.md`` to the reference, anything else to the
reference too, in name order. Without this a page would be built but reachable from nowhere.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

SECTIONS = {"guide-": "User guide", "": "Reference"}
#: where the pages other changes add belong, and their titles, once they exist
PLACES = {
    "task-format.md": ("User guide", "Tasks (file format)"),
    "guide-calibration.md": ("User guide", "Calibration"),
    "guide-agent-control.md": ("User guide", "Micro-agents: control and courses"),
    "guide-agent-readings.md": ("User guide", "Micro-agents: readings and robustness"),
}


def _listed(nav: Any) -> set[str]:
    found: set[str] = set()
    for item in nav if isinstance(nav, list) else [nav]:
        if isinstance(item, str):
            found.add(item)
        elif isinstance(item, dict):
            for value in item.values():
                found |= _listed(value)
    return found


def _title(path: str) -> str:
    stem = Path(path).stem.removeprefix("guide-").replace("-", " ").replace("_", " ")
    return stem[:1].upper() + stem[1:]


def on_config(config: Any, **_: Any) -> Any:
    """Append the pages of ``docs_dir`` that ``nav`` leaves out to their sections."""
    nav = config["nav"]
    listed = _listed(nav)
    docs = Path(config["docs_dir"])
    pages = sorted(p.relative_to(docs).as_posix() for p in docs.glob("*.md"))
    for page in (p for p in pages if p not in listed):
        default = next(s for prefix, s in SECTIONS.items() if page.startswith(prefix))
        section, title = PLACES.get(page, (default, _title(page)))
        for item in nav:
            if isinstance(item, dict) and section in item:
                item[section].append({title: page})
    return config
