"""README.md and the documentation pages quote only numbers that ``docs/readme_figures.py``
regenerates: the check fails when a copy of a block and the computation disagree (measured
times aside)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"


def _load(name: str):  # type: ignore[no-untyped-def]
    sys.path.insert(0, str(DOCS))
    spec = importlib.util.spec_from_file_location(name, DOCS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


figures = _load("readme_figures")
blocks = _load("readme_blocks")
figures.REPEAT["value"] = 1  # a check ignores the times: time each paving once


def test_every_generated_block_is_in_the_readme_or_the_docs() -> None:
    assert set(figures.CHECKED) <= set(blocks.every_block())


@pytest.mark.parametrize("name", figures.CHECKED)
def test_readme_block_agrees_with_its_computation(name: str) -> None:
    generated = figures.GENERATORS[name](False)
    for path, current in blocks.every_block()[name]:
        assert blocks.matches(current, generated), f"{path.name}: " + blocks.diff(
            current, generated, name
        )


def test_check_tells_results_from_times() -> None:
    generated = "| a | b |\n| 1 | " + blocks.timing("0.25") + " |\n" + blocks.wrap("x " * 60)
    assert blocks.matches("| a | b |\n| 1 | 9.75 |\n" + "x " * 60, generated)
    assert not blocks.matches("| a | b |\n| 2 | 0.25 |\n" + "x " * 60, generated)
    text = "<!-- figures:t -->\nold\n<!-- /figures:t -->\n"
    assert blocks.replace(text, "t", generated) == (
        "<!-- figures:t -->\n" + blocks.render(generated) + "<!-- /figures:t -->\n"
    )
