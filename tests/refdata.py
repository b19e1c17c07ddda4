"""Where the tests find their data (``tests/data``), and the thesis reference values.

A missing file raises instead of skipping: a suite that quietly drops its conformance and
reference checks when run from a bare clone looks green while testing less. ``tests/`` is on
``sys.path`` through the ``pythonpath`` setting of pytest in ``pyproject.toml``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

DATA_DIR = Path(__file__).resolve().parent / "data"
#: the ITF1788 test files (Apache-2.0, with their LICENSE/NOTICE/AUTHORS)
ITF1788_DIR = DATA_DIR / "itf1788"
#: the inputs and reported results of the thesis cases
THESIS_CASES = DATA_DIR / "thesis_cases.yaml"


def require(path: Path) -> Path:
    """Return ``path``, or raise ``FileNotFoundError`` saying which test data is missing.

    Parameters
    ----------
    path : Path
        A file or folder under :data:`DATA_DIR`.

    Returns
    -------
    Path
        The same path, which exists.
    """
    if not path.exists():
        raise FileNotFoundError(
            f"test data missing: {path} (the tests need the files of tests/data, "
            "see tests/data/README.md)"
        )
    return path


def thesis_cases(section: str | None = None) -> dict[str, Any]:
    """The thesis reference values, whole or one top-level section, freshly read.

    Parameters
    ----------
    section : str, optional
        ``"forward"``, ``"inverse"``, ``"microagent"`` ...; all of them when omitted.

    Returns
    -------
    dict
        A new dictionary on each call, so a test may change it freely.
    """
    with require(THESIS_CASES).open(encoding="utf-8") as fh:
        data: dict[str, Any] = yaml.safe_load(fh)
    return data if section is None else dict(data[section])
