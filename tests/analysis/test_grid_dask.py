"""``premo analyze --grid`` on a real Dask LocalCluster gives the single-process map bit for
bit (each configuration's bound does not depend on its chunk)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from premo.cli.main import main

pytest.importorskip("distributed")

PUMA = str(Path(__file__).resolve().parents[2] / "examples" / "puma560.yaml")


def test_grid_on_a_cluster_equals_single_process(capsys: pytest.CaptureFixture[str]) -> None:
    from distributed import Client, LocalCluster

    argv = ["analyze", PUMA, "--grid", "theta2=-1:1:30,theta3=0:3:70", "--json"]
    assert main(argv) == 0
    single = json.loads(capsys.readouterr().out)["map"]["points"]
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        Client(cluster),
    ):
        assert main([*argv, "--scheduler", cluster.scheduler_address]) == 0
    spread = json.loads(capsys.readouterr().out)["map"]["points"]
    assert len(spread) == 2100  # two chunks of the default size
    assert [p["bound"] for p in spread] == [p["bound"] for p in single]
    assert [p["config"] for p in spread] == [p["config"] for p in single]
