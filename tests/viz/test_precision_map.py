"""The precision map figure: labelled axes with units, every tool position inside its axes,
the guaranteed configurations circled, the accuracy contour drawn."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np

import premo
from premo.analysis.grid import GridAxis, precision_map
from premo.viz.precision_map import plot_precision_map

matplotlib.use("Agg")

PUMA = Path(__file__).resolve().parents[2] / "examples" / "puma560.yaml"


def test_map_figure_is_labelled_and_zoomed(tmp_path: Path) -> None:
    chain = premo.load_model(PUMA)
    axes = [GridAxis("theta2", -1.5, 1.5, 12), GridAxis("theta3", 0.0, 3.0, 10)]
    pmap = precision_map(chain, axes, accuracy=0.1)
    assert 0 < pmap.guaranteed.sum() < pmap.bound.size
    units = {**chain.model.units, "joint:theta2": "rad", "joint:theta3": "rad"}
    path = tmp_path / "map.png"
    fig = plot_precision_map(pmap, units, "yz", "Puma", str(path))
    assert path.stat().st_size > 0
    grid_ax, work_ax = (ax for ax in fig.get_axes() if ax.get_label() != "<colorbar>")
    assert grid_ax.get_xlabel() == "theta2 (rad)" and grid_ax.get_ylabel() == "theta3 (rad)"
    assert work_ax.get_xlabel() == "y (mm)" and work_ax.get_ylabel() == "z (mm)"
    assert len(grid_ax.collections) >= 2  # the heat map and the accuracy contour
    circled = work_ax.collections[1].get_offsets()
    assert len(circled) == pmap.guaranteed.sum()
    xy = np.asarray(work_ax.collections[0].get_offsets())
    (x0, x1), (y0, y1) = work_ax.get_xlim(), work_ax.get_ylim()
    assert np.all((x0 <= xy[:, 0]) & (xy[:, 0] <= x1) & (y0 <= xy[:, 1]) & (xy[:, 1] <= y1))
    # zoomed to the data: the reachable band fills most of the plane drawn
    assert (xy[:, 1].max() - xy[:, 1].min()) > 0.5 * (y1 - y0)
    colorbar = next(ax for ax in fig.get_axes() if ax.get_label() == "<colorbar>")
    assert "guaranteed position error bound (µm)" in colorbar.get_ylabel()
