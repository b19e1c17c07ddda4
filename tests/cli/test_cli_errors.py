"""Input a user can type never gives a traceback (issue 8, item 2).

``--plot`` paths checked before any work (and a late write failure keeps the report),
binary data files, numbers that overflow, infeasible and unconstrained encoder designs, and
numpy warnings that must not reach stderr.
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

import pytest

from premo.cli.main import main
from premo.cli.plotfile import plot_formats

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PUMA = str(EXAMPLES / "puma560.yaml")
SIVIA = str(EXAMPLES / "two_link_sivia.yaml")
PPR = str(EXAMPLES / "ppr_stage.yaml")
CSV = str(EXAMPLES / "agents" / "tip_deflection.csv")
ONE_PUMA_CONFIG = ["--config", "0,-pi/4,pi/2,0,0,0"]

#: every command that takes --plot, each with arguments that make it quick
PLOT_COMMANDS = {
    "analyze": ["analyze", PUMA, *ONE_PUMA_CONFIG, "--split", "1"],
    "design resolution": [
        *("design", "resolution", PUMA, "--accuracy", "100 um", "--joints", "theta1"),
        *ONE_PUMA_CONFIG,
    ],
    "design tolerances": [
        *("design", "tolerances", PPR, "--target", "30 um", "--parameters", "dvx,dvy"),
    ],
    "design inverse": [
        *("design", "inverse", SIVIA, "--unknowns", "theta1=0:1.6,theta2=-1.6:1.6"),
        *("--target", "x=1.39:1.41,y=1.19:1.21", "--eps", "0.2"),
    ],
    "agent simulate": ["agent", "simulate", "--duration", "1 ms"],
    "agent sweep": ["agent", "sweep", "--num", "3"],
    "agent crossover": ["agent", "crossover"],
    "agent peak": ["agent", "peak"],
    "agent trajectory": ["agent", "trajectory", "--frequency", "1000", "--duration", "1 s"],
    "agent fit-tau": ["agent", "fit-tau", CSV],
}


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, list[str]]:
    """Exit status, stdout and the stderr lines of ``premo argv``; a RuntimeWarning fails."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err.splitlines()


def one_error(rc: int, err: list[str], *fragments: str) -> None:
    assert rc == 2, err
    assert len(err) == 1, err
    assert err[0].startswith("premo: error: ")
    for f in fragments:
        assert f in err[0], err[0]


