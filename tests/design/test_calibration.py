"""premo calibrate: set-membership calibration on synthetic data from a known true vector
(soundness, shrinkage, outliers), closed forms on a one-joint toy, the CSV reader, least
squares, the calibrated model file and the command line."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from premo.cli.main import main
from premo.design.calibration import CalibrationProblem, hull_relaxed
from premo.design.calibration_data import (
    Measurements,
    read_measurements,
    simulate,
    write_measurements,
)
from premo.design.calibration_ls import least_squares_fit
from premo.design.calibration_model import calibrated_model
from premo.design.calibration_pave import pave_pair
from premo.design.calibration_run import calibrate
from premo.errors import ModelError, PremoError
from premo.kinematics.chain import Chain, load_model
from premo.kinematics.model import load_model_spec

TOY: dict[str, Any] = {
    "name": "one joint",
    "units": {"length": "mm", "angle": "rad"},
    "joints": [{"name": "t", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]}],
    "tool": {"point": [1, 0, 0], "point_tol": [0.1, 0, 0]},
}


def _toy_data(theta: float, x: float, e: float) -> Measurements:
    q = np.array([[theta]])
    y = np.array([[x, 0.0, 0.0]])
    return Measurements(q, q.copy(), q.copy(), y - e, y + e, y, (2,))


def test_one_joint_at_zero_is_the_measured_interval() -> None:
    """theta = 0: x = L, so L lies in [x - e, x + e] (within the prior [0.9, 1.1])."""
    chain = Chain(load_model_spec(TOY))
    problem = CalibrationProblem(chain)
    assert problem.names == ("tool.point.x",)
    res = calibrate(problem, _toy_data(0.0, 1.02, 0.01))
    assert res.box.lo[0] <= 1.01 <= res.box.lo[0] + 1e-12
    assert res.box.hi[0] - 1e-12 <= 1.03 <= res.box.hi[0]


def test_one_joint_at_sixty_degrees() -> None:
    """theta = pi/3: L cos(theta) in [x - e, x + e] gives L in [(x - e), (x + e)] / cos;
    a loose y (+- 1) does not bind."""
    chain = Chain(load_model_spec(TOY))
    problem = CalibrationProblem(chain)
    theta = np.pi / 3
    lo_x, hi_x = 1.05 * np.cos(theta) - 0.002, 1.05 * np.cos(theta) + 0.002
    q = np.array([[theta]])
    y = np.array([[1.05 * np.cos(theta), 1.05 * np.sin(theta), 0.0]])
    e = np.array([[0.002, 1.0, 0.0]])
    data = Measurements(q, q.copy(), q.copy(), y - e, y + e, y, (2,))
    res = calibrate(problem, data)
    assert res.consistent
    assert res.box.lo[0] <= lo_x / np.cos(theta) <= res.box.lo[0] + 1e-9
    assert res.box.hi[0] - 1e-9 <= hi_x / np.cos(theta) <= res.box.hi[0]


def test_one_joint_outside_the_prior_is_inconsistent() -> None:
    chain = Chain(load_model_spec(TOY))
    res = calibrate(CalibrationProblem(chain), _toy_data(0.0, 1.2, 0.01))
    assert not res.consistent and res.conflict == (0,)


def test_one_joint_least_squares_is_the_mean() -> None:
    """Measurements of L at theta = 0: least squares gives their mean (to 1e-7: the faint
    pull to the nominal that pins unseen directions moves it by about 1e-9)."""
    chain = Chain(load_model_spec(TOY))
    problem = CalibrationProblem(chain)
    xs = np.array([1.01, 1.03, 1.02, 1.00])
    q = np.zeros((4, 1))
    y = np.stack([xs, np.zeros(4), np.zeros(4)], axis=-1)
    data = Measurements(q, q.copy(), q.copy(), y - 0.02, y + 0.02, y, (2, 3, 4, 5))
    est, sigma = least_squares_fit(problem, data)
    assert est[0] == pytest.approx(xs.mean(), abs=1e-7)
    # 12 residuals (x, y, z of 4 poses; y and z are exact), one parameter: s^2 = RSS / 11
    rss = float(np.sum((xs - xs.mean()) ** 2))
    assert sigma[0] == pytest.approx(np.sqrt(rss / 11 / 4), rel=1e-4)


def _planar(n: int, lengths: list[float], tol: float) -> dict[str, object]:
    joints = []
    x = 0.0
    for i in range(n):
        joints.append(
            {
                "name": f"j{i}",
                "type": "revolute",
                "axis": [0, 0, 1],
                "axis_tol": 0.002,
                "point": [x, 0, 0],
                "point_tol": [tol, tol, 0],
            }
        )
        x += lengths[i]
    return {
        "name": "planar",
        "units": {"length": "mm", "angle": "rad"},
        "joints": joints,
        "tool": {"point": [x, 0, 0.5], "point_tol": [tol, tol, 0]},
    }


def _true_vector(problem: CalibrationProblem, rng: np.random.Generator) -> np.ndarray:
    chain = problem.chain
    p = chain.nominal_parameters
    free = list(problem.layout.free)
    p[free] = problem.prior.lo[: problem.nf] + (
        problem.prior.hi[: problem.nf] - problem.prior.lo[: problem.nf]
    ) * rng.random(problem.nf)
    for axis in problem.layout.axes:
        p[list(axis)] /= np.linalg.norm(p[list(axis)])
    return p


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(1, 3),
    lengths=st.lists(st.floats(20, 200), min_size=3, max_size=3),
    tol=st.floats(0.05, 1.0),
    noise=st.floats(1e-4, 0.05),
    seed=st.integers(0, 2**32 - 1),
)
def test_true_vector_always_inside(
    n: int, lengths: list[float], tol: float, noise: float, seed: int
) -> None:
    """Soundness: random chains, a random true vector in the priors, encoder and sensor
    errors drawn within their stated bounds; the true vector lies in the result."""
    rng = np.random.default_rng(seed)
    chain = Chain(load_model_spec(_planar(n, lengths, tol)))
    problem = CalibrationProblem(chain)
    true = _true_vector(problem, rng)
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (6, n)), 1e-5, noise, rng)
    res = calibrate(problem, data, max_sweeps=6, polish=1)
    assert res.consistent
    t = true[list(problem.layout.free)]
    assert np.all((res.box.lo <= t) & (t <= res.box.hi))


def test_result_shrinks_as_measurements_are_added() -> None:
    rng = np.random.default_rng(7)
    chain = Chain(load_model_spec(_planar(2, [100.0, 80.0, 0.0], 0.5)))
    problem = CalibrationProblem(chain)
    true = _true_vector(problem, rng)
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (16, 2)), 1e-6, 0.005, rng)
    widths = []
    for m in (3, 6, 16):
        res = calibrate(problem, data.subset(list(range(m))), polish=0)
        t = true[list(problem.layout.free)]
        assert np.all((res.box.lo <= t) & (t <= res.box.hi))
        widths.append(float(np.sum(res.shrink())))
    assert widths == sorted(widths, reverse=True)
    assert widths[-1] < 0.5 * widths[0]


def test_planted_outlier_is_found() -> None:
    """One measurement moved 1 mm (the sensor bound is 5 um): the data are inconsistent,
    the conflicting set holds it; with q = 1 the true vector is inside again."""
    rng = np.random.default_rng(3)
    chain = Chain(load_model_spec(_planar(2, [100.0, 80.0, 0.0], 0.5)))
    problem = CalibrationProblem(chain)
    true = _true_vector(problem, rng)
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (7, 2)), 1e-6, 0.005, rng)
    data.y_lo[4, 0] += 1.0
    data.y_hi[4, 0] += 1.0
    res = calibrate(problem, data)
    assert not res.consistent
    assert 4 in res.conflict
    relaxed = calibrate(problem, data, q=1)
    t = true[list(problem.layout.free)]
    assert relaxed.consistent
    assert np.all((relaxed.box.lo <= t) & (t <= relaxed.box.hi))
    # a measurement flagged is proven an outlier: never a good one
    assert set(relaxed.extra["outliers"]) <= {data.rows[4]}


def test_pair_paving_holds_the_true_pair() -> None:
    """The pair's not-excluded boxes hold the true pair, and the paving cuts some away."""
    rng = np.random.default_rng(5)
    chain = Chain(load_model_spec(_planar(2, [100.0, 80.0, 0.0], 0.5)))
    problem = CalibrationProblem(chain)
    true = _true_vector(problem, rng)
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (8, 2)), 1e-6, 0.005, rng)
    res = calibrate(problem, data, polish=1)
    pair = ("j1.point.x", "tool.point.y")
    paving = pave_pair(problem, data, res.box, pair, max_boxes=400)
    i, j = (problem.names.index(n) for n in pair)
    _, covered = paving.contains_points(
        true[[problem.layout.free[i], problem.layout.free[j]]][None]
    )
    assert covered[0]
    assert paving.outer > 0 and paving.n_inner == 0


