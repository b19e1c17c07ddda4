"""Dask pavings: a real LocalCluster of two worker processes gives the single-process paving."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from two_link_arm import planar_two_link

import premo.interval as iv
from premo.design import pave
from premo.interval import Interval, rounding_mode

distributed = pytest.importorskip("distributed")

X0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
TARGET = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
PROBLEM = planar_two_link(Interval(0.999, 1.001), Interval(0.999, 1.001))


def _rows(b: Interval) -> np.ndarray:
    a = np.concatenate([b.lo, b.hi], axis=1)
    return a[np.lexsort(a.T[::-1])]


@pytest.fixture(scope="module")
def client():  # type: ignore[no-untyped-def]
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.mark.parametrize("mode", ["plain", "contract"])
def test_local_cluster_gives_the_single_process_paving(client, mode: str) -> None:  # type: ignore[no-untyped-def]
    from premo.design.distributed import pave_distributed

    kw = {"mode": mode, "contractor": PROBLEM.separate, "chunk": 64}
    single = pave(PROBLEM.inclusion, X0, TARGET, np.pi / 900, **kw)  # type: ignore[arg-type]
    dist = pave_distributed(PROBLEM.inclusion, X0, TARGET, np.pi / 900, client=client, **kw)  # type: ignore[arg-type]
    assert len(client.scheduler_info()["workers"]) == 2
    assert dist.evaluated == single.evaluated and dist.levels == single.levels
    # same chunking: identical box for box; the order is that of the frontier
    np.testing.assert_array_equal(dist.inner.lo, single.inner.lo)
    np.testing.assert_array_equal(dist.boundary.hi, single.boundary.hi)
    # another chunk size: the same set of boxes
    other = pave(PROBLEM.inclusion, X0, TARGET, np.pi / 900, **{**kw, "chunk": 1000})  # type: ignore[arg-type]
    np.testing.assert_array_equal(_rows(other.inner), _rows(dist.inner))
    np.testing.assert_array_equal(_rows(other.boundary), _rows(dist.boundary))


def test_budget_is_honoured_on_the_cluster(client) -> None:  # type: ignore[no-untyped-def]
    from premo.design.distributed import pave_distributed

    single = pave(PROBLEM.inclusion, X0, TARGET, np.pi / 1800, max_boxes=300, chunk=50)
    dist = pave_distributed(
        PROBLEM.inclusion,
        X0,
        TARGET,
        np.pi / 1800,
        max_boxes=300,
        chunk=50,
        client=client,
    )
    assert dist.budget_exhausted and dist.evaluated == 300 == single.evaluated
    np.testing.assert_array_equal(_rows(dist.boundary), _rows(single.boundary))


def _bits(x: Interval) -> np.ndarray:
    return np.stack([x.lo, x.hi]).view(np.uint64)


# inexact squares: "tight" rounds them to the adjacent floats, "fast" one step further out
SQUARES = Interval(np.array([[0.1], [0.7], [1 / 3], [2.2]]), np.array([[0.3], [0.9], [0.5], [3.1]]))


def test_workers_compute_in_the_callers_rounding_mode(client) -> None:  # type: ignore[no-untyped-def]
    from premo.design.distributed import map_distributed

    items = [SQUARES[i] for i in range(SQUARES.shape[0])]
    fast = [iv.sqr(x) for x in items]
    with rounding_mode("tight"):
        tight = [iv.sqr(x) for x in items]
        spread = map_distributed(iv.sqr, items, client=client)
    for t, s in zip(tight, spread, strict=True):
        assert np.array_equal(_bits(s), _bits(t))
    assert any(not np.array_equal(_bits(f), _bits(t)) for f, t in zip(fast, tight, strict=True))
    # and the mode of the next call is again the caller's (fast), not what a worker last saw
    again = map_distributed(iv.sqr, items, client=client)
    assert all(np.array_equal(_bits(a), _bits(f)) for a, f in zip(again, fast, strict=True))


def test_paving_on_workers_uses_the_callers_rounding_mode(client) -> None:  # type: ignore[no-untyped-def]
    from premo.design.distributed import pave_distributed

    # the target is the tight enclosure of x**2 on the search box: in tight mode the whole
    # box is inner at once, in fast mode the one-ulp-wider images leave boundary boxes
    box = SQUARES[0]
    with rounding_mode("tight"):
        target = iv.sqr(box)
        single = pave(iv.sqr, box, target, 0.02, chunk=4)
        spread = pave_distributed(iv.sqr, box, target, 0.02, chunk=4, client=client)
    fast = pave(iv.sqr, box, target, 0.02, chunk=4)
    assert spread.evaluated == single.evaluated and spread.levels == single.levels
    assert np.array_equal(_bits(spread.inner), _bits(single.inner))
    assert np.array_equal(_bits(spread.boundary), _bits(single.boundary))
    assert fast.evaluated != single.evaluated and fast.boundary.shape[0] > 0


def test_workers_share_the_callers_numpy_error_state(client) -> None:  # type: ignore[no-untyped-def]
    from premo.design.distributed import map_distributed

    with np.errstate(over="raise"), pytest.raises(FloatingPointError):
        np.exp(np.float64(1000.0))
    with np.errstate(over="raise"), pytest.raises(FloatingPointError):
        map_distributed(np.exp, [np.float64(1000.0)], client=client)
    with np.errstate(over="ignore"):
        assert map_distributed(np.exp, [np.float64(1000.0)], client=client) == [np.inf]


def test_core_does_not_import_dask() -> None:
    import subprocess

    code = (
        "import sys, premo.design, premo.design.paving, premo.design.contractors;"
        "print(any(m.split('.')[0] in ('dask', 'distributed') for m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
