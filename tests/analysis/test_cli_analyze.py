"""``premo analyze``: the JSON contract, the human report, plots and bad input (exit 2)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import premo
from premo.cli.main import main
from premo.kinematics.model import bundled_model_path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TILT = str(EXAMPLES / "uncertain_axis_tilt.yaml")
PUMA = str(EXAMPLES / "puma560.yaml")


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, Any]:
    assert main(["analyze", *argv, "--json"]) == 0
    out = capsys.readouterr().out
    data: dict[str, Any] = json.loads(out)
    return data


def test_json_contract_without_monte_carlo(capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(capsys, "--split", "0")
    assert list(data) == ["model", "units", "results"]
    bundled = premo.load_model(bundled_model_path())
    assert data["model"] == bundled.model.name
    assert data["units"] == {"length": "mm", "angle": "deg"}
    (r,) = data["results"]
    assert list(r) == ["config", "method", "nominal", "bounds", "monte_carlo"]
    assert r["config"] == [0.0, 0.0, 0.0] and r["method"] == "auto"
    assert r["monte_carlo"] is None
    assert list(r["nominal"]) == ["transform"]
    assert np.shape(r["nominal"]["transform"]) == (4, 4)
    b = r["bounds"]
    assert list(b) == ["transform", "position", "orientation_error", "volume"]
    assert np.shape(b["transform"]["lo"]) == (4, 4) and np.shape(b["transform"]["hi"]) == (4, 4)
    assert list(b["orientation_error"]) == ["lo", "hi", "unit"]
    assert b["orientation_error"]["unit"] == "rad"
    lo, hi = np.array(b["position"]["lo"]), np.array(b["position"]["hi"])
    # the same numbers as the API, and within the thesis's eq. 5.5 bound
    api = bundled.bounds(None, method="auto")
    np.testing.assert_array_equal(lo, api.position.lo[0])
    np.testing.assert_array_equal(hi, api.position.hi[0])
    assert 2.53 <= lo[0] and hi[0] <= 5.12 and 1.79 <= lo[1] and hi[1] <= 4.44
    assert b["volume"] == pytest.approx(float(api.volume[0]))


def test_json_monte_carlo_block(capsys: pytest.CaptureFixture[str]) -> None:
    data = run_json(
        capsys, PUMA, "--config", "0,-pi/4,pi/2,0,0,0", "--config", "0,0,pi,0,0,0", "--mc", "300"
    )
    assert len(data["results"]) == 2
    first = data["results"][0]
    # the wrist centre of the issue
    t = np.array(first["nominal"]["transform"])
    assert t[1, 3] == pytest.approx(844.52 / np.sqrt(2)) and t[2, 3] == pytest.approx(
        885.18 / np.sqrt(2)
    )
    for r in data["results"]:
        mc = r["monte_carlo"]
        assert list(mc) == ["samples", "outside", "hull", "overestimation"]
        assert mc["samples"] >= 300 and mc["outside"] == 0
        lo, hi = np.array(mc["hull"]["lo"]), np.array(mc["hull"]["hi"])
        blo, bhi = np.array(r["bounds"]["position"]["lo"]), np.array(r["bounds"]["position"]["hi"])
        assert np.all(blo <= lo) and np.all(hi <= bhi)
        over = [v for v in mc["overestimation"] if v is not None]
        assert over and all(1.0 <= v < 1.05 for v in over)


def test_json_configs_with_units_and_subdivision(capsys: pytest.CaptureFixture[str]) -> None:
    plain = run_json(capsys, TILT, "--config", "90", "--method", "natural")
    split = run_json(
        capsys, TILT, "--config", "0.5 pi rad", "--method", "natural",
        "--subdivide", "theta.axis=4",
    )  # fmt: skip
    assert split["results"][0]["config"] == pytest.approx([90.0])
    w_plain = np.subtract(*[plain["results"][0]["bounds"]["position"][k] for k in ("hi", "lo")])
    w_split = np.subtract(*[split["results"][0]["bounds"]["position"][k] for k in ("hi", "lo")])
    assert np.all(w_split <= w_plain) and w_split[1] < 0.95 * w_plain[1]


def test_human_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", TILT, "--config", "30", "--mc", "200", "--split", "2"]) == 0
    out = capsys.readouterr().out
    assert "Guaranteed position bounds (unit)" in out
    assert "Guaranteed orientation error bounds (rad" in out
    assert "Monte Carlo check" in out and "outside" in out
    assert "Error sources, ranked" in out and "theta.axis" in out


def test_plot_writes_png(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "bounds.png"
    assert main(["analyze", TILT, "--mc", "200", "--split", "2", "--plot", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"figure written to {path}" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["nope.yaml"], r"nope\.yaml: \(file\): expected an existing model file \(not found\)"),
        ([TILT, "--config", "10,20"], r"--config '10,20': model .* needs 1 comma-separated"),
        (["--config", "1,2"], r"needs 3 comma-separated joint values \(x, y, theta\), got 2"),
        ([TILT, "--config", "10 mm"], r"--config '10 mm': joint 'theta': an angle"),
        ([TILT, "--subdivide", "nope=3"], r"unknown parameter 'nope'; parameters are: theta"),
        ([TILT, "--subdivide", "theta.axis"], r"--subdivide 'theta.axis': expected NAME=K"),
        ([TILT, "--subdivide", "theta.axis=x"], r"K must be a whole number, got 'x'"),
        ([TILT, "--method", "magic"], r"unknown method 'magic'; choose one of auto, natural"),
        ([TILT, "--mc", "0"], r"--mc N must be >= 1, got 0"),
        ([TILT, "--mc", "many"], r"--mc N must be a whole number, got 'many'"),
    ],
)
def test_bad_input_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    assert main(["analyze", *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("premo: error: ")
    assert re.search(message, lines[0]), lines[0]


def test_large_monte_carlo_keeps_stdout_json(capsys: pytest.CaptureFixture[str]) -> None:
    # more samples than one batch: streamed in batches, the progress bar (if any) on stderr
    data = run_json(capsys, TILT, "--config", "40", "--mc", "25000")
    mc = data["results"][0]["monte_carlo"]
    assert mc["samples"] >= 25000 and mc["outside"] == 0


def test_ctrl_c_exits_cleanly(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import premo.analysis.montecarlo as montecarlo

    def interrupted(*args: Any, **kwargs: Any) -> Any:
        raise KeyboardInterrupt

    monkeypatch.setattr(montecarlo, "check_bounds", interrupted)
    assert main(["analyze", TILT, "--mc", "10"]) == 130
    captured = capsys.readouterr()
    assert captured.err.strip() == "premo: interrupted"
    assert "Traceback" not in captured.err