def test_relaxed_hull_by_counting() -> None:
    """The hull of the points in all but q of the intervals, against a dense grid."""
    rng = np.random.default_rng(0)
    lo = rng.uniform(0, 1, (7, 1))
    hi = lo + rng.uniform(0, 1, (7, 1))
    grid = np.linspace(-0.1, 2.1, 20001)
    for q in range(4):
        cover = np.sum((lo <= grid[None, :]) & (grid[None, :] <= hi), axis=0)
        ok = grid[cover >= 7 - q]
        a, b = hull_relaxed(lo, hi, q)
        if ok.size:
            assert a[0] <= ok.min() and b[0] >= ok.max()
            assert ok.min() - a[0] < 2e-4 and b[0] - ok.max() < 2e-4


# ---------------------------------------------------------------------- files, CLI
def _files(tmp_path: Path, outlier: bool = False) -> tuple[Path, Path, np.ndarray, list[int]]:
    rng = np.random.default_rng(11)
    model = tmp_path / "planar.yaml"
    import yaml

    model.write_text(yaml.safe_dump(_planar(2, [100.0, 80.0, 0.0], 0.5)), encoding="utf-8")
    chain = load_model(model)
    problem = CalibrationProblem(chain)
    true = _true_vector(problem, rng)
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (8, 2)), 1e-6, 0.005, rng)
    if outlier:
        data.y[2, 1] += 2.0
    csv = tmp_path / "m.csv"
    write_measurements(csv, chain.model, data, np.array([1e-6, 0.005]))
    return model, csv, true, list(problem.layout.free)


