"""Sensitivity ranking: split reductions agree with the bounds, first-order contributions
with finite differences and with the fixture formulas (thesis eqs. 5.1-5.4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import premo
from premo.analysis.sensitivity import sensitivity, source_groups
from premo.errors import PremoError
from premo.interval import sets

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def micro() -> premo.Chain:
    return premo.load_model(EXAMPLES / "microassembly_5dof.yaml")


def test_groups_cover_every_uncertain_parameter(micro: premo.Chain) -> None:
    groups = source_groups(micro)
    covered = sorted(i for idx in groups.values() for i in idx)
    assert covered == [i for i in range(micro.n_parameters) if micro.hi[i] > micro.lo[i]]
    assert {"stage3.axis", "stage3.point", "stage3.value", "stage1.value"} <= set(groups)
    singles = source_groups(micro, by="parameter")
    assert len(singles) == len(covered)
    with pytest.raises(PremoError, match="unknown sensitivity grouping 'joint'"):
        source_groups(micro, by="joint")


def test_split_size_equals_the_subdivided_bound(micro: premo.Chain) -> None:
    s = sensitivity(micro, None, k=3)
    assert s.axes == (0, 1, 2) and s.size_label == "volume"
    whole = micro.bounds(None, method="natural")
    np.testing.assert_allclose(s.base_size, whole.volume, rtol=1e-12)
    for src in s.sources:
        b = micro.bounds(None, method="natural", subdivide={src.name: 3})
        np.testing.assert_allclose(src.size, b.volume, rtol=1e-9)
        # splitting never enlarges the bound, so the reduction is 1 - size / base as it is
        # (it is reported clipped to [0, 1]: compare before any clipping could act)
        assert np.all(src.size <= s.base_size)
        np.testing.assert_array_equal(src.reduction, 1.0 - src.size / s.base_size)


def test_finer_splits_reduce_at_least_as_much(micro: premo.Chain) -> None:
    # k = 4 refines k = 2 (every quarter lies in a half): inclusion isotonicity
    r2 = {s.name: s.reduction for s in sensitivity(micro, None, k=2, first_order=False).sources}
    r4 = {s.name: s.reduction for s in sensitivity(micro, None, k=4, first_order=False).sources}
    for name in r2:
        assert np.all(r4[name] >= r2[name] - 1e-9)


def test_first_order_encloses_finite_differences(micro: premo.Chain) -> None:
    s = sensitivity(micro, None, k=1)
    groups = source_groups(micro)
    c = micro.nominal_parameters
    w = micro.hi - micro.lo
    p0 = micro.forward(None, parameters=c)[:, :3, 3]
    for src in s.sources:
        fd = np.zeros_like(p0)
        for i in groups[src.name]:
            h = 1e-7 * max(1.0, abs(c[i]))
            dp = micro.forward(None, parameters=c + h * np.eye(len(c))[i])[:, :3, 3]
            fd += np.abs((dp - p0) / h) * w[i]
        # |J(X)| over the box bounds the derivative at the centre; the tolerances are
        # small, so the two agree closely
        assert np.all(src.first_order >= fd * (1 - 1e-5) - 1e-12)
        # (over the box the Jacobian moves by about the angle error, 1e-3 rad, times the
        # widths, <= 0.04 mm: an absolute 1e-4 mm besides the 5 %)
        assert np.all(src.first_order.sum(-1) <= fd.sum(-1) * 1.05 + 1e-4)


def test_fixture_translations_dominate_the_stackup() -> None:
    chain = premo.load_model(EXAMPLES / "fixture_stackup.yaml")
    s = sensitivity(chain, None, k=3)
    assert s.size_label == "area (x, y)"  # the stack-up is planar
    top3 = {src.name for src in s.sources[:3]}
    assert top3 == {f"{f.name}.d" for f in chain.model.fixtures}
    by_name = {src.name: src for src in s.sources}
    for f in chain.model.fixtures:
        # d enters the position with unit gain on x and y, rotated by the plays of the
        # fixtures below it (at most 0.5 deg): |J| w = 2 d_max per axis (eq. 5.1), the
        # base fixture's exactly
        d_max = (f.hole_diameter - f.screw_diameter) / 2 + f.thread_tol
        fo = by_name[f"{f.name}.d"].first_order[0]
        assert fo[2] == pytest.approx(0.0, abs=1e-12)
        assert np.all(fo[:2] >= 2 * d_max * (1 - 1e-12))
        assert np.all(fo[:2] <= 2 * d_max * (1.0 if f.at == "base" else 1.02) + 1e-12)
    assert s.dominant() is s.sources[0]
    # ranked by first-order contribution
    fo = [src.mean_first_order for src in s.sources]
    assert fo == sorted(fo, reverse=True)


def test_split_of_the_dominant_dependency_pays_off() -> None:
    # the tilted axis: splitting it shrinks the natural bound (the y overestimation)
    chain = premo.load_model(EXAMPLES / "uncertain_axis_tilt.yaml")
    s = sensitivity(chain, None, k=4)
    (src,) = s.sources
    assert src.name == "theta.axis"
    b = chain.bounds(None, method="natural", subdivide={"theta.axis": 4})
    assert np.all(src.reduction > 0.05)
    np.testing.assert_allclose(src.size, np.prod(sets.wid(b.position), axis=-1), rtol=1e-9)


def test_bad_input(micro: premo.Chain) -> None:
    with pytest.raises(PremoError, match="sensitivity split needs k >= 1 parts, got 0"):
        sensitivity(micro, None, k=0)
    with pytest.raises(PremoError, match="needs 4913 sub-boxes; at most 4096"):
        sensitivity(micro, None, k=17, first_order=False)
