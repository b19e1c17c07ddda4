"""The Taylor-model form on chains: no sampled point, box corner or gradient-picked corner
escapes it (random chains, hypothesis; the bundled models), it is never looser than the
natural extension, and on a planar arm it is within second order of the exact hull (mpmath)
where interval arithmetic is not."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mpmath
import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from random_chains import random_chain

import premo
from premo.analysis import forms
from premo.analysis.pose import config_inputs, pose_outputs
from premo.analysis.taylor_form import taylor
from premo.interval import Interval
from premo.interval.ctx import fp

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MODELS = sorted(EXAMPLES.glob("*.yaml"))


def _inputs(chain: premo.Chain, configs: Any) -> tuple[Any, Interval, Any, Any, tuple[int, int]]:
    Q = chain.configurations(configs)
    qb, rn = config_inputs(chain, Q)
    return Q, qb[:, None, :], rn[:, None], rn, (len(Q), 1)


def _points(chain: premo.Chain, Q: Any, rng: np.random.Generator, n: int) -> npt.NDArray[Any]:
    """Parameter vectors (K, n_p): uniform samples, random corners, and for every output
    and configuration the two corners its gradient's signs pick (central differences)."""
    lo, hi = chain.lo, chain.hi
    k = chain.n_parameters
    pts = [lo + (hi - lo) * rng.random((n, k)), np.where(rng.random((n, k)) < 0.5, lo, hi)]
    mid = 0.5 * (lo + hi)
    h = np.diag(np.maximum(1e-3 * (hi - lo), 0.0))
    rnom = config_inputs(chain, Q)[1]
    for i in range(len(Q)):
        q, rn = Q.internal[i], rnom[i]
        up = _entries(chain, mid + h, q, rn)
        down = _entries(chain, mid - h, q, rn)
        grad = up - down  # (n_p, entries)
        for e in range(grad.shape[1]):
            pts.append(
                np.stack([np.where(grad[:, e] > 0, hi, lo), np.where(grad[:, e] > 0, lo, hi)])
            )
    return np.concatenate(pts)


def _entries(chain: premo.Chain, P: Any, q: Any, rnom: Any) -> npt.NDArray[Any]:
    """The 19 pose outputs in floats for parameter vectors P (K, n_p) at one configuration:
    (K, 19)."""
    outs = pose_outputs(chain, fp, P, q, rnom).entries()
    return np.stack([np.broadcast_to(o, P.shape[:1]) for o in outs], axis=-1)


def _assert_holds(chain: premo.Chain, Q: Any, outs: Any, P: npt.NDArray[Any]) -> None:
    rnom = config_inputs(chain, Q)[1]
    for i in range(len(Q)):
        vals = _entries(chain, P, Q.internal[i], rnom[i])
        for e, o in enumerate(outs.entries()):
            lo, hi = float(o.lo[i, 0]), float(o.hi[i, 0])
            v = vals[:, e]
            slack = 1e-11 * (1.0 + np.abs(v))  # the float evaluation's own rounding
            assert np.all(v >= lo - slack) and np.all(v <= hi + slack), (i, e)


@settings(deadline=None, max_examples=12, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), joints=st.integers(2, 5))
def test_no_point_escapes_on_random_chains(seed: int, joints: int) -> None:
    """The Taylor-model enclosure itself (not intersected with the natural extension)
    holds the sampled points, random corners and gradient-picked corners of random chains
    of every joint type."""
    chain, configs = random_chain(seed, n_joints=joints)
    Q, Qb, rnom_b, _, shape = _inputs(chain, configs)
    box = chain.parameter_box().reshape(1, -1)
    outs = taylor(chain, box, Qb, rnom_b, shape)
    _assert_holds(chain, Q, outs, _points(chain, Q, np.random.default_rng(seed), 300))
    both = forms.evaluate(chain, box, Q, "taylor")
    _assert_holds(chain, Q, both, _points(chain, Q, np.random.default_rng(seed + 1), 50))


def _load(path: Path) -> premo.Chain | None:
    try:
        return premo.load_model(path)
    except premo.errors.PremoError:
        return None