def test_file_round_trip_holds_the_truth(tmp_path: Path) -> None:
    model, csv, true, free = _files(tmp_path)
    chain = load_model(model)
    data = read_measurements(csv, chain.model)
    assert len(data) == 8 and data.rows[0] == 2
    res = calibrate(CalibrationProblem(chain), data)
    assert np.all((res.box.lo <= true[free]) & (true[free] <= res.box.hi))


def test_cli_json_and_calibrated_model(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model, csv, true, free = _files(tmp_path)
    out = tmp_path / "cal.yaml"
    args = [str(model), str(csv), "-o", str(out), "--json"]
    assert main(["calibrate", *args]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["consistent"] and payload["measurements"] == 8
    assert payload["least_squares"]["in_guaranteed_set"] in (
        "not excluded",
        "outside the guaranteed box",
        "proven inconsistent",
    )
    # analyze and design read the calibrated file; its boxes hold the true vector
    cal = load_model(out)
    assert np.all((cal.lo[free] <= true[free]) & (true[free] <= cal.hi[free]))
    before = load_model(model)
    assert np.sum(cal.hi[free] - cal.lo[free]) < np.sum(before.hi[free] - before.lo[free])
    spec = calibrated_model(
        CalibrationProblem(before, ["j1.point"]), before.parameter_box()[[3, 4, 5]]
    )
    assert spec["joints"][1]["point_tol"] == [0, 0, 0]


def test_cli_inconsistent_names_the_rows(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    model, csv, _, _ = _files(tmp_path, outlier=True)
    assert main(["calibrate", str(model), str(csv)]) == 0
    text = capsys.readouterr().out
    assert "inconsistent" in text
    assert "4" in text.split("conflicting measurements (file lines):")[1].split("\n")[0]


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda t: t.replace("x [mm]", "x [deg]"), "header.x: expected a unit of length"),
        (lambda t: t.replace("j0_tol [rad],", ""), "expected a column 'j0_tol [unit]'"),
        (lambda t: t.replace("x [mm]", "xx [mm]"), "NAME one of"),
        (lambda t: t.replace(",0.005000000000000001", ",nan", 1), "expected a finite number"),
        (lambda t: t.replace(",1.0000000000000002e-06", ",-1e-6", 1), "a tolerance >= 0"),
    ],
)
def test_bad_measurement_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: object, message: str
) -> None:
    model, csv, _, _ = _files(tmp_path)
    text = csv.read_text()
    new = edit(text)  # type: ignore[operator]
    assert new != text
    csv.write_text(new)
    assert main(["calibrate", str(model), str(csv)]) == 2
    err = capsys.readouterr().err
    assert message in err and str(csv) in err and len(err.strip().splitlines()) == 1


