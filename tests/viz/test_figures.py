"""Figures an engineer can read: every box inside its axes, bounded size, units on the axes.

The viz functions return their matplotlib ``Figure``; the tests inspect its axes: each
rectangle (bound box, paving box) and each scatter point lies within the axes limits, no
axis range is empty, and the figure is at most 2000 pixels either way.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.collections import PatchCollection, PathCollection
from matplotlib.figure import Figure
from matplotlib.image import AxesImage
from matplotlib.patches import Rectangle

import premo
from premo.analysis.montecarlo import check_bounds
from premo.analysis.sensitivity import sensitivity
from premo.viz.figure import MAX_PIXELS

matplotlib.use("Agg")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _inside(x: np.ndarray, lim: tuple[float, float]) -> bool:
    lo, hi = min(lim), max(lim)
    tol = 1e-9 * max(hi - lo, 1e-300)
    return bool(np.all(x >= lo - tol) and np.all(x <= hi + tol))


def assert_readable(fig: Figure) -> int:
    """Every rectangle, patch collection, image and scatter point of every visible axes
    lies within its limits; ranges are not empty; the figure is at most MAX_PIXELS wide and
    tall. Returns the number of rectangles checked."""
    width, height = fig.get_size_inches() * fig.dpi
    assert width <= MAX_PIXELS and height <= MAX_PIXELS
    checked = 0
    for ax in fig.get_axes():
        if not ax.get_visible() or ax.get_label() == "<colorbar>":
            continue
        xlim, ylim = ax.get_xlim(), ax.get_ylim()
        assert xlim[1] != xlim[0] and ylim[1] != ylim[0]
        for patch in ax.patches:
            if isinstance(patch, Rectangle):
                bb = patch.get_bbox()
                assert _inside(np.array([bb.x0, bb.x1]), xlim), (ax.get_title(), bb, xlim)
                assert _inside(np.array([bb.y0, bb.y1]), ylim), (ax.get_title(), bb, ylim)
                checked += 1
        for coll in ax.collections:
            if isinstance(coll, PatchCollection):
                for path in coll.get_paths():
                    ext = path.get_extents()
                    assert _inside(np.array([ext.x0, ext.x1]), xlim)
                    assert _inside(np.array([ext.y0, ext.y1]), ylim)
                    checked += 1
            elif isinstance(coll, PathCollection) and len(coll.get_offsets()):
                xy = np.asarray(coll.get_offsets())
                assert _inside(xy[:, 0], xlim) and _inside(xy[:, 1], ylim)
        for image in ax.images:
            assert isinstance(image, AxesImage)
            x0, x1, y0, y1 = image.get_extent()
            assert _inside(np.array([x0, x1]), xlim) and _inside(np.array([y0, y1]), ylim)
    return checked


def _analysis(name: str, samples: int = 300) -> tuple[premo.Chain, Figure]:
    from premo.viz.forward import plot_analysis

    chain = premo.load_model(EXAMPLES / name)
    b = chain.bounds(method="auto")
    mc = check_bounds(chain, b, samples)
    sens = sensitivity(chain, b.configs, k=2)
    fig = plot_analysis(b, mc.points, sens, units=chain.model.units, title=chain.model.name)
    return chain, fig


def _error_panels(fig: Figure) -> list[matplotlib.axes.Axes]:
    return [ax for ax in fig.get_axes() if ax.get_visible() and ax.get_ylabel().startswith("Δ")]


def _rect(ax: matplotlib.axes.Axes) -> Rectangle:
    (rect,) = [p for p in ax.patches if isinstance(p, Rectangle)]
    return rect


def _config_panels(fig: Figure, k: int) -> list[matplotlib.axes.Axes]:
    """The XY and XZ panels of configuration k (0-based): a column of the grid."""
    panels = _error_panels(fig)
    xy = [ax for ax in panels if ax.get_title() == f"config {k + 1}"]
    assert len(xy) == 1
    below = [
        ax
        for ax in panels
        if ax.get_ylabel().startswith("Δz")
        and ax.get_position().x0 == pytest.approx(xy[0].get_position().x0)
        and ax.get_position().y0 < xy[0].get_position().y0
    ]
    xz = max(below, key=lambda ax: ax.get_position().y0)
    return [xy[0], xz]


def test_puma_error_boxes_per_configuration_in_micrometres() -> None:
    chain, fig = _analysis("puma560.yaml")
    n = chain.model.configs.shape[0]
    panels = _error_panels(fig)
    # one XY and one XZ projection per configuration, in um (the model is in mm)
    assert len(panels) == 2 * n == 54
    assert all("[µm]" in ax.get_ylabel() for ax in panels)
    assert assert_readable(fig) >= 2 * n + n  # error boxes and the overview's boxes
    # the box fills a sensible share of its panel: visible, not a speck
    b = chain.bounds(method="auto")
    for k in range(n):
        pair = _config_panels(fig, k)
        sides = [_rect(ax).get_width() for ax in pair] + [_rect(ax).get_height() for ax in pair]
        assert max(sides) >= 0.8 * pair[0].get_xlim()[1]
    widths = (b.position.hi - b.position.lo)[:, 0] * 1e3  # um
    first = next(ax for ax in panels if ax.get_title() == "config 1")
    assert _rect(first).get_width() == pytest.approx(widths[0], rel=1e-9)


def test_flat_axis_draws_as_a_line_with_nonempty_limits() -> None:
    # the fixture stack-up is planar: the z error is exactly zero
    _, fig = _analysis("fixture_stackup.yaml")
    xz = [ax for ax in _error_panels(fig) if ax.get_ylabel().startswith("Δz")]
    assert len(xz) == 1
    for ax in xz:
        (rect,) = [p for p in ax.patches if isinstance(p, Rectangle)]
        assert rect.get_height() == 0.0 and rect.get_width() > 0.0
        lo, hi = ax.get_ylim()
        assert hi > lo and lo < 0.0 < hi
    assert_readable(fig)


def test_model_without_tolerances_still_draws() -> None:
    from premo.viz.forward import plot_analysis

    chain = premo.load_model(EXAMPLES / "ppr_stage.yaml")
    b = chain.bounds(method="natural")
    fig = plot_analysis(b, None, None, units=chain.model.units)
    assert len(_error_panels(fig)) == 2
    assert_readable(fig)


def test_resolution_heat_map_fits_and_names_counts() -> None:
    from premo.design.resolution import synthesize_resolution
    from premo.viz.design import plot_resolution

    chain = premo.load_model(EXAMPLES / "puma560.yaml")
    result = synthesize_resolution(chain, 0.1, None, joints=["theta1", "theta2", "theta3"])
    fig = plot_resolution(result, units=chain.model.units, title=chain.model.name)
    width, height = fig.get_size_inches() * fig.dpi
    assert width <= 2000 and height <= 2000  # the bar chart was 6480 px wide
    assert_readable(fig)
    heat = fig.get_axes()[0]
    assert len(heat.images) == 1 and heat.images[0].get_array().shape == (27, 3)
    texts = [t.get_text() for t in heat.texts]
    counts = result.counts_per_revolution()
    assert len(texts) == 27 * 3
    assert all(f"{int(c)} c/rev" in t for c, t in zip(counts.ravel(), texts, strict=True))
    assert "[µrad]" in heat.get_xticklabels()[0].get_text()


def _two_link_paving(unknowns: dict[str, tuple[float, float]], config: list[float] | None):
    from premo.design.inverse import setup_inverse, solve_inverse

    chain = premo.load_model(EXAMPLES / "two_link_sivia.yaml")
    target = {"x": (1.39, 1.41), "y": (1.19, 1.21)}
    eps = [np.pi / 1800] * len(unknowns)
    paving = solve_inverse(chain, unknowns, target, eps, config=config)
    setup = setup_inverse(chain, unknowns, target, config)
    points = setup.sample(20_000, np.random.default_rng(1))
    return paving, setup, points


def test_paving_zooms_to_the_solution_set_with_units() -> None:
    from premo.viz.design import plot_paving

    unknowns = {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)}
    paving, setup, points = _two_link_paving(unknowns, None)
    fig = plot_paving(paving, list(unknowns), points=points, units=setup.units)
    # every box drawn once, in the panel of its piece, and the largest inner box
    assert assert_readable(fig) == paving.n_inner + paving.n_boundary + 1
    axes = fig.get_axes()
    # elbow up and elbow down: two separate pieces, one zoomed panel each
    assert len(axes) == 2
    search = (np.pi / 2) * np.pi
    for ax in axes:
        assert ax.get_xlabel() == "theta1 [rad]" and ax.get_ylabel() == "theta2 [rad]"
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        assert (x1 - x0) * (y1 - y0) < 0.01 * search


def test_paving_of_one_unknown_is_intervals_on_a_line() -> None:
    from premo.viz.design import plot_paving

    paving, setup, points = _two_link_paving({"theta1": (0.0, np.pi / 2)}, [0.0, 0.7])
    fig = plot_paving(paving, ["theta1"], points=points, units=setup.units)
    (ax,) = fig.get_axes()
    assert ax.get_xlabel() == "theta1 [rad]"
    assert ax.get_ylabel() != "theta1"
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert labels[:2] == ["inner", "boundary"]
    rects = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_fill()]
    assert len(rects) == paving.n_inner + paving.n_boundary
    # each interval keeps its own row: inner at 2, boundary at 1
    assert {round(r.get_y() + r.get_height() / 2, 6) for r in rects} <= {1.0, 2.0}
    assert_readable(fig)


def test_sweep_marks_the_peak_and_states_the_drive() -> None:
    from premo.microagent.agent import Agent, sweep
    from premo.microagent.agentfile import load_agent
    from premo.viz.agent import plot_sweep

    agent = Agent(load_agent(None))
    curve = sweep(agent, "frequency", np.geomspace(300.0, 3000.0, 12))
    i = int(np.argmax(curve.forward_velocity))
    peak = (float(curve.values[i]), float(curve.forward_velocity[i]))
    fig = plot_sweep(curve, drive=agent.model.drive, name=agent.model.name, peak=peak)
    title = fig.get_suptitle()
    assert "duty 0.5" in title and "W/mm" in title and "Hz" not in title
    top = fig.get_axes()[0]
    stars = [line for line in top.get_lines() if line.get_marker() == "*"]
    assert len(stars) == 1
    assert stars[0].get_xdata()[0] == pytest.approx(peak[0])
    assert stars[0].get_ydata()[0] == pytest.approx(peak[1] * 1e6)
    assert_readable(fig)


def test_simulation_figure_states_the_drive() -> None:
    from premo.microagent.agent import Agent
    from premo.microagent.agentfile import load_agent
    from premo.viz.agent import plot_simulation

    agent = Agent(load_agent(None).with_drive(frequency=1000.0, duty=0.3, irradiance=5e5))
    sim = agent.simulate(2e-3)
    fig = plot_simulation(sim, agent.model)
    assert "1000 Hz" in fig.get_suptitle() and "duty 0.3" in fig.get_suptitle()
    assert "0.5 W/mm" in fig.get_suptitle()
    assert_readable(fig)


def test_figure_modules_leave_the_backend_alone() -> None:
    code = (
        "import matplotlib; matplotlib.use('svg'); "
        "import premo.viz.forward, premo.viz.design, premo.viz.agent; "
        "print(matplotlib.get_backend())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "svg"
