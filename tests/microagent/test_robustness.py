"""``premo agent robustness``: tolerance files, sampling, guaranteed swing bounds, errors."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from premo.errors import ModelError
from premo.microagent.agent import Agent
from premo.microagent.agentfile import load_agent
from premo.microagent.agentmodel import Readings
from premo.microagent.robustness import evaluate, robustness
from premo.microagent.robustness_file import tolerances_from_dict
from premo.microagent.robustness_swing import swing_bounds

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "agents"
NETWORK_BOX = {
    "parameters": [
        {"parameter": "air_gap", "sections": ["beams_L", "beams_R", "frame_R"],
         "tolerance": "0.25 um"},
        {"parameter": "width", "sections": ["beams_R"], "tolerance": "0.2 um"},
        {"parameter": "gold_fraction", "sections": ["frame_R"], "tolerance": 0.02},
        {"parameter": "absorptance", "relative": 0.05},
        {"parameter": "friction", "contacts": "all", "relative": 0.1, "together": True},
    ]
}  # fmt: skip


@pytest.mark.parametrize("readings", [Readings(), Readings("eq7.8", "gap")])
def test_interval_bounds_contain_every_sampled_swing(readings: Readings) -> None:
    model = replace(load_agent(EXAMPLES / "thesis_calibrated.yaml"), readings=readings)
    tol = tolerances_from_dict(NETWORK_BOX, model)
    values = tol.draw(40, seed=7)
    # the box's corners too: the extreme swings sit there for a monotone response
    corners = np.array([[f.low for f in tol.factors], [f.high for f in tol.factors]])
    freqs = (700.0, 1500.0)
    ev = evaluate(model, tol.factors, np.vstack([values, corners]), readings, freqs)
    bounds = swing_bounds(model, tol.factors, freqs)
    assert np.all(ev.swings >= bounds.low) and np.all(ev.swings <= bounds.high)
    assert "friction[dimple]" not in bounds.factors  # friction does not enter the network


def test_draws_stay_in_the_box_and_follow_the_seed() -> None:
    model = load_agent(EXAMPLES / "thesis_calibrated.yaml")
    for dist in ("uniform", "normal"):
        tol = tolerances_from_dict({**NETWORK_BOX, "distribution": dist}, model)
        a, b = tol.draw(500, seed=3), tol.draw(500, seed=3)
        np.testing.assert_array_equal(a, b)
        lo = np.array([f.low for f in tol.factors])
        hi = np.array([f.high for f in tol.factors])
        assert np.all((a >= lo) & (a <= hi))
        # friction of the dimple and the foot drawn together: one factor for both
        k = [f.name for f in tol.factors].index("friction[dimple]")
        np.testing.assert_array_equal(a[:, k], a[:, k + 1])


def test_robustness_of_the_thesis_calibrated_agent() -> None:
    agent = Agent(load_agent(EXAMPLES / "thesis_calibrated.yaml"))
    tol = tolerances_from_dict({**NETWORK_BOX, "readings": {"conduction": ["half-sections"]}},
                               agent.model)  # fmt: skip
    res = robustness(agent, tol, samples=30, seed=1)
    (s,) = res.summaries
    assert res.nominal_crossover == pytest.approx(1199.15, abs=0.01)
    assert 0.0 <= s.crossover_probability <= 1.0
    found = s.evaluation.crossover[np.isfinite(s.evaluation.crossover)]
    if found.size:
        assert s.crossover is not None
        assert s.crossover["p05"] <= s.crossover["median"] <= s.crossover["p95"]
    # the gold fraction moves the thesis-calibrated crossover most among finite effects
    finite = [x for x in res.sensitivity if np.isfinite(x.effect)]
    assert finite[0].factor in ("gold_fraction[frame_R]", "air_gap[frame_R]")


def _cli(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """``premo agent robustness ARGS`` in this process: status, stdout, stderr."""
    from premo.cli.main import main

    rc = main(["agent", "robustness", *args])
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("parameters:\n  - {parameter: air_gapp, tolerance: 1 um}\n",
         r"parameters\[0\]\.parameter: expected one of air_gap"),
        ("parameters:\n  - {parameter: width, sections: [beams_L], tolerance: 7 um}\n",
         r"parameters\[0\]\.tolerance: width of beams_L would reach"),
        ("parameters:\n  - {parameter: width, tolerance: -1 um}\n",
         r"parameters\[0\]\.tolerance: expected a non-negative tolerance"),
        ("parameters:\n  - {parameter: air_gap, tolerance: 0.1}\n",
         r"parameters\[0\]\.tolerance: expected a quantity with units"),
        ("parameters:\n  - {parameter: air_gap, tolerance: 0.1 um, sections: [beam]}\n",
         r"parameters\[0\]\.sections: unknown section 'beam'"),
        ("parameters:\n  - {parameter: friction, relative: 0.1, tolerence: 1}\n",
         r"unknown key 'tolerence'"),
        ("parameters: []\nreadings: {conduction: [literal]}\n",
         r"parameters: expected a non-empty list"),
    ],
)  # fmt: skip
def test_bad_tolerance_files_get_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, message: str
) -> None:
    path = tmp_path / "tol.yaml"
    path.write_text(text)
    rc, _, err = _cli(capsys, "--tolerances", str(path), "--samples", "2")
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    assert str(path) in lines[0]
    import re

    assert re.search(message, lines[0]), lines[0]
    with pytest.raises(ModelError):
        tolerances_from_dict(__import__("yaml").safe_load(text), load_agent())


def test_cli_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "tol.yaml"
    path.write_text(
        "parameters:\n  - {parameter: air_gap, sections: [beams_R], tolerance: 0.05 um}\n"
        "operating_frequencies: [900 Hz, 1500 Hz]\n"
    )
    plot = tmp_path / "robustness.png"
    rc, stdout, err = _cli(capsys, str(EXAMPLES / "thesis_calibrated.yaml"), "--tolerances",
                           str(path), "--samples", "8", "--json", "--plot", str(plot))  # fmt: skip
    assert rc == 0, err
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out = json.loads(stdout)
    (r,) = out["readings"]
    assert out["operating_frequencies"] == [900.0, 1500.0] and out["frequency_unit"] == "Hz"
    low, high = np.array(r["swing_guaranteed"]["low"]), np.array(r["swing_guaranteed"]["high"])
    assert np.all(low <= np.array(r["swing_sampled"]["low"]))
    assert np.all(np.array(r["swing_sampled"]["high"]) <= high)
    assert out["sensitivity"][0]["factor"] == "air_gap[beams_R]"


def test_the_default_keeps_its_crossover_under_mems_tolerances() -> None:
    # issue 19 item 4: >= 99 % of samples under the stated tolerances and every reading
    # (the docs' table: 100 % and 99.3 % of 1000 samples; here the first 300 of them)
    from premo.microagent.assembly import build_network
    from premo.microagent.robustness_file import load_tolerances

    model = load_agent()
    tol = load_tolerances(EXAMPLES / "tolerances" / "mems.yaml", model)
    values = tol.draw(300, seed=0)
    for readings in tol.readings:
        if readings.heat_transfer == "gap":
            # no h_scale in the default: the heat-transfer readings give the same network
            a = build_network(replace(model, readings=readings)).conductances
            b = build_network(
                replace(model, readings=replace(readings, heat_transfer="multiplier"))
            )
            np.testing.assert_array_equal(a, b.conductances)
            continue
        ev = evaluate(model, tol.factors, values, readings, (1000.0,))
        assert np.mean(np.isfinite(ev.crossover)) >= 0.99, readings
        assert 1100.0 < np.nanmedian(ev.crossover) < 1300.0
        assert 1000.0 < np.nanmedian(ev.peak) < 1250.0


def test_dask_workers_give_the_in_process_result() -> None:
    from premo.cli.agent_robustness import _dask_runner

    agent = Agent(load_agent(EXAMPLES / "thesis_calibrated.yaml"))
    tol = tolerances_from_dict(NETWORK_BOX, agent.model)
    tol = replace(tol, readings=tol.readings[:1])
    here = robustness(agent, tol, samples=4, seed=2, chunk=2)
    there = robustness(agent, tol, samples=4, seed=2, chunk=2, runner=_dask_runner(2))
    for name in ("crossover", "peak", "omega", "swings"):
        np.testing.assert_array_equal(
            getattr(here.summaries[0].evaluation, name),
            getattr(there.summaries[0].evaluation, name),
        )


def test_eq_7_21_agents_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import yaml

    data = yaml.safe_load((EXAMPLES / "default.yaml").read_text())
    data["model"] = {"rotation": "eq7.21"}
    agent = tmp_path / "a.yaml"
    agent.write_text(yaml.safe_dump(data))
    tol = str(EXAMPLES / "tolerances" / "mems.yaml")
    rc, _, err = _cli(capsys, str(agent), "--tolerances", tol, "--samples", "2")
    assert rc == 2 and err.count("\n") == 1
    assert "a.yaml: model.rotation: robustness samples the kinematic rotation only" in err
