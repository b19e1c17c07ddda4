"""Set-valued inverse kinematics of a model file (thesis 6.3.1), all paving modes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import premo
from premo.cli.main import main
from premo.design.inverse import solve_inverse
from premo.errors import PremoError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
UNKNOWNS = {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)}
TARGET = {"x": (1.39, 1.41), "y": (1.19, 1.21)}
EPS = np.pi / 1800


@pytest.fixture(scope="module")
def arm() -> premo.Chain:
    return premo.load_model(EXAMPLES / "two_link_sivia.yaml")


@pytest.fixture(scope="module")
def pavings(arm: premo.Chain) -> dict:
    return {
        m: solve_inverse(arm, UNKNOWNS, TARGET, EPS, mode=m)
        for m in ("plain", "centered", "contract")
    }


def _tip(t1: np.ndarray, t2: np.ndarray, l1: np.ndarray, l2: np.ndarray) -> np.ndarray:
    # an independent planar formula, not premo's chain
    return np.stack(
        [l1 * np.cos(t1) + l2 * np.cos(t1 + t2), l1 * np.sin(t1) + l2 * np.sin(t1 + t2)], axis=-1
    )


@pytest.mark.parametrize("mode", ["plain", "centered", "contract"])
def test_inner_boxes_map_inside_for_every_link_length(pavings: dict, mode: str) -> None:
    pv = pavings[mode]
    assert pv.n_inner > 0
    rng = np.random.default_rng(1)
    k = pv.n_inner
    u = rng.random((k, 20, 2))
    t = pv.inner.lo[:, None, :] + u * (pv.inner.hi - pv.inner.lo)[:, None, :]
    ls = rng.choice([0.999, 1.001], (k, 20, 2))  # corners of the link-length box
    p = _tip(t[..., 0], t[..., 1], ls[..., 0], ls[..., 1])
    assert np.all((p[..., 0] >= 1.39) & (p[..., 0] <= 1.41))
    assert np.all((p[..., 1] >= 1.19) & (p[..., 1] <= 1.21))


@pytest.mark.parametrize("mode", ["plain", "centered", "contract"])
def test_every_sampled_solution_is_paved(pavings: dict, mode: str) -> None:
    rng = np.random.default_rng(2)
    t = rng.uniform([0, -np.pi / 2], [np.pi / 2, np.pi / 2], (400_000, 2))
    ls = rng.uniform(0.999, 1.001, (len(t), 2))
    p = _tip(t[:, 0], t[:, 1], ls[:, 0], ls[:, 1])
    sol = t[(np.abs(p[:, 0] - 1.4) <= 0.01) & (np.abs(p[:, 1] - 1.2) <= 0.01)]
    assert len(sol) > 10
    _, covered = pavings[mode].contains_points(sol)
    assert covered.all()


def test_better_modes_find_more_inner_volume(pavings: dict) -> None:
    plain, centered, contract = (pavings[m] for m in ("plain", "centered", "contract"))
    # the simplified trace (l1 cos t1 + l2 cos(t1 + t2)) makes the natural form as tight as
    # the mean-value one at this eps, as for the hand-written arm (2009 boxes both)
    assert centered.inner_volume >= plain.inner_volume
    assert plain.inner_volume > 5.8e-4  # the unsimplified trace gave 2.52e-4
    assert contract.inner_volume > centered.inner_volume
    # codac's SepInverse reaches 7.751e-4 with 1169 nodes here (issue 5); the traced
    # contractor gets within 2 % of that area
    assert contract.inner_volume > 0.98 * 7.751e-4
    assert contract.evaluated < plain.evaluated


def test_largest_inner_box_inside_inner_set(pavings: dict) -> None:
    pv = pavings["contract"]
    big = pv.largest_inner_box()
    assert big is not None
    g = np.stack(
        np.meshgrid(*[np.linspace(big.lo[i], big.hi[i], 9) for i in range(2)]), axis=-1
    ).reshape(-1, 2)
    inner, _ = pv.contains_points(g)
    assert inner.all()


def test_errors(arm: premo.Chain) -> None:
    with pytest.raises(PremoError, match="unknown 'elbow'"):
        solve_inverse(arm, {"elbow": (0, 1)}, TARGET, EPS)
    with pytest.raises(PremoError, match="target axis 'w'"):
        solve_inverse(arm, UNKNOWNS, {"w": (0, 1)}, EPS)
    with pytest.raises(PremoError, match="eps must be positive"):
        solve_inverse(arm, UNKNOWNS, TARGET, 0.0)


def test_contract_needs_exact_axes() -> None:
    chain = premo.load_model(EXAMPLES / "uncertain_axis_tilt.yaml")
    name = chain.model.joint_names[0]
    with pytest.raises(PremoError, match="mode 'contract' needs exact joint axes"):
        solve_inverse(chain, {name: (0, 1)}, {"x": (0.5, 1.0)}, 0.1, mode="contract")


def test_cli_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(
        [
            "design",
            "inverse",
            str(EXAMPLES / "two_link_sivia.yaml"),
            "--unknowns",
            "theta1=0 deg:90 deg,theta2=-90 deg:90 deg",
            "--target",
            "x=1.39:1.41,y=1.19:1.21",
            "--eps",
            "0.2 deg",
            "--json",
        ]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "boxes",
        "inner",
        "boundary",
        "inner_volume",
        "boundary_volume",
        "largest_inner_box",
        "inner_boxes",
        "boundary_boxes",
        "seconds",
    ):
        assert key in out
    assert len(out["inner_boxes"]["lo"]) == out["inner"]
    assert len(out["largest_inner_box"]["lo"]) == 2


def test_cli_errors(capsys: pytest.CaptureFixture[str]) -> None:
    model = str(EXAMPLES / "two_link_sivia.yaml")
    rc = main(
        [
            "design",
            "inverse",
            model,
            "--unknowns",
            "theta1=1:0",
            "--target",
            "x=1:2",
            "--eps",
            "0.1",
        ]
    )
    assert rc == 2
    assert "LO 1 exceeds HI 0" in capsys.readouterr().err
    rc = main(
        [
            "design",
            "inverse",
            model,
            "--unknowns",
            "theta1=0:1,l1=0.9:1.1",
            "--target",
            "x=1:2",
            "--eps",
            "0.1 deg",
        ]
    )
    assert rc == 2
    assert "need one value each" in capsys.readouterr().err
