"""``premo report`` without a browser: its JSON is the other commands' JSON, the page is one
self-contained file, and bad options get one line and exit status 2."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from premo.cli.main import main

REPO = Path(__file__).resolve().parents[2]
PPR = str(REPO / "examples" / "ppr_stage.yaml")
PLATES = str(REPO / "examples" / "plate_stackup.yaml")


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    assert main([*argv, "--json"]) == 0
    out: dict = json.loads(capsys.readouterr().out)
    return out


def test_design_parts_are_the_design_commands(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    page = tmp_path / "ppr.html"
    got = _json(
        capsys,
        [
            "report",
            PPR,
            "-o",
            str(page),
            "--mc",
            "50",
            "--config",
            "200,400,45",
            "--config",
            "10,20,-30",
            "--resolution",
            "100 um",
            "--tolerances",
            "30 um",
            "--parameters",
            "x.value,theta.value",
        ],
    )
    res = _json(
        capsys,
        [
            "design",
            "resolution",
            PPR,
            "--accuracy",
            "100 um",
            "--config",
            "200,400,45",
            "--config",
            "10,20,-30",
        ],
    )
    tol = _json(
        capsys,
        [
            "design",
            "tolerances",
            PPR,
            "--target",
            "30 um",
            "--parameters",
            "x.value,theta.value",
            "--config",
            "200,400,45",
            "--config",
            "10,20,-30",
        ],
    )
    assert got["resolution"] == res
    assert got["tolerances"] == tol | {"target": 0.03}
    model = _json(capsys, ["model", "check", PPR])
    assert got["model"] == model
    text = page.read_text(encoding="utf-8")
    # self-contained: no script, style or image comes from elsewhere
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=", text)
    assert (
        json.loads(
            re.search(r'id="premo-data">(.*?)</script>', text, re.S).group(1).replace("<\\/", "</")
        )
        == got
    )


def test_a_model_of_plates_alone(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    got = _json(capsys, ["report", PLATES, "-o", str(tmp_path / "p.html"), "--mc", "100"])
    analyzed = _json(capsys, ["analyze", PLATES])
    for mine, theirs in zip(got["analysis"]["results"], analyzed["results"], strict=True):
        assert mine["bounds"] == theirs["bounds"]
        assert mine["monte_carlo"]["outside"] == 0


@pytest.mark.parametrize(
    ("options", "expected"),
    [
        (["-o", "r.png"], "-o 'r.png': expected a file name ending in .html"),
        (["-o", "no/such/r.html"], "the folder 'no/such' does not exist"),
        (["--mc", "0"], "--mc N must be >= 1"),
        (["--split", "x"], "--split K must be a whole number"),
        (["--method", "best"], "--method: unknown method 'best'"),
        (["--parameters", "x.value"], "--parameters: only with --tolerances TARGET"),
        (["--tolerances", "-3 um"], "--tolerances: expected a positive length"),
        (["--resolution", "3 kg"], "--resolution: expected"),
        (["--tolerances", "3 um", "--parameters", "nope"], "unknown parameter 'nope'"),
        (["--config", "1,2"], "needs 3 comma-separated joint values"),
    ],
)
def test_bad_options(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    options: list[str],
    expected: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    argv = ["report", PPR, "--mc", "10", "--split", "0"]
    if "-o" not in options:
        argv += ["-o", "r.html"]
    assert main([*argv, *options]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]
    assert expected in err[0], err[0]


def test_monte_carlo_ranges_are_those_of_the_samples(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """The page's sample ranges are the extremes of ``chain.monte_carlo`` (same seed)."""
    import numpy as np

    import premo

    got = _json(capsys, ["report", "-o", str(tmp_path / "r.html"), "--mc", "300", "--split", "0"])
    chain = premo.load_model(got["model"]["source"])
    configs = [r["config"] for r in got["analysis"]["results"]]
    mc = chain.monte_carlo(configs, samples=300)
    for i, entry in enumerate(got["analysis"]["results"]):
        ranges = entry["monte_carlo"]
        assert ranges["samples"] == mc.samples
        assert ranges["hull"]["lo"] == mc.positions[i].min(axis=0).tolist()
        assert ranges["hull"]["hi"] == mc.positions[i].max(axis=0).tolist()
        assert ranges["orientation_hull"]["lo"] == mc.orientation_errors[i].min(axis=0).tolist()
        assert ranges["orientation_hull"]["hi"] == mc.orientation_errors[i].max(axis=0).tolist()
        assert np.all(
            np.asarray(ranges["orientation_hull"]["hi"])
            <= entry["bounds"]["orientation_error"]["hi"]
        )
