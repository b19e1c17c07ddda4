"""The frame's modes: shift-invert Lanczos (large frames) agrees with a dense solve; mode
shapes are mass-orthonormal."""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from premo.actuator import frame, load_netlist
from premo.actuator.generators import serpentine
from premo.actuator.modes import modes
from premo.actuator.statics import DENSE_LIMIT, FrameModel


def _dense(model: FrameModel, count: int) -> np.ndarray:
    """The lowest frequencies by a dense generalized eigh (LAPACK, not ARPACK), rotations
    in units of the mean element length (unscaled, the dense solve loses ~1e-5)."""
    free = model.free
    scale = np.ones(3 * len(model.mesh.points))
    scale[2::3] = 1.0 / np.mean(model.mesh.lengths)
    d = np.diag(scale[free])
    k = d @ model.k_free.toarray() @ d
    m = d @ frame.mass_matrix(model.mesh, 2330.0)[free][:, free].toarray() @ d
    lam = sla.eigh(k, m, eigvals_only=True)[:count]  # all: the subset drivers lose 1e-4
    return np.sqrt(lam) / (2 * np.pi)


def test_lanczos_agrees_with_a_dense_solve_on_a_serpentine() -> None:
    assert len(FrameModel(load_netlist(serpentine())).mesh.elements) == 500
    model = FrameModel(load_netlist(serpentine(turns=5, elements=36)))
    assert len(model.free) > DENSE_LIMIT  # the sparse path
    found = modes(model, 6)
    np.testing.assert_allclose(found.frequencies, _dense(model, 6), rtol=1e-6)
    mass = frame.mass_matrix(model.mesh, 2330.0)[model.free][:, model.free]
    shapes = found.shapes[:, model.free]
    np.testing.assert_allclose(shapes @ (mass @ shapes.T), np.eye(6), atol=1e-6)


def test_small_frames_take_the_dense_path_with_the_same_result() -> None:
    model = FrameModel(load_netlist(serpentine(turns=4, elements=12, link_elements=4)))
    assert len(model.free) <= DENSE_LIMIT
    np.testing.assert_allclose(modes(model, 5).frequencies, _dense(model, 5), rtol=1e-6)


def test_serpentine_low_modes_are_distinct() -> None:
    f = modes(load_netlist(serpentine()), 4).frequencies
    assert np.all(np.diff(f) > 0.05 * f[:-1])