@pytest.mark.parametrize("path", MODELS, ids=[p.stem for p in MODELS])
def test_bundled_models_hold_their_samples_and_are_within_natural(path: Path) -> None:
    """On every bundled model: the Taylor form holds sampled and gradient-picked corners,
    and the method ``taylor`` is inside the natural extension entry by entry."""
    chain = _load(path)
    if chain is None:
        pytest.skip("not a model the analysis loads")
    Q, Qb, rnom_b, _, shape = _inputs(chain, None)
    box = chain.parameter_box().reshape(1, -1)
    outs = taylor(chain, box, Qb, rnom_b, shape)
    _assert_holds(chain, Q, outs, _points(chain, Q, np.random.default_rng(1), 100))
    got = forms.evaluate(chain, box, Q, "taylor")
    nat = forms.evaluate(chain, box, Q, "natural")
    for a, b in zip(got.entries(), nat.entries(), strict=True):
        assert np.all(a.lo >= b.lo) and np.all(a.hi <= b.hi)


def _planar_arm(eps_deg: float) -> premo.Chain:
    """Two revolute joints about z, links of 100 and 60, joint value tolerances."""
    joints = [
        {"name": "j1", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]},
        {"name": "j2", "type": "revolute", "axis": [0, 0, 1], "point": [100, 0, 0]},
    ]
    for j in joints:
        j["value_tol"] = f"{eps_deg} deg"
    model = {
        "name": "planar arm",
        "units": {"length": "mm", "angle": "deg"},
        "joints": joints,
        "tool": {"point": [160, 0, 0]},
    }
    return premo.load_model(model)


@pytest.mark.parametrize("config", [(30.0, 45.0), (100.0, -70.0), (-150.0, 120.0)])
def test_planar_arm_within_second_order_of_the_exact_hull(config: tuple[float, float]) -> None:
    """``x = 100 cos t1 + 60 cos(t1 + t2)`` (and ``y``) over ``t_i +- eps``: the range
    (mpmath on a grid: these pieces are monotone or have one extreme, which the grid comes
    within far less than the bound) lies inside the Taylor form, which is wider by at most
    ``(100 + 60) (2 eps)^2``; where the natural extension is wider than that, the method
    ``taylor`` is strictly tighter than it."""
    eps_deg = 0.5
    chain = _planar_arm(eps_deg)
    Q, Qb, rnom_b, _, shape = _inputs(chain, np.array([config]))
    box = chain.parameter_box().reshape(1, -1)
    pure = taylor(chain, box, Qb, rnom_b, shape)
    got = forms.evaluate(chain, box, Q, "taylor")
    nat = forms.evaluate(chain, box, Q, "natural")
    eps = mpmath.radians(eps_deg)
    t1, t2 = (mpmath.radians(c) for c in config)
    grid = [-eps + 2 * eps * k / 40 for k in range(41)]
    xs = [100 * mpmath.cos(t1 + a) + 60 * mpmath.cos(t1 + a + t2 + b) for a in grid for b in grid]
    ys = [100 * mpmath.sin(t1 + a) + 60 * mpmath.sin(t1 + a + t2 + b) for a in grid for b in grid]
    second = 160 * float(2 * eps) ** 2
    for k, vals in ((0, xs), (1, ys)):
        lo, hi = min(vals), max(vals)
        widths = []
        for o in (pure.position[k], got.position[k], nat.position[k]):
            assert float(o.lo[0, 0]) <= lo and hi <= float(o.hi[0, 0])
            widths.append(float(o.hi[0, 0] - o.lo[0, 0]))
        assert widths[0] <= float(hi - lo) + second
        assert widths[1] <= min(widths[0], widths[2])
        if widths[2] > float(hi - lo) + second:
            assert widths[1] < widths[2]


@pytest.mark.parametrize("name", ["screw_joint", "uncertain_axis_tilt", "fixture_stackup"])
def test_a_configuration_is_the_same_alone_and_in_a_batch(name: str) -> None:
    """The method ``taylor`` gives a configuration the same bits alone and among others
    (its models are entrywise; no choice is made over the batch)."""
    chain = premo.load_model(EXAMPLES / f"{name}.yaml")
    listed = np.asarray(chain.model.configs, dtype=float).reshape(-1, chain.n_joints)
    rng = np.random.default_rng(7)
    batch = np.concatenate([listed, listed[:1] + rng.normal(size=(3, chain.n_joints))])
    whole = chain.bounds(batch, method="taylor")
    for i in (0, len(batch) - 1):
        alone = chain.bounds(batch[i : i + 1], method="taylor")
        for field in ("transform", "position", "orientation_error"):
            a, b = getattr(whole, field)[i], getattr(alone, field)[0]
            assert np.array_equal(a.lo, b.lo) and np.array_equal(a.hi, b.hi), field
