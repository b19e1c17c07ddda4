"""The compiled contractor: the tape of a graph, its results against the numpy contractor it
replaced, and soundness on random graphs (every sampled solution is kept)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from random_graphs import random_case, random_function

from premo.design import contractors
from premo.design.contractors import InverseProblem, contract, contract_centered
from premo.design.graph import Function, cos, sin, variables
from premo.design.tape import G_ANY, G_ONE, G_ZERO, tape_of
from premo.interval import Interval
from premo.interval import rounding as r
from premo.interval.sparse_dual import SparseDual, sparse_dual_ctx

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "contract_reference.npz"
# numpy's vectorised asin / acos and glibc's (which the kernels call) differ in the last
# bit for some arguments; both lie within the libm margin premo widens by, so a reverse
# sine or cosine may move an endpoint by an ulp or two either way (a few ulps after the
# passes): a row may be that much wider than the recorded one, never more
LIBM_ULPS = 4


def _case(seed: int) -> tuple[Function, Interval, Interval]:
    # the draws of the recorded reference (see random_graphs.py)
    rng = np.random.default_rng(seed)
    k, size, m = int(rng.integers(1, 5)), int(rng.integers(1, 14)), int(rng.integers(1, 3))
    return random_case(rng, k, size, m, 24)


def _looser(got: Interval, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """By how many ulps each row of ``got`` reaches beyond the reference (0: within)."""
    ref_dead = np.isnan(lo).all(axis=1)
    got_dead = np.isnan(got.lo).all(axis=1)
    with np.errstate(invalid="ignore"):
        below = np.where(got.lo < lo, (lo - got.lo) / np.spacing(np.abs(lo)), 0.0)
        above = np.where(got.hi > hi, (got.hi - hi) / np.spacing(np.abs(hi)), 0.0)
    ulps = np.nan_to_num(np.maximum(below, above).max(axis=1), nan=0.0)
    # a row the reference proved empty must be empty: an infinite excess otherwise
    return np.where(ref_dead & ~got_dead, np.inf, np.where(got_dead, 0.0, ulps))


@pytest.mark.parametrize("mode", ["fast", "tight"])
def test_the_compiled_contractor_is_the_recorded_one_or_tighter(mode: r.Mode) -> None:
    ref = np.load(REFERENCE)
    same = rows = 0
    with r.rounding_mode(mode):
        for seed in range(30):
            f, boxes, cons = _case(seed)
            for centered in (False, True):
                got = contract(f, boxes, cons, centered=centered)
                key = f"{mode}_{seed}_{int(centered)}"
                lo, hi = ref[key + "_lo"], ref[key + "_hi"]
                assert np.all(_looser(got, lo, hi) <= LIBM_ULPS), key
                equal = (got.lo == lo) | (np.isnan(got.lo) & np.isnan(lo))
                equal &= (got.hi == hi) | (np.isnan(got.hi) & np.isnan(hi))
                same += int(equal.all(axis=1).sum())
                rows += lo.shape[0]
    # nearly every row is the recorded one bit for bit
    assert same >= 0.95 * rows


def _feasible(f: Function, pts: np.ndarray, cons: Interval) -> np.ndarray:
    vals = f.evaluate_points(pts)
    margin = 1e-9 * (1 + np.abs(vals))
    return np.all((vals > cons.lo + margin) & (vals < cons.hi - margin), axis=-1)


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    k=st.integers(1, 4),
    size=st.integers(1, 16),
    m=st.integers(1, 3),
    centered=st.booleans(),
)
def test_no_solution_is_removed(seed: int, k: int, size: int, m: int, centered: bool) -> None:
    rng = np.random.default_rng(seed)
    f, boxes, cons = random_case(rng, k, size, m, 8)
    got = contract(f, boxes, cons, centered=centered)
    for b in range(boxes.shape[0]):
        pts = rng.uniform(boxes.lo[b], boxes.hi[b], (400, k))
        ok = _feasible(f, pts, cons)
        if ok.any():
            assert np.all(pts[ok] >= got.lo[b]) and np.all(pts[ok] <= got.hi[b])
        # the contracted box lies in the box
        if not np.isnan(got.lo[b]).any():
            assert np.all(got.lo[b] >= boxes.lo[b]) and np.all(got.hi[b] <= boxes.hi[b])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31), k=st.integers(1, 3), size=st.integers(1, 12))
def test_the_centered_step_keeps_every_solution(seed: int, k: int, size: int) -> None:
    rng = np.random.default_rng(seed)
    f, boxes, cons = random_case(rng, k, size, 2, 8)
    got = contract_centered(f, boxes, cons)
    for b in range(boxes.shape[0]):
        pts = rng.uniform(boxes.lo[b], boxes.hi[b], (400, k))
        ok = _feasible(f, pts, cons)
        if ok.any():
            assert np.all(pts[ok] >= got.lo[b]) and np.all(pts[ok] <= got.hi[b])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31), size=st.integers(2, 12))
def test_separate_keeps_solutions_outside_and_proves_inside(seed: int, size: int) -> None:
    # two unknowns and one nuisance parameter held as an interval
    rng = np.random.default_rng(seed)
    f, boxes, cons = random_case(rng, 3, size, 2, 6)
    nuis = Interval(np.array([boxes.lo[0, 2]]), np.array([boxes.hi[0, 2]]))
    prob = InverseProblem(f, 2, nuis)
    unk = Interval(boxes.lo[:, :2].copy(), boxes.hi[:, :2].copy())
    outer, inner = prob.separate(unk, cons)
    for b in range(unk.shape[0]):
        u = rng.uniform(unk.lo[b], unk.hi[b], (300, 2))
        p = rng.uniform(nuis.lo, nuis.hi, (300, 1))
        ok = _feasible(f, np.hstack([u, p]), cons)
        if ok.any():
            assert np.all(u[ok] >= outer.lo[b]) and np.all(u[ok] <= outer.hi[b])
        # a point the inner contraction removed maps into the target for every nuisance
        kept = np.all((u >= inner.lo[b]) & (u <= inner.hi[b]), axis=1)
        removed = u[~kept] if not np.isnan(inner.lo[b]).any() else u
        for q in removed[:20]:
            ps = np.linspace(nuis.lo[0], nuis.hi[0], 9)[:, None]
            v = f.evaluate_points(np.hstack([np.broadcast_to(q, (9, 2)), ps]))
            slack = 1e-9 * (1 + np.abs(v))
            assert np.all((v >= cons.lo - slack) & (v <= cons.hi + slack))


def test_parallel_batches_are_the_serial_ones_bit_for_bit(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(5)
    f, boxes, cons = random_case(rng, 3, 10, 2, 3000)
    nuis = Interval(np.array([boxes.lo[0, 2]]), np.array([boxes.hi[0, 2]]))
    prob = InverseProblem(f, 2, nuis)
    unk = Interval(boxes.lo[:, :2].copy(), boxes.hi[:, :2].copy())
    monkeypatch.setattr(contractors, "PARALLEL_MIN", 10**9)
    serial = contract(f, boxes, cons), *prob.separate(unk, cons)
    monkeypatch.setattr(contractors, "PARALLEL_MIN", 1)
    parallel = contract(f, boxes, cons), *prob.separate(unk, cons)
    for a, b in zip(serial, parallel, strict=True):
        np.testing.assert_array_equal(a.lo, b.lo)
        np.testing.assert_array_equal(a.hi, b.hi)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31), k=st.integers(1, 4), size=st.integers(1, 14))
def test_the_gradient_pattern_is_the_sparse_duals(seed: int, k: int, size: int) -> None:
    f = random_function(np.random.default_rng(seed), k, size, 2)
    tape = tape_of(f)
    box = Interval(np.full((1, k), 0.2), np.full((1, k), 0.3))
    leaves = [SparseDual.variable(box[..., j], j) for j in range(k)]
    vals = f.walk(sparse_dual_ctx, leaves)
    grad = tape.arrays[7]
    for i, v in enumerate(vals):
        g = SparseDual.coerce(v).grad
        for t, col in enumerate(tape.columns):
            kind = G_ZERO if col not in g else (G_ONE if g[col] is None else G_ANY)
            assert grad[i, t] == kind


def test_unread_variables_are_left_out_of_the_tape() -> None:
    x = variables(5)
    f = Function([cos(x[3]) * x[1] + sin(x[3])], 5)
    tape = tape_of(f)
    assert tape.columns.tolist() == [1, 3]
    assert tape.kv == 2 and tape.k == 5
    # the cosine and the sine of the same argument are each other's twins
    op, twin = tape.arrays[0], tape.arrays[8]
    assert sorted(twin[twin >= 0].tolist()) == sorted(np.flatnonzero(twin >= 0).tolist()[::-1])
    assert (op[twin >= 0] != op[twin[twin >= 0]]).all()
    # an unread column passes through, an empty row stays empty
    boxes = Interval(np.array([[0.0] * 5, [np.nan] * 5]), np.array([[1.0] * 5, [np.nan] * 5]))
    got = contract(f, boxes, Interval(np.array([0.5]), np.array([0.6])))
    assert got.lo[0, [0, 2, 4]].tolist() == [0.0, 0.0, 0.0]
    assert np.isnan(got.lo[1]).all()