def test_binary_file_and_bad_options(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model, csv, _, _ = _files(tmp_path)
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\x00\x01\x02")
    assert main(["calibrate", str(model), str(binary)]) == 2
    assert "binary" in capsys.readouterr().err
    for opts, msg in (
        (["--outliers", "-1"], "--outliers"),
        (["--eps", "2"], "--eps"),
        (["--free", "j0.point.z"], "j0.point.z has no tolerance"),
        (["--free", "j1.axis.x"], "as a whole"),
        (["--pave", "j1.point.x"], "--pave"),
    ):
        assert main(["calibrate", str(model), str(csv), *opts]) == 2
        err = capsys.readouterr().err
        assert msg in err and len(err.strip().splitlines()) == 1, (opts, err)
    with pytest.raises(ModelError):
        read_measurements(tmp_path / "missing.csv", load_model(model).model)


def test_temperature_is_calibrated_and_written_back(tmp_path: Path) -> None:
    """examples/puma560_thermal.yaml: the shared temperature is the one free parameter;
    the true deviation lies in its contracted interval, which -o writes back as the
    thermal section's temperature range."""
    root = Path(__file__).resolve().parents[2]
    chain = load_model(root / "examples" / "puma560_thermal.yaml")
    problem = CalibrationProblem(chain)
    assert problem.names == ("dT",)
    rng = np.random.default_rng(1)
    true = chain.nominal_parameters
    true[chain.names.index("dT")] = 3.2
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (6, 6)), 1e-7, 0.001, rng)
    res = calibrate(problem, data, polish=1)
    assert res.box.lo[0] <= 3.2 <= res.box.hi[0] and res.box.hi[0] - res.box.lo[0] < 0.5
    assert res.units == ("K",)
    from premo.design.calibration_model import write_calibrated_model

    out = tmp_path / "t.yaml"
    write_calibrated_model(problem, res.box, str(out), "sim")
    back = load_model(out)
    i = back.names.index("dT")
    assert back.lo[i] <= res.box.lo[0] and res.box.hi[0] <= back.hi[i]
    assert back.hi[i] - back.lo[i] < (res.box.hi[0] - res.box.lo[0]) + 1e-9


