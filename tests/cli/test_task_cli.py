"""``premo task check`` and ``premo task tolerances``: JSON, figure, one-line refusals."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from premo.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PEG = EXAMPLES / "tasks" / "peg_in_hole.yaml"


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def test_check_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plot = tmp_path / "task.png"
    rc, out, err = _run(
        ["task", "check", str(PEG), "--json", "--mc", "200", "--plot", str(plot)], capsys
    )
    assert rc == 0, err
    data = json.loads(out)
    assert data["units"]["length"] == "mm" and data["units"]["angle"] == "mrad"
    steps = {s["name"]: s for s in data["steps"]}
    assert [s["operation"] for s in data["steps"]] == ["move", "pick", "move", "insert"]
    pick = steps["pick up"]
    assert pick["guaranteed"] is True and pick["mode"] == "open-loop"
    assert set(pick["margin"]) == {"x", "y"} and min(pick["margin"].values()) > 0
    assert pick["needed_tolerance"]["x"] <= 2 * pick["capture"]["x"]
    assert 0 <= pick["yield"] <= 1 and pick["dominant_source"]["name"]
    assert steps["move to pick"]["mode"] is None and steps["move to pick"]["yield"] is None
    assert plot.stat().st_size > 10_000


def test_tolerances_and_camera_task(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _run(["task", "tolerances", str(PEG), "--json"], capsys)
    assert rc == 0
    insert = json.loads(out)["steps"][3]
    assert insert["needed_tolerance"]["rx"] == pytest.approx(4.0, rel=0.01)  # mrad
    cam = EXAMPLES / "tasks" / "camera_insertion.yaml"
    rc, out, _ = _run(["task", "check", str(cam), "--mc", "100", "--seed", "4", "--json"], capsys)
    insert = json.loads(out)["steps"][1]
    assert rc == 0 and insert["mode"] == "closed-loop" and insert["guaranteed"] is False
    assert "guaranteed with the camera" in insert["reason"]
    rc, out, _ = _run(["task", "check", str(cam), "--mc", "100"], capsys)
    assert rc == 0 and "insert: open loop fails" in out


def _broken(tmp: Path, change: Any) -> Path:
    data = yaml.safe_load(PEG.read_text(encoding="utf-8"))
    data["model"] = str(EXAMPLES / "microassembly_5dof.yaml")
    change(data)
    path = tmp / "task.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _set(keys: list[Any], value: Any) -> Any:
    def change(data: Any) -> None:
        for k in keys[:-1]:
            data = data[k]
        data[keys[-1]] = value

    return change


BAD = [
    (_set(["model"], "no_such_model.yaml"), "model: an existing model file"),
    (_set(["steps", 1, "part"], "bolt"), "steps[1].part: a part of the task"),
    (
        _set(["parts", "hole", "capture", "clearance"], -0.01),
        "parts.hole.capture.clearance: a tolerance >= 0",
    ),
    (_set(["tool", "positon"], [0, 0, 0]), "tool.positon: unknown key 'positon'"),
    (_set(["steps", 3, "into"], "peg"), "steps[3].into: a part other than the one placed"),
    (_set(["parts", "hole", "capture"], None), "parts.hole.capture.type: one of hole, seat"),
    (_set(["steps", 1, "into"], "hole"), "steps[1].into: no target: a pick"),
    (_set(["steps", 0, "operation"], "grab"), "steps[0].operation: one of move"),
    (_set(["steps", 0, "config"], [10, 10]), "steps[0].config: 3 joint values"),
    (_set(["steps", 0, "config"], [10, "10 kg", 0]), "steps[0].config[1]: a length"),
    (_set(["parts", "peg", "link"], "stage9"), "parts.peg.link: base, tool or a joint"),
    (_set(["tool", "capture", "lateral"], float("nan")), "tool.capture.lateral: a finite"),
    (_set(["units", "length"], "furlong"), "units.length: one of"),
    (_set(["monte_carlo", "samples"], 0), "monte_carlo.samples: an integer >= 1"),
    (_set(["sensing"], {"camera": {"resolution": "4 um"}}), "sensing.camera.field_of_view"),
    (_set(["parts", "hole", "capture", "type"], "gripper"), "parts.hole.capture.type"),
]


@pytest.mark.parametrize(("change", "message"), BAD)
def test_bad_task_files_get_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], change: Any, message: str
) -> None:
    path = _broken(tmp_path, change)
    rc, out, err = _run(["task", "check", str(path), "--json"], capsys)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert str(path) in err and message in err, err


def test_yaml_on_key_and_bad_options(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # YAML 1.1 reads a bare 'on' as true: the key is refused, not silently dropped
    path = tmp_path / "task.yaml"
    path.write_text(
        PEG.read_text().replace("link: base", "on: base").replace("../", f"{EXAMPLES}/")
    )
    rc, _, err = _run(["task", "check", str(path)], capsys)
    assert rc == 2 and "tool: string keys" in err and err.count("\n") == 1
    for option, value in (("--mc", "0"), ("--mc", "many"), ("--seed", "-1")):
        rc, _, err = _run(["task", "check", str(PEG), option, value], capsys)
        assert rc == 2 and err.startswith(f"premo: error: {option}: expected an integer")
    rc, _, err = _run(["task", "check", str(PEG), "--plot", str(tmp_path / "no" / "x.png")], capsys)
    assert rc == 2 and "--plot" in err and err.count("\n") == 1
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"\x00\x01\x02")
    rc, _, err = _run(["task", "tolerances", str(binary)], capsys)
    assert rc == 2 and str(binary) in err and err.count("\n") == 1
