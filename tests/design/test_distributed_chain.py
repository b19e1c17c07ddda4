"""Configuration sweeps and chain pavings on a real Dask LocalCluster (issue 5, part 4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import premo
from premo.design.inverse import solve_inverse
from premo.design.resolution import synthesize_resolution

pytest.importorskip("distributed")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_resolution_sweep_on_workers_equals_single_process(client) -> None:
    chain = premo.load_model(EXAMPLES / "puma560.yaml")
    configs = chain.model.configs[:5]
    joints = ["theta1", "theta2", "theta3"]
    single = synthesize_resolution(chain, 0.1, configs, joints)
    from premo.design import resolution

    spread = resolution._distributed(
        chain, 0.1, configs, joints, None, 1e-3, 256, 0, None, client.scheduler.address
    )
    np.testing.assert_array_equal(spread.scale, single.scale)
    np.testing.assert_array_equal(spread.sampled_upper, single.sampled_upper)


def test_chain_paving_on_workers_equals_single_process(client) -> None:
    chain = premo.load_model(EXAMPLES / "two_link_sivia.yaml")
    args = (
        {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)},
        {"x": (1.39, 1.41), "y": (1.19, 1.21)},
        np.pi / 900,
    )
    single = solve_inverse(chain, *args, mode="centered")
    spread = solve_inverse(chain, *args, mode="centered", scheduler=client.scheduler.address)
    assert spread.evaluated == single.evaluated
    np.testing.assert_array_equal(spread.inner.lo, single.inner.lo)
    np.testing.assert_array_equal(spread.boundary.hi, single.boundary.hi)


def test_cli_workers_flag(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from premo.cli.main import main

    base = [
        "design",
        "inverse",
        str(EXAMPLES / "two_link_sivia.yaml"),
        "--unknowns",
        "theta1=0:1.5707963267948966,theta2=-1.5707963267948966:1.5707963267948966",
        "--target",
        "x=1.39:1.41,y=1.19:1.21",
        "--eps",
        "0.006",
        "--json",
    ]
    assert main(base) == 0
    single = json.loads(capsys.readouterr().out)
    assert main([*base, "--workers", "2"]) == 0
    spread = json.loads(capsys.readouterr().out)
    assert spread["inner_boxes"] == single["inner_boxes"]
    assert spread["boxes"] == single["boxes"]
    assert main([*base, "--workers", "0"]) == 2
    assert "--workers: expected a positive number" in capsys.readouterr().err