# ----------------------------------------------------------------------------- --plot
@pytest.mark.parametrize("command", list(PLOT_COMMANDS))
def test_plot_into_a_missing_folder_is_refused_before_any_work(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "no such folder" / "figure.png"
    rc, out, err = run(capsys, *PLOT_COMMANDS[command], "--plot", str(target))
    one_error(rc, err, "--plot", "does not exist")
    assert out == ""  # refused before the work: no report was printed
    assert not target.parent.exists()


@pytest.mark.parametrize("command", ["analyze", "design inverse", "agent fit-tau"])
@pytest.mark.parametrize("name", ["figure.foo", "figure", "figure.png.txt", " "])
def test_plot_with_an_extension_matplotlib_cannot_write(
    command: str, name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    os.chdir(tmp_path)
    rc, out, err = run(capsys, *PLOT_COMMANDS[command], "--plot", name)
    if name.strip():
        one_error(rc, err, "--plot", "expected a file name ending in one of", ".png", ".pdf")
    else:
        one_error(rc, err, "--plot", "expected a file name")
    assert out == "" and list(tmp_path.iterdir()) == []


def test_plot_formats_are_the_ones_matplotlib_writes() -> None:
    formats = plot_formats()
    assert {"png", "pdf", "svg"} <= set(formats)
    assert "foo" not in formats and "" not in formats


@pytest.mark.parametrize("kind", ["folder", "under a file"])
def test_plot_path_that_is_a_folder_or_below_a_file(
    kind: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if kind == "folder":
        (tmp_path / "x.png").mkdir()
        target, message = tmp_path / "x.png", "got a folder"
    else:
        (tmp_path / "notes.txt").write_text("text")
        target, message = tmp_path / "notes.txt" / "x.png", "is not a folder"
    rc, out, err = run(capsys, *PLOT_COMMANDS["agent fit-tau"], "--plot", str(target))
    one_error(rc, err, "--plot", message)
    assert out == ""


def test_plot_into_a_read_only_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        # root writes anywhere: then the figure must simply be written
        writable = os.access(folder, os.W_OK)
        rc, out, err = run(capsys, *PLOT_COMMANDS["agent fit-tau"], "--plot", str(folder / "f.png"))
    finally:
        folder.chmod(0o700)
    if writable:
        assert rc == 0 and (folder / "f.png").is_file()
    else:
        one_error(rc, err, "--plot", "permission denied")
        assert out == ""


@pytest.mark.parametrize("command", ["analyze", "design resolution", "agent simulate"])
@pytest.mark.parametrize("as_json", [False, True])
def test_a_late_plot_failure_keeps_the_report(
    command: str, as_json: bool, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # a writable-looking file on a full device: only writing the figure fails
    full = tmp_path / "full.png"
    full.symlink_to("/dev/full")
    argv = [*PLOT_COMMANDS[command], "--plot", str(full)] + (["--json"] if as_json else [])
    rc, out, err = run(capsys, *argv)
    one_error(rc, err, "--plot", "could not be written", "No space left on device")
    assert out.strip()
    if as_json:
        json.loads(out)
    else:
        assert "figure written" not in out


def test_plot_is_written_after_the_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "fit.svg"
    rc, out, err = run(capsys, *PLOT_COMMANDS["agent fit-tau"], "--plot", str(target))
    assert rc == 0 and err == []
    assert out.rstrip().endswith(f"figure written to {target}")
    assert target.read_bytes().startswith(b"<?xml")


# ----------------------------------------------------------------------------- binary files
BINARY = b"\x00\xff\xfe\x01PK\x03\x04\x89PNG\r\n"


@pytest.mark.parametrize(
    "argv", [["agent", "simulate", "{f}"], ["agent", "fit-tau", "{f}"], ["model", "check", "{f}"]]
)
@pytest.mark.parametrize("data", [BINARY, "température: 300 K\n".encode("latin-1")])
def test_binary_or_non_utf8_file(
    argv: list[str], data: bytes, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "input.bin"
    path.write_bytes(data)
    rc, out, err = run(capsys, *(a.replace("{f}", str(path)) for a in argv))
    one_error(rc, err, str(path))
    assert out == ""


# ----------------------------------------------------------------------------- overflow
@pytest.mark.parametrize("value", ["2**99999", "10**400 * 10**400", "1e999", "-1e999 mm"])
@pytest.mark.parametrize("command", [["model", "check"], ["analyze"]])
def test_a_number_that_overflows_in_a_model_field(
    value: str, command: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = Path(PUMA).read_text(encoding="utf-8")
    path = tmp_path / "overflow.yaml"
    path.write_text(text.replace("point: [-149.09, 0, 0]", f'point: ["{value}", 0, 0]'))
    rc, _, err = run(capsys, *command, str(path))
    one_error(rc, err, str(path), "joints[1].point")


# ----------------------------------------------------------------------------- resolution
def resolution_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    rc, out, err = run(capsys, "design", "resolution", *argv, "--json")
    assert rc == 0 and err == []
    data: dict = json.loads(out)
    return data


@pytest.mark.parametrize(
    "argv",
    [
        # theta2 and theta3 keep their +/- 0.0873 mrad (83 um at the wrist)
        [PUMA, "--accuracy", "1 um", "--joints", "theta1", *ONE_PUMA_CONFIG],
        [str(EXAMPLES / "microassembly_5dof.yaml"), "--accuracy", "1 nm"],
        [str(EXAMPLES / "fixture_stackup.yaml"), "--accuracy", "1 um"],
    ],
)
def test_infeasible_accuracy_is_an_answer(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    data = resolution_json(capsys, *argv)
    assert data["feasible"] is False
    bad = [row for row in data["results"] if not row["feasible"]]
    assert bad
    for row in data["results"]:
        assert row["committed_error"] == pytest.approx(row["budget_used"] * data["accuracy"])
        assert (row["budget_used"] > 1) == (not row["feasible"])
    for row in bad:
        assert all(v is None for v in row["tolerance"].values())
        assert all(v is None for v in row["counts_per_revolution"].values())
    rc, out, err = run(capsys, "design", "resolution", *argv)
    assert rc == 0 and err == []
    note = [ln for ln in out.splitlines() if ln.startswith("infeasible at")]
    assert len(note) == 1 and "%" in note[0] and "no encoder meets this accuracy" in note[0]


def test_infeasible_note_reports_the_budget_used(capsys: pytest.CaptureFixture[str]) -> None:
    data = resolution_json(
        capsys, PUMA, "--accuracy", "1 um", "--joints", "theta1", *ONE_PUMA_CONFIG
    )
    used = data["results"][0]["budget_used"]
    # joints 2 and 3 at +/- 0.0873 mrad, 432 mm and 433 mm from the wrist: about 83 um
    assert 70 < used < 90
    _, out, _ = run(
        capsys,
        "design",
        "resolution",
        PUMA,
        "--accuracy",
        "1 um",
        "--joints",
        "theta1",
        *ONE_PUMA_CONFIG,
    )
    assert f"{100 * used:.4g} % of the +/- 0.001 mm budget" in " ".join(out.split())


def test_unconstrained_joint_is_not_one_count_per_revolution(
    capsys: pytest.CaptureFixture[str],
) -> None:
    data = resolution_json(
        capsys, PUMA, "--accuracy", "100 um", "--joints", "theta4", *ONE_PUMA_CONFIG
    )
    (row,) = data["results"]
    assert data["feasible"] is True and row["unconstrained"] == ["theta4"]
    assert row["tolerance"] == {"theta4": None}
    assert row["counts_per_revolution"] == {"theta4": None}
    every = resolution_json(capsys, PUMA, "--accuracy", "100 um", *ONE_PUMA_CONFIG)
    (row,) = every["results"]
    assert row["unconstrained"] == ["theta4", "theta5", "theta6"]
    counts = row["counts_per_revolution"]
    assert counts["theta1"] == counts["theta2"] == counts["theta3"] > 1000
    _, out, _ = run(capsys, "design", "resolution", PUMA, "--accuracy", "100 um", *ONE_PUMA_CONFIG)
    assert "unconstrained: theta4, theta5, theta6 do not move the tool" in " ".join(out.split())


# ----------------------------------------------------------------------------- warnings
def test_sensitivity_of_a_huge_screw_motion_warns_nothing(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # the position box is ~1e200 wide: its volume is inf, which is the answer, not a warning
    rc, out, err = run(
        capsys, "analyze", str(EXAMPLES / "screw_joint.yaml"), "--config", "1e200", "--mc", "50"
    )
    assert rc == 0 and err == []
    assert "Error sources, ranked" in out


# ----------------------------------------------------------------------------- extremes
RES = ["design", "resolution", PUMA, "--accuracy"]
TOL = ["design", "tolerances", PPR, "--target"]


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        ([*RES, "0.1", "--weights", "theta1=inf", *ONE_PUMA_CONFIG], ("--weights", "finite")),
        ([*RES, "0.1", "--weights", "theta1=1e400", *ONE_PUMA_CONFIG], ("--weights", "finite")),
        ([*RES, "0.1", "--config-box", "theta1=0:"], ("--config-box theta1", "a number")),
        ([*RES, "0.1", "--config-box", "theta1=0:nan"], ("--config-box theta1", "finite")),
        ([*TOL, "30 um", "--parameters", "dvx,dq", "--cost", "dvx=inf"], ("--cost", "finite")),
    ],
)
def test_non_finite_option_values_are_refused(
    argv: list[str], fragments: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    rc, out, err = run(capsys, *argv)
    one_error(rc, err, *fragments)
    assert out == ""


@pytest.mark.parametrize(
    "argv",
    [
        [*RES, "0.1", "--weights", "theta1=1e308", *ONE_PUMA_CONFIG],
        [*RES, "1e-320", "--joints", "theta1", *ONE_PUMA_CONFIG],
        [*TOL, "1e-320", "--parameters", "dvx,dq"],
        [*TOL, "30 um", "--parameters", "dvx,dq", "--cost", "dvx=1e308"],
        [
            *("design", "inverse", SIVIA, "--unknowns", "theta1=0:1e308,theta2=-1:1"),
            *("--target", "x=1.39:1.41,y=1.19:1.21", "--eps", "0.05", "--max-boxes", "500"),
        ],
    ],
)
@pytest.mark.parametrize("as_json", [False, True])
def test_extreme_but_finite_values_answer_without_warnings(
    argv: list[str], as_json: bool, capsys: pytest.CaptureFixture[str]
) -> None:
    # RuntimeWarnings are errors in run(): an overflow that is the answer (an infinite
    # volume, a share of a subnormal budget) must be computed as such, not warned about
    rc, out, err = run(capsys, *argv, *(["--json"] if as_json else []))
    assert rc == 0, err
    assert not [ln for ln in err if "Warning" in ln]
    if as_json:
        json.loads(out)  # strict JSON: no Infinity or NaN


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["agent", "simulate", "--frequency", "1e-320", "--duration", "1 ms"], "--frequency"),
        (["agent", "sweep", "--from", "1e-320", "--num", "3"], "--from"),
        (["agent", "peak", "--from", "1e-320"], "--from"),
        (["agent", "trajectory", "--frequency", "1e-320", "--duration", "1 s"], "--frequency"),
    ],
)
def test_a_frequency_without_a_finite_period(
    argv: list[str], option: str, capsys: pytest.CaptureFixture[str]
) -> None:
    rc, out, err = run(capsys, *argv)
    one_error(rc, err, option, "period 1/f is finite")
    assert out == ""


def test_a_drive_far_faster_than_the_time_constants(capsys: pytest.CaptureFixture[str]) -> None:
    # the beams then see the mean power: no gait (velocity 0), no NaN from the thermal
    # fixed point escaping from the contact solver
    rc, out, err = run(
        capsys, "agent", "trajectory", "--frequency", "1e308", "--duration", "1 s", "--json"
    )
    assert rc == 0 and err == []
    (path,) = json.loads(out)["trajectories"]
    assert path["forward_velocity"] == 0.0 and path["angular_velocity"] == 0.0
    rc, out, err = run(
        capsys, "agent", "sweep", "--from", "1e3", "--to", "1e300", "--num", "3", "--log", "--json"
    )
    assert rc == 0 and err == []
    sweep = json.loads(out)
    assert sweep["forward_velocity"][0] > 0 and sweep["forward_velocity"][1:] == [0.0, 0.0]
    # far above the crossover (1.2 kHz) the angular velocity keeps one sign: an answer
    rc, out, err = run(capsys, "agent", "crossover", "--from", "1e5", "--to", "1e30")
    one_error(rc, err, "--from/--to", "does not change sign")
