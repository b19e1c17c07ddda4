"""``premo model from-urdf`` / ``to-urdf`` on the command line: the files they write, their
JSON, and one line with exit status 2 for every bad URDF, tolerance file and option."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_errors import one_line_error as _error
from file_mutants import Schema, mutants

import premo
from premo.cli.main import main

REPO = Path(__file__).resolve().parents[2]
PLANAR = REPO / "tests" / "data" / "urdf" / "planar_arm.urdf"
SCARA = REPO / "examples" / "urdf" / "micro_scara.urdf"
SCARA_TOL = REPO / "examples" / "urdf" / "micro_scara_tolerances.yaml"


def test_from_urdf_writes_the_example_model(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "scara.yaml"
    argv = ["model", "from-urdf", str(SCARA), "--tip", "tool", "--tolerances", str(SCARA_TOL)]
    assert main([*argv, "-o", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert [j["name"] for j in report["joints"]] == [
        "shoulder",
        "elbow",
        "quill_joint",
        "wrist_joint",
    ]
    assert report["joints"][3]["urdf_type"] == "continuous"
    assert report["joints"][3]["limits"] is None
    assert report["joints"][2]["limits"] == [0.0, 0.02]
    # the bundled example is this command's output (regenerate it with the command above)
    shipped = premo.load_model(str(REPO / "examples" / "urdf" / "micro_scara.yaml"))
    written = premo.load_model(str(out))
    np.testing.assert_array_equal(shipped.lo, written.lo)
    np.testing.assert_array_equal(shipped.hi, written.hi)


def test_to_urdf_and_back_on_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    model = tmp_path / "m.yaml"
    urdf = tmp_path / "m.urdf"
    assert main(["model", "from-urdf", str(PLANAR), "--tip", "tool0", "-o", str(model)]) == 0
    assert main(["model", "to-urdf", str(model), "-o", str(urdf)]) == 0
    assert main(["model", "to-urdf", str(model)]) == 0
    out = capsys.readouterr().out
    assert "<robot" in out and "written to" in out
    back = tmp_path / "back.yaml"
    assert main(["model", "from-urdf", str(urdf), "--tip", "tool", "-o", str(back)]) == 0
    q = np.random.default_rng(0).uniform(-1.5, 1.5, (20, 2))
    np.testing.assert_allclose(
        premo.load_model(str(model)).forward(q), premo.load_model(str(back)).forward(q), atol=1e-15
    )


def _bad_urdf(tmp_path: Path, old: str, new: str) -> str:
    text = PLANAR.read_text()
    assert old in text
    path = tmp_path / "bad.urdf"
    path.write_text(text.replace(old, new, 1))
    return str(path)


LOOP = (
    '<joint name="tool_joint" type="fixed">',
    '<joint name="back" type="fixed"><parent link="tool0"/><child link="mount"/></joint>\n'
    '  <joint name="tool_joint" type="fixed">',
)


@pytest.mark.parametrize(
    ("edit", "tip", "message"),
    [
        (LOOP, "tool0", "joint 'back': a tree: link 'mount' is already the child of joint"),
        (("", ""), "tool9", "--tip tool9: a link of the robot (base_link, mount,"),
        (('<axis xyz="0 0 1"/>', ""), "tool0", "joint 'shoulder' <axis>: an <axis xyz="),
        (('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'), "tool0", "a non-zero direction"),
        (('<axis xyz="0 0 1"/>', '<axis xyz="0 nan 1"/>'), "tool0", "3 finite numbers"),
        (("</robot>", "</robt>"), "tool0", "well-formed XML"),
        (('type="continuous"', 'type="floating"'), "tool0", "a one-parameter joint"),
        (
            ('type="continuous"', 'type="hinge"'),
            "tool0",
            "revolute, continuous, prismatic or fixed",
        ),
        (('lower="-1.5" upper="1.5"', 'lower="1.5" upper="-1.5"'), "tool0", "lower <= upper"),
        (('<child link="forearm"/>', '<child link="forarm"/>'), "tool0", "no link 'forarm'"),
        (('<robot name="planar_arm">', "<robo>"), "tool0", "well-formed XML"),
        (('<robot name="planar_arm">', "<robot>"), "tool0", "<robot> (line 5): a name attribute"),
        (
            (
                '<link name="camera"/>',
                '<link name="camera"><visual><geometry><box size="1 x"/>'
                "</geometry></visual></link>",
            ),
            "tool0",
            "(file): a URDF that yourdfpy can read",
        ),
    ],
)
def test_bad_urdf_is_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    edit: tuple[str, str],
    tip: str,
    message: str,
) -> None:
    path = _bad_urdf(tmp_path, *edit)
    line = _error(capsys, ["model", "from-urdf", path, "--tip", tip])
    assert message in line
    assert path in line


def test_bad_files_and_options_are_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    binary = tmp_path / "robot.urdf"
    binary.write_bytes(b"\x00\x01\x02<robot>")
    assert "well-formed XML" in _error(capsys, ["model", "from-urdf", str(binary), "--tip", "a"])
    missing = str(tmp_path / "none.urdf")
    assert "an existing URDF file" in _error(capsys, ["model", "from-urdf", missing, "--tip", "a"])
    line = _error(capsys, ["model", "from-urdf", str(PLANAR), "--tip", "tool0", "--base", "camera"])
    assert "--base camera: an ancestor of the tip link 'tool0'" in line
    unwritable = str(tmp_path / "no" / "m.yaml")
    line = _error(capsys, ["model", "from-urdf", str(PLANAR), "--tip", "tool0", "-o", unwritable])
    assert line.startswith(f"premo: error: -o {unwritable!r}: expected a writable file")
    model = tmp_path / "m.yaml"
    assert main(["model", "from-urdf", str(PLANAR), "--tip", "tool0", "-o", str(model)]) == 0
    assert "--perturbed: expected one of sample, corner" in _error(
        capsys, ["model", "to-urdf", str(model), "--perturbed", "worst"]
    )
    assert "--seed: expected a whole number" in _error(
        capsys, ["model", "to-urdf", str(model), "--perturbed", "sample", "--seed", "x"]
    )
    assert "--config: only with --perturbed corner" in _error(
        capsys, ["model", "to-urdf", str(model), "--config", "0,0"]
    )
    assert "joint 'elbow'" in _error(
        capsys, ["model", "to-urdf", str(model), "--perturbed", "corner", "--config", "0,x"]
    )
    corner = ["model", "to-urdf", str(model), "--perturbed", "corner", "--config", "0.1,90 deg"]
    assert main([*corner, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["perturbed"] == "corner"
    tol = tmp_path / "tol.yaml"
    tol.write_text("joints:\n  - {type: revolute, value_tol: 0.01}\n")
    line = _error(
        capsys, ["model", "from-urdf", str(PLANAR), "--tip", "tool0", "--tolerances", str(tol)]
    )
    assert f"{tol}: joints[0].value_tol: an angle with its unit" in line


def test_sub_base_gives_the_chain_from_there(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["model", "from-urdf", str(PLANAR), "--tip", "tool0", "--base", "upper_arm", "--json"])
        == 0
    )
    report = json.loads(capsys.readouterr().out)
    assert [j["name"] for j in report["joints"]] == ["elbow"]
    model = premo.load_model(__import__("yaml").safe_load(report["model"]))
    # elbow axis through (0.3, 0, 0) of upper_arm's frame, tool 0.25 m further on
    np.testing.assert_allclose(model.model.joints[0].point.nominal, [0.3, 0, 0], atol=1e-15)


#: the tolerance file format (premo/kinematics/urdf_tolerances.py): the selectors are
#: strings; every other key may go (a rule then loses a field, the file a section), so a
#: deletion may leave the file valid or not, and is checked for a clean outcome only
TOLERANCES = Schema(
    kind="tolerances",
    strings=("joints[*].name", "joints[*].type", "joints[*].glob"),
    optional=(
        "joints",
        "tool",
        "tool.point_tol",
        "joints[*].value_tol",
        "joints[*].axis_tol",
        "joints[*].point_tol",
    ),
    frozen=("joints[*].name", "joints[*].glob"),
    positive=lambda p: False,
    nonzero=lambda p: False,
)


def test_mutated_tolerance_files_are_one_line(tmp_path: Path) -> None:
    import contextlib
    import io
    import random

    rng = random.Random(20261216)
    stream = mutants(TOLERANCES, SCARA_TOL.read_bytes(), rng)
    for k in range(60):
        mutant = next(stream)
        path = tmp_path / f"tol{k}.yaml"
        path.write_bytes(mutant.data)
        err = io.StringIO()
        argv = ["model", "from-urdf", str(SCARA), "--tip", "tool", "--tolerances", str(path)]
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            status = main([*argv, "-o", str(tmp_path / "m.yaml")])
        lines = err.getvalue().strip().splitlines()
        loose = mutant.valid or mutant.what.startswith("delete")
        assert status in ((0, 2) if loose else (2,)), mutant.what
        if status == 2:
            assert len(lines) == 1 and str(path) in lines[0], (mutant.what, lines)
            assert "Traceback" not in err.getvalue()