def test_orientations_are_sound_and_narrow_the_joint_offset(tmp_path: Path) -> None:
    """A joint offset seen only through the tool's orientation (the tool on the axis): the
    point says nothing, the measured yaw within 1 mrad pins the offset; the true offset is
    inside, and the file round trip keeps it."""
    spec = {
        "name": "offset",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [
            {"name": "t", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0],
             "value_tol": "20 mrad"}
        ],
        "tool": {"point": [0, 0, 50]},
    }  # fmt: skip
    chain = Chain(load_model_spec(spec))
    problem = CalibrationProblem(chain)
    assert problem.names == ("t.value",)
    rng = np.random.default_rng(4)
    true = chain.nominal_parameters
    true[chain.names.index("t.value")] = 0.0123
    data = simulate(chain, true, rng.uniform(-3, 3, (5, 1)), 1e-6, 0.001, rng, angle_tol=1e-3)
    res = calibrate(problem, data)
    assert res.box.lo[0] <= 0.0123 <= res.box.hi[0]
    # 2 sin(0.5 mrad) per entry: the offset to within about +- 1.4 mrad
    assert res.box.hi[0] - res.box.lo[0] < 3e-3
    blind = calibrate(problem, Measurements(*[getattr(data, f) for f in ("q_lo", "q_hi", "q",
                      "y_lo", "y_hi", "y", "rows")]))  # fmt: skip
    assert blind.box.hi[0] - blind.box.lo[0] > 0.039
    model = tmp_path / "m.yaml"
    import yaml

    model.write_text(yaml.safe_dump(spec), encoding="utf-8")
    csv = tmp_path / "m.csv"
    write_measurements(csv, chain.model, data, np.array([1e-6, 0.001, 1e-3]))
    back = read_measurements(csv, load_model(model).model)
    assert back.r_lo is not None
    again = calibrate(CalibrationProblem(load_model(model)), back)
    assert again.box.lo[0] <= 0.0123 <= again.box.hi[0]


def test_per_pose_errors_stay_nuisance() -> None:
    """A controller's tracking error differs from pose to pose: two measurements at the same
    command, the joint off by +t and by -t, are consistent only when that error is a nuisance
    per measurement (a shared value explains one of them, not both); the true length stays
    inside, and freeing the tracking error by name is refused."""
    spec = {**TOY, "joints": [{**TOY["joints"][0], "tracking_tol": 0.05}]}
    chain = Chain(load_model_spec(spec))
    problem = CalibrationProblem(chain)
    assert problem.names == ("tool.point.x",)
    length, command = 1.05, np.pi / 4
    true = np.array([command + 0.05, command - 0.05])
    y = length * np.stack([np.cos(true), np.sin(true), 0 * true], -1)
    q = np.full((2, 1), command)
    data = Measurements(q, q.copy(), q.copy(), y - 1e-6, y + 1e-6, y, (2, 3))
    res = calibrate(problem, data)
    assert res.consistent
    assert res.box.lo[0] <= length <= res.box.hi[0]
    with pytest.raises(PremoError, match="another value at every pose"):
        CalibrationProblem(chain, ["t.tracking"])


def test_support_without_a_proof_keeps_the_box() -> None:
    """HiGHS calls x in [0.5, 0.6] and x in [0.7, 0.8] infeasible, and the Farkas check
    proves it; where such a proof failed, the support fell back on leftover memory. Without
    a proof it is the box's own bound, never narrower."""
    from premo.design.calibration_lp import LinearSystem
    from premo.interval import Interval

    class Unproven(LinearSystem):
        def infeasible(self, d: Interval | None = None) -> bool:
            return False

    rows = (np.array([[[1.0], [1.0]]]), Interval(np.array([[0.5, 0.7]]), np.array([[0.6, 0.8]])))
    box = Interval(np.array([-1.0]), np.array([1.0]))
    assert LinearSystem(*rows, np.zeros(1), box).infeasible()
    h = Unproven(*rows, np.zeros(1), box).support(np.array([[1.0], [-1.0]]))
    assert h[0] >= 1.0 and h[1] >= 1.0
