"""``premo report`` opened in a real headless Chromium: no console errors, no network, every
plot drawn, and the numbers on the page equal the ``--json`` output.

The screenshot of the page is saved as ``report.png`` in the test's folder under pytest's
base temporary directory (``--basetemp`` chooses it), next to ``report.html``.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from browser import chromium

from premo.cli.main import main

CONFIGS = ["0,0,0", "2.5,-1,30"]


def _run(argv: list[str]) -> dict[str, Any]:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    data: dict[str, Any] = json.loads(out.getvalue())
    return data


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    folder = tmp_path_factory.mktemp("report")
    page = folder / "report.html"
    argv = ["report", "-o", str(page), "--mc", "500", "--resolution", "100 um", "--json"]
    for c in CONFIGS:
        argv += ["--config", c]
    return page, _run(argv)


@pytest.fixture(scope="module")
def browser(report: tuple[Path, dict[str, Any]]) -> Iterator[Any]:
    for driver in chromium():
        driver.get(report[0].as_uri())
        # plotly draws on load; wait until every figure has its SVG
        driver.set_script_timeout(30)
        driver.execute_async_script(
            "const done = arguments[0];"
            "const ready = () => [...document.querySelectorAll('[data-plot]')].every("
            "  d => d.querySelector('svg.main-svg'));"
            "const poll = () => ready() ? done(true) : setTimeout(poll, 50); poll();"
        )
        yield driver


def test_no_console_errors_and_no_network(browser: Any, report: tuple[Path, dict]) -> None:
    logs = browser.get_log("browser")
    assert [e for e in logs if e["level"] in ("SEVERE", "WARNING")] == []
    fetched = browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)"
    )
    assert [u for u in fetched if not u.startswith(("file:", "data:", "blob:"))] == []
    shot = report[0].with_suffix(".png")
    assert browser.save_screenshot(str(shot))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_plot_is_drawn(browser: Any, report: tuple[Path, dict]) -> None:
    plots = browser.execute_script(
        "return [...document.querySelectorAll('[data-plot]')].map(d => {"
        "  const svg = d.querySelector('svg.main-svg'); const r = svg.getBoundingClientRect();"
        "  const drawn = [...d.querySelectorAll('.scatterlayer path, .barlayer path')]"
        "    .filter(p => (p.getAttribute('d') || '').length > 2).length;"
        "  return [d.dataset.plot, r.width, r.height, drawn, d.querySelector('.js-plotly-plot')"
        "    .data.length]; })"
    )
    n = len(report[1]["analysis"]["results"])
    names = [p[0] for p in plots]
    assert names == [f"position-{i + 1}" for i in range(n)] + ["orientation", "sensitivity"]
    for name, width, height, drawn, traces in plots:
        assert width > 300 and height > 200, name
        assert traces > 0 and drawn >= traces, (name, drawn, traces)


def _lookup(data: Any, key: str) -> Any:
    for part in key.split("/"):
        data = data[int(part)] if isinstance(data, list) else data[part]
    return data


def test_numbers_equal_the_json(browser: Any, report: tuple[Path, dict]) -> None:
    data = report[1]
    cells = browser.execute_script(
        "return [...document.querySelectorAll('[data-key]')]"
        ".map(e => [e.dataset.key, e.dataset.value, e.textContent])"
    )
    keys = {c[0] for c in cells}
    for i in range(len(data["analysis"]["results"])):
        for k in range(3):
            for side in ("lo", "hi"):
                assert f"analysis/results/{i}/bounds/position/{side}/{k}" in keys
                assert f"analysis/results/{i}/monte_carlo/hull/{side}/{k}" in keys
                assert f"analysis/results/{i}/bounds/orientation_error/{side}/{k}" in keys
    assert any(k.startswith("resolution/results/1/tolerance/") for k in keys)
    assert any(k.startswith("sensitivity/sources/0/") for k in keys)
    for key, value, text in cells:
        expected = _lookup(data, key)
        if expected is None:
            assert (value, text) == ("null", "-"), key
            continue
        assert float(value) == expected, key
        # six significant digits on the page
        assert math.isclose(float(text), expected, rel_tol=5e-6, abs_tol=1e-300), key


def test_page_bounds_are_premo_analyze_bounds_and_hold(
    browser: Any, report: tuple[Path, dict]
) -> None:
    """The page's bounds are what ``premo analyze`` computes, and contain the samples."""
    argv = ["analyze", "--json"]
    for c in CONFIGS:
        argv += ["--config", c]
    analyzed = _run(argv)["results"]

    def cell(key: str) -> float:
        return float(
            browser.find_element("css selector", f'[data-key="{key}"]').get_attribute("data-value")
        )

    for i, entry in enumerate(analyzed):
        for k in range(3):
            key = f"analysis/results/{i}"
            lo, hi = (cell(f"{key}/bounds/position/{s}/{k}") for s in ("lo", "hi"))
            assert (lo, hi) == (
                entry["bounds"]["position"]["lo"][k],
                entry["bounds"]["position"]["hi"][k],
            )
            assert lo <= cell(f"{key}/monte_carlo/hull/lo/{k}")
            assert cell(f"{key}/monte_carlo/hull/hi/{k}") <= hi
            olo, ohi = (cell(f"{key}/bounds/orientation_error/{s}/{k}") for s in ("lo", "hi"))
            assert olo <= cell(f"{key}/monte_carlo/orientation_hull/lo/{k}")
            assert cell(f"{key}/monte_carlo/orientation_hull/hi/{k}") <= ohi
        assert cell(f"analysis/results/{i}/monte_carlo/outside") == 0
