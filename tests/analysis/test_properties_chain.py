"""Property tests on random chains: soundness of every method, subdivision never loosens.

Chains are random model dictionaries (joint types, axes, axis points, pitches, tolerances,
tool point) passed to :func:`premo.load_model`; parameters are drawn inside the model's box
and pushed through the float kinematics, which must land inside the interval bounds.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import premo
from premo.analysis.montecarlo import rotation_vectors
from premo.interval import sets

# the float pose carries its own rounding error (a few ulps of the pose's magnitude); the
# bounds enclose the exact real pose, so a float sample may sit that far outside a bound
# that is tight to the ulp
SLACK = 1e-12

finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
tol = st.floats(0.0, 0.05, allow_nan=False)


@st.composite
def axes(draw: Any) -> list[float]:
    v = [draw(finite) for _ in range(3)]
    if np.linalg.norm(v) < 0.3:
        v[draw(st.integers(0, 2))] = 1.0
    return v


@st.composite
def joints(draw: Any, name: str) -> dict[str, Any]:
    kind = draw(st.sampled_from(["revolute", "prismatic", "helical"]))
    j: dict[str, Any] = {"name": name, "type": kind, "axis": draw(axes())}
    j["axis_tol"] = [draw(tol) for _ in range(3)]
    j["value_tol"] = draw(tol)
    if kind != "prismatic":
        j["point"] = [draw(finite) for _ in range(3)]
        j["point_tol"] = [draw(tol) for _ in range(3)]
    if kind == "helical":
        j["pitch"] = draw(st.floats(-0.2, 0.2, allow_nan=False))
        j["pitch_tol"] = draw(tol)
    return j


@st.composite
def chains(draw: Any) -> tuple[premo.Chain, np.ndarray]:
    n = draw(st.integers(1, 3))
    model = {
        "name": "random chain",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [draw(joints(f"j{i}")) for i in range(n)],
        "tool": {
            "point": [draw(finite) for _ in range(3)],
            "point_tol": [draw(tol) for _ in range(3)],
        },
    }
    chain = premo.load_model(model)
    configs = np.array(
        [[draw(st.floats(-np.pi, np.pi, allow_nan=False)) for _ in range(n)] for _ in range(2)]
    )
    return chain, configs


def _inside(iv: Any, x: np.ndarray) -> bool:
    scale = SLACK * max(1.0, float(np.max(np.abs(x))))
    return bool(np.all((x >= iv.lo - scale) & (x <= iv.hi + scale)))


def _point_poses(chain: premo.Chain, configs: np.ndarray, u: np.ndarray) -> np.ndarray:
    params = chain.lo + (chain.hi - chain.lo) * u  # (S, n) inside the box
    return chain.forward(configs, parameters=params)  # (N, S, 4, 4)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(chains(), st.sampled_from(["natural", "mean-value", "auto", "expm"]), st.data())
def test_point_pose_inside_bound(data_chain: Any, method: str, data: Any) -> None:
    chain, configs = data_chain
    seed = data.draw(st.integers(0, 2**31 - 1))
    u = np.random.default_rng(seed).random((64, chain.n_parameters))
    u[:2] = np.round(u[:2])  # two corners of the box
    b = chain.bounds(configs, method=method)
    poses = _point_poses(chain, configs, u)
    for i in range(configs.shape[0]):
        assert _inside(b.transform[i], poses[i])
        assert _inside(b.position[i], poses[i, :, :3, 3])
        err = rotation_vectors(poses[i, :, :3, :3] @ b.nominal[i, :3, :3].T)
        assert _inside(b.orientation_error[i], err)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(chains(), st.data())
def test_subdivision_never_loosens(data_chain: Any, data: Any) -> None:
    chain, configs = data_chain
    free = [chain.names[i] for i in range(chain.n_parameters) if chain.hi[i] > chain.lo[i]]
    if not free:
        return
    name = data.draw(st.sampled_from(free))
    k = data.draw(st.integers(2, 4))
    whole = chain.bounds(configs, method="natural")
    split = chain.bounds(configs, method="natural", subdivide={name: k})
    # inclusion isotonicity, up to the libm's non-monotonicity within its widening
    for a, b in ((split.position, whole.position), (split.transform, whole.transform)):
        slack = SLACK * np.maximum(1.0, np.abs(b.hi))
        assert np.all(a.lo >= b.lo - slack)
        assert np.all(a.hi <= b.hi + slack)
    # and the split bound still holds the nominal pose
    assert np.all(sets.contains(split.position, split.nominal[:, :3, 3]))
