"""``premo agent ...`` through premo.cli.main.main, JSON shapes and error messages pinned."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from premo.cli.main import main

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = str(REPO / "examples" / "agents" / "default.yaml")
CSV = str(REPO / "examples" / "agents" / "tip_deflection.csv")


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    assert main(argv) == 0
    return dict(json.loads(capsys.readouterr().out))


def test_sweep_json(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(
        capsys,
        [
            "agent",
            "sweep",
            "--param",
            "frequency",
            "--from",
            "500",
            "--to",
            "2 kHz",
            "--num",
            "4",
            "--json",
        ],
    )
    assert list(out) == [
        "param",
        "unit",
        "values",
        "forward_velocity",
        "angular_velocity",
        "velocity_unit",
        "angular_velocity_unit",
    ]
    assert out["param"] == "frequency" and out["unit"] == "Hz"
    assert out["values"] == pytest.approx([500.0, 1000.0, 1500.0, 2000.0])
    assert out["velocity_unit"] == "m/s" and out["angular_velocity_unit"] == "rad/s"
    assert len(out["forward_velocity"]) == 4 and all(v > 0 for v in out["forward_velocity"])


def test_sweep_duty_and_irradiance_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(
            [
                "agent",
                "sweep",
                EXAMPLE,
                "--param",
                "duty",
                "--from",
                "0.3",
                "--to",
                "0.7",
                "--num",
                "3",
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "duty" in text and "forward [um/s]" in text and "largest forward velocity" in text
    out = _json(
        capsys,
        [
            "agent",
            "sweep",
            "--param",
            "irradiance",
            "--from",
            "0.2",
            "--to",
            "0.8 W/mm^2",
            "--num",
            "2",
            "--symmetric",
            "--json",
        ],
    )
    assert out["unit"] == "W/mm^2" and out["values"] == pytest.approx([0.2, 0.8])
    assert out["angular_velocity"] == [0.0, 0.0]


def test_sweep_dynamic_model(capsys: pytest.CaptureFixture[str]) -> None:
    qs = _json(
        capsys, ["agent", "sweep", "--from", "1 kHz", "--to", "1.2 kHz", "--num", "2", "--json"]
    )
    dyn = _json(
        capsys,
        [
            "agent",
            "sweep",
            "--from",
            "1 kHz",
            "--to",
            "1.2 kHz",
            "--num",
            "2",
            "--model",
            "dynamic",
            "--json",
        ],
    )
    assert dyn["forward_velocity"] == pytest.approx(qs["forward_velocity"], rel=0.05)


def test_crossover_json(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(capsys, ["agent", "crossover", "--json"])
    assert list(out) == ["crossover_frequency", "unit"] and out["unit"] == "Hz"
    assert 1100 < out["crossover_frequency"] < 1300


def test_peak_json(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(capsys, ["agent", "peak", "--json"])
    assert out["unit"] == "Hz" and 1000 <= out["peak_frequency"] <= 1250
    assert out["forward_velocity"] > 0 and out["velocity_unit"] == "m/s"


def test_crossover_symmetric_fails_cleanly(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["agent", "crossover", "--symmetric", "--from", "300", "--to", "3000"]) == 2
    err = capsys.readouterr().err
    assert (
        err.startswith(
            "premo: error: --from/--to: the angular velocity does not change sign in "
            "[300, 3000] Hz (a mirror-symmetric design never turns)"
        )
        and err.count("\n") == 1
    )


def test_simulate(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = _json(
        capsys,
        [
            "agent",
            "simulate",
            "--frequency",
            "1 kHz",
            "--duty",
            "0.5",
            "--irradiance",
            "0.4",
            "--duration",
            "2 ms",
            "--json",
        ],
    )
    assert out["frequency"] == pytest.approx(1000.0) and out["irradiance"] == pytest.approx(0.4)
    assert out["irradiance_unit"] == "W/mm^2"
    assert out["duration"] == pytest.approx(2e-3) and out["velocity_unit"] == "m/s"
    assert out["mean_forward_velocity"] > 0
    assert {e[1] for e in out["events"]} == {"left", "right"}
    assert any(e[2] == "foot slips" for e in out["events"])
    series = out["series"]
    assert len(series["time"]) == len(series["x"]) == len(series["force_left"])
    assert series["units"]["temperature"] == "K"
    plot = tmp_path / "sim.png"
    assert main(["agent", "simulate", "--duration", "4 ms", "--plot", str(plot)]) == 0
    assert "mean forward velocity" in capsys.readouterr().out
    assert plot.stat().st_size > 1000


def test_trajectory(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = _json(
        capsys,
        ["agent", "trajectory", "--frequency", "800", "1.6 kHz", "--duration", "10 s", "--json"],
    )
    paths = out["trajectories"]
    assert [p["frequency"] for p in paths] == pytest.approx([800.0, 1600.0])
    assert paths[0]["angular_velocity"] * paths[1]["angular_velocity"] < 0
    plot = tmp_path / "paths.png"
    assert main(["agent", "trajectory", "--frequency", "1000", "--plot", str(plot)]) == 0
    assert plot.stat().st_size > 1000


def test_fit_tau(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = _json(capsys, ["agent", "fit-tau", CSV, "--period", "1 s", "--json"])
    assert out["time_unit"] == "s" and out["tau_interval"][0] < 0.02 < out["tau_interval"][1]
    plot = tmp_path / "fit.png"
    assert main(["agent", "fit-tau", CSV, "--plot", str(plot)]) == 0
    assert "time constant tau" in capsys.readouterr().out and plot.stat().st_size > 1000


def test_sweep_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    plot = tmp_path / "sweep.png"
    assert main(["agent", "sweep", "--num", "5", "--plot", str(plot)]) == 0
    assert plot.stat().st_size > 1000
    plot2 = tmp_path / "cross.png"
    assert main(["agent", "crossover", "--plot", str(plot2)]) == 0
    assert plot2.stat().st_size > 1000


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["agent", "simulate", "--frequency", "2 kg"],
            "--frequency: expected a number or a quantity in units of Hz, got '2 kg'",
        ),
        (
            ["agent", "simulate", "--duty", "1.2"],
            "--duty: expected a fraction in (0, 1), got '1.2'",
        ),
        (["agent", "simulate", "--duration", "-1"], "--duration: expected a positive time"),
        (
            ["agent", "simulate", "--duration", "100 s"],
            "--duration: 50000 laser periods is too many",
        ),
        (["agent", "sweep", "--from", "2000", "--to", "1000"], "--from/--to: expected 0 < A < B"),
        (["agent", "sweep", "--num", "1"], "--num: expected at least 2 points, got 1"),
        (
            ["agent", "simulate", "nope.yaml"],
            "nope.yaml: (file): expected an existing agent file (not found)",
        ),
        (["agent", "fit-tau", "missing.csv"], "missing.csv: (file): a readable CSV file"),
        (
            ["agent", "fit-tau", CSV, "--period", "3 m"],
            "--period: expected a number or a quantity in units of s, got '3 m'",
        ),
    ],
)
def test_errors(capsys: pytest.CaptureFixture[str], argv: list[str], message: str) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"premo: error: {message}")
    assert "Traceback" not in err


def test_bad_agent_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    bad = tmp_path / "agent.yaml"
    bad.write_text(Path(EXAMPLE).read_text().replace("period: 2 ms", "period: 2"))
    assert main(["agent", "sweep", str(bad), "--num", "2"]) == 2
    assert (
        "agent.yaml: laser.period: expected a quantity with units of [time] stated "
        "explicitly" in capsys.readouterr().err
    )


def test_temperature_warning_on_stderr(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    hot = tmp_path / "hot.yaml"
    hot.write_text(
        Path(EXAMPLE).read_text().replace("max_temperature: 900 K", "max_temperature: 301 K")
    )
    assert main(["agent", "sweep", str(hot), "--num", "2", "--json"]) == 0
    captured = capsys.readouterr()
    json.loads(captured.out)
    assert "premo: warning: " in captured.err and "exceeds max_temperature 301 K" in captured.err


def test_interrupt_is_clean(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import premo.microagent.agent as agent_module

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(agent_module.Agent, "side_velocities", interrupted)
    assert main(["agent", "sweep", "--num", "3"]) == 130
    assert capsys.readouterr().err.strip() == "premo: interrupted"


def test_library_results_give_the_json_of_the_commands(
    capsys: pytest.CaptureFixture[str], default_agent: Any
) -> None:
    # a program that calls the library gets what the command prints, number for number
    from premo.microagent.agent import sweep, trajectories
    from premo.microagent.fit import fit_time_constant, read_deflection_csv

    sim = default_agent.simulate(2e-3)
    assert _json(capsys, ["agent", "simulate", "--duration", "2 ms", "--json"]) == json.loads(
        json.dumps(sim.to_dict())
    )
    values = np.linspace(0.1e6, 0.4e6, 3)
    result = sweep(default_agent, "irradiance", values)
    argv = ["agent", "sweep", "--param", "irradiance", "--from", "0.1", "--to", "0.4"]
    assert _json(capsys, [*argv, "--num", "3", "--json"]) == result.to_dict()
    assert result.to_dict()["unit"] == "W/mm^2"
    assert result.to_dict()["values"] == pytest.approx([0.1, 0.25, 0.4], rel=1e-12)
    paths = trajectories(default_agent, [900.0], 5.0)
    out = _json(capsys, ["agent", "trajectory", "--frequency", "900", "--duration", "5", "--json"])
    assert out["trajectories"] == [p.to_dict() for p in paths]
    fit = fit_time_constant(*read_deflection_csv(CSV))
    assert _json(capsys, ["agent", "fit-tau", CSV, "--json"]) == fit.to_dict()
    assert fit.to_dict()["points"] == read_deflection_csv(CSV)[0].size


def test_a_simulation_without_its_agent_has_no_json() -> None:
    from premo.microagent.results import Simulation

    one, two = np.zeros(1), np.zeros((1, 2))
    series = {"deflections": two, "forces": two, "dimple": two, "foot": two}
    sim = Simulation(
        times=one,
        temperatures=two,
        section_names=("a", "b"),
        torque=one,
        pose=np.zeros((1, 3)),
        laser=one,
        **series,
    )
    with pytest.raises(ValueError, match="needs the agent"):
        sim.to_dict()
