"""Shared helpers of the README figure generators (paths, the thesis reference values,
timing, formatting)."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS))
import readme_blocks as rb  # noqa: E402

ROOT = DOCS.parent
EXAMPLES = ROOT / "examples"
THESIS = ROOT / "tests" / "data" / "thesis_cases.yaml"

__all__ = ["EXAMPLES", "ROOT", "THESIS", "_best", "_quiet", "_sci", "_thesis", "rb"]


def _thesis() -> dict[str, Any]:
    import yaml

    with THESIS.open(encoding="utf-8") as fh:
        data: dict[str, Any] = yaml.safe_load(fh)
    return data


def _best(work: Callable[[], Any], repeat: int = 3) -> tuple[Any, float]:
    """The result of ``work`` and its best wall time of ``repeat`` runs."""
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = work()
        best = min(best, time.perf_counter() - t)
    return out, best


def _sci(x: float, digits: int = 2) -> str:
    """``7.2e-5`` (not ``7.2e-05``) with ``digits`` significant digits."""
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _quiet(work: Callable[[], Any]) -> Any:
    """``work()`` with premo's temperature warnings silenced (a figure asks beyond them)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return work()
