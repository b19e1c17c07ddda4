"""``premo agent tracking``: the shipped synthetic log, --json, --plot, one-line refusals."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from premo.cli.main import main

LOG = str(
    Path(__file__).resolve().parents[2] / "examples" / "agents" / "vibration_log_synthetic.csv"
)
HEADER = "time [s],x [um],y [um],theta [deg],frequency [Hz]\n"


def test_synthetic_example_peaks(capsys: pytest.CaptureFixture[str]) -> None:
    # examples/agents/make_vibration_log.py put resonances at 3700 Hz and 10300 Hz, 200 um/s of
    # translation and 20 deg/s of rotation at the first, 40 um/s and 60 deg/s at the second
    assert main(["agent", "tracking", LOG, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["segments"]) == 70
    speed = [p for p in out["speed_peaks"] if p["distinct"]]
    rot = [p for p in out["rotation_peaks"] if p["distinct"]]
    assert [p["frequency"] for p in speed] == [3700.0, 10300.0]
    assert [p["frequency"] for p in rot] == [10300.0, 3700.0]
    # true values at the peaks (every bump plus the 5 um/s floor), within 4 standard errors
    for peak, true in ((speed[0], 205.15e-6), (speed[1], 45.2e-6)):
        value, low, high = peak["value"]
        assert abs(value - true) < 2 * (high - low)
    assert rot[0]["value"][0] == pytest.approx(math.radians(60.04), rel=0.02)
    assert out["units"]["angular_velocity"] == "rad/s"


def test_text_report_and_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "tracking.png"
    assert main(["agent", "tracking", LOG, "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "speed peaks: 3700 Hz" in out
    assert "|omega| peaks: 10300 Hz" in out
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (
            "time [s],x [um],y [um],theta [deg]\n0,0,0,0\n",
            "header: expected a column 'frequency [unit]'",
        ),
        (
            HEADER + "0,0,0,0,100\n0.2,0,0,0,100\n0.1,0,0,0,100\n",
            "row 4.time: expected time to increase strictly, got 0.1 after 0.2",
        ),
        (HEADER + "0,0,0,0,100\n", "rows: expected at least 3 data rows"),
    ],
)
def test_bad_logs_exit_2_with_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, content: str, message: str
) -> None:
    path = tmp_path / "log.csv"
    path.write_text(content)
    assert main(["agent", "tracking", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"premo: error: {path}: {message}")
    assert err.count("\n") == 1


def test_binary_and_options(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "clip.avi"
    path.write_bytes(b"RIFF\0\0\0\0AVI ")
    assert main(["agent", "tracking", str(path)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    for option, value, words in (
        ("--level", "1.5", "--level: expected a confidence level in (0, 1)"),
        ("--min-frames", "2", "--min-frames: expected an integer of at least 3"),
    ):
        assert main(["agent", "tracking", LOG, option, value]) == 2
        assert capsys.readouterr().err.startswith(f"premo: error: {words}")


def test_vibration_sweep_peaks_at_the_leg_modes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from premo.actuator.generators import serpentine
    from premo.actuator.modes import modes
    from premo.actuator.netlist import load_netlist

    # the leg's modes computed here directly; the sweep must report them and peak at them
    expect = modes(load_netlist(serpentine()), count=2).frequencies
    png = tmp_path / "sweep.png"
    argv = ["agent", "vibration", "sweep", "--from", "15 kHz", "--to", "40 kHz", "--num", "101"]
    assert main([*argv, "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["leg_modes"] == pytest.approx(list(expect), rel=1e-8)
    # the second leg is detuned by --mismatch (2 %): a peak lies between a mode and its
    # detuned copy, to within the 250 Hz grid
    step = 250.0
    for peak, f in zip(sorted(out["speed_peaks"][:2]), expect, strict=True):
        assert f - step <= peak <= 1.02 * f + step
    assert max(abs(w) for w in out["omega"]) > 0  # the detuned second leg turns the agent
    assert png.stat().st_size > 10_000


def test_vibration_sweep_reads_a_log_and_refuses_bad_options(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["agent", "vibration", "sweep", "--data", LOG, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["speed_peaks"][0]["frequency"] == 3700.0
    for extra, words in (
        (["--from", "5 kHz", "--to", "1 kHz"], "--from/--to: expected 0 < A < B"),
        (["--foot", "knee"], "--foot: expected a node of the serpentine leg, got 'knee'"),
        (["--radius", "3 s"], "--radius"),
        (["--damping", "nan"], "--damping: expected a ratio in (0, 1), got nan"),
        (["--damping", "1.5"], "--damping: expected a ratio in (0, 1)"),
        (["--coupling", "-1"], "--coupling: expected a finite number >= 0, got -1.0"),
        (["--friction", "inf"], "--friction: expected a positive finite number, got inf"),
        (["--acceleration", "-5"], "--acceleration: expected a positive value, got '-5'"),
    ):
        assert main(["agent", "vibration", "sweep", "--num", "3", *extra]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"premo: error: {words}")
        assert err.count("\n") == 1


def test_vibration_sweep_log_is_a_tracking_csv(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from premo.microagent.vibration_log import analyse_log, read_tracking_csv

    log = tmp_path / "sim.csv"
    argv = ["agent", "vibration", "sweep", "--from", "10 kHz", "--to", "30 kHz", "--num", "5"]
    assert main([*argv, "--acceleration", "20", "--log", str(log), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    back = read_tracking_csv(log)
    assert back.time.size == 5 * 60
    fit = analyse_log(back)
    for seg, omega in zip(fit.segments, out["omega"], strict=True):
        # a camera at 60 fps follows turning below half a turn per frame
        assert abs(omega) < math.pi * 60
        assert seg.omega.value == pytest.approx(omega, rel=1e-6, abs=1e-9)
    assert main([*argv, "--log", str(tmp_path / "no" / "x.csv")]) == 2
    assert "--log" in capsys.readouterr().err
