"""The averaged model, the drive table and the closed loop on the bundled courses.

Expectations come from the agent itself (its periodic steady state through
:meth:`Agent.steady_velocity` and :meth:`Agent.simulate`), from closed forms and from the
course geometry, never from speeds of the bundled agent written down here.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from premo.errors import ModelError
from premo.microagent.agent import Agent
from premo.microagent.averaged import AveragedModel, accuracy
from premo.microagent.control import Camera, DriveTable
from premo.microagent.course import course_from_dict, load_course
from premo.microagent.course_run import CourseRun, plan_course, run_course

COURSES = Path(__file__).resolve().parents[2] / "examples" / "courses"


@pytest.fixture(scope="module")
def model(default_agent: Agent) -> AveragedModel:
    return AveragedModel.build(default_agent)


@pytest.fixture(scope="module")
def table(model: AveragedModel, default_agent: Agent) -> DriveTable:
    return DriveTable.build(model, default_agent)


@pytest.fixture(scope="module")
def figure8(model: AveragedModel, table: DriveTable, default_agent: Agent) -> CourseRun:
    course = load_course(COURSES / "nist_figure8.yaml")
    return run_course(model, course, Camera(), default_agent.model.track, seed=3, table=table)


def test_the_interpolation_goes_through_the_nodes(
    model: AveragedModel, default_agent: Agent
) -> None:
    for i, j, k in ((3, 0, 1), (12, 1, 2), (20, 0, 3)):
        f, d, g = model.frequencies[i], model.duties[j], model.irradiances[k]
        v, w = default_agent.with_drive(irradiance=g, frequency=f, duty=d).steady_velocity()
        vi, wi = model.velocities(f, d, g)
        assert float(vi) == pytest.approx(v, rel=1e-9, abs=1e-15)
        assert float(wi) == pytest.approx(w, rel=1e-9, abs=1e-15)


def test_the_lag_is_the_slowest_thermal_mode_and_its_step_integrates(
    model: AveragedModel, default_agent: Agent
) -> None:
    tau = model.time_constant
    assert tau == max(default_agent.network.time_constants)
    v, w, t = 3e-6, 2e-3, 7 * tau
    mean, heading = model.step_response(v, w, t)
    rise = quad(lambda s: 1.0 - math.exp(-s / tau), 0.0, t)[0]
    assert mean == pytest.approx(v * rise / t, rel=1e-12)
    assert heading == pytest.approx(w * rise, rel=1e-12)


def test_accuracy_after_twenty_periods(
    model: AveragedModel, table: DriveTable, default_agent: Agent
) -> None:
    """The drives the controller uses, against the full quasi-static time series."""
    turning = np.argsort(-np.abs(table.angular))[:3]
    straight = [int(np.argmin(np.abs(table.curvature)))]
    picks = [*turning.tolist(), *straight]
    drives = [(table.frequency[i], table.duty[i], table.irradiance[i]) for i in picks]
    track = default_agent.model.track
    beams = [default_agent.model.index(default_agent.model.actuator_left)]
    for point in accuracy(default_agent, model, drives, periods=20, exact=True):
        errors = point.errors()
        # after the step the agent has settled: the averaged values are its steady state
        assert errors["settled_velocity"] < 0.01 and errors["settled_heading"] < 0.01
        # right after switch-on the full model shifts the feet once, when the beams first
        # contract: the lag model misses that shift, which the actuator's stroke bounds
        driven = default_agent.with_drive(point.irradiance, point.frequency, point.duty)
        hottest = float(driven.network.steady_state(1.0)[beams].max())
        stroke = float(driven.walkers[0].chevron.deflection(hottest))
        window = point.periods / point.frequency
        shift = (point.step_velocity[0] - point.step_velocity[1]) * window
        assert abs(shift) <= stroke
        assert abs(point.step_heading[0] - point.step_heading[1]) <= 2 * stroke / track
    # away from the frequencies where the agent stops, interpolation alone is enough (the
    # turn rate compared with the largest at that duty and irradiance: it crosses zero)
    g, d = model.irradiances[1], model.duties[0]
    turn = float(np.abs(model.angular[:, 0, 1]).max())
    between = np.sqrt(model.frequencies[8:18:3] * model.frequencies[9:19:3])
    for point in accuracy(default_agent, model, [(f, d, g) for f in between], periods=20):
        assert point.errors()["settled_velocity"] < 0.02
        full, averaged = point.settled_heading
        assert abs(full - averaged) < 0.03 * turn * point.periods / point.frequency


def test_the_table_offers_forward_drives_only_sorted_by_curvature(table: DriveTable) -> None:
    assert table.size > 20
    assert np.all(table.forward > 0) and np.all(np.diff(table.curvature) > 0)
    assert np.allclose(table.curvature, table.angular / table.forward)
    for kappa in (-1e6, 0.0, 1e6):
        i = table.nearest(kappa)
        assert np.abs(table.curvature - kappa).min() == abs(table.curvature[i] - kappa)


def test_the_default_agent_completes_the_figure8_with_noise(figure8: CourseRun) -> None:
    run, course = figure8, figure8.course
    assert run.completed and run.reason is None
    assert [name for name, _ in run.gates] == [g.name for g in course.gates]
    times = [t for _, t in run.gates]
    assert times == sorted(times) and run.time == times[-1]
    assert run.plan is not None
    # the driven path follows the plan: within the gates' half width less half the agent
    slack = min(g.width for g in course.gates) / 2 - 150e-6
    assert 0 < run.max_cross_track_error < slack
    assert run.path_length == pytest.approx(run.plan.length, rel=0.02)
    # no faster than the fastest drive the agent has along the planned length
    assert run.time >= run.plan.length / float(run.table.forward.max())
    assert all(course.inside(x, y) for x, y, _ in run.poses)
    out = run.to_dict()
    assert set(out) == {
        *("completed", "reason", "time", "gates", "path_length", "max_cross_track_error"),
        *("drive", "units"),
    }


def test_runs_are_deterministic_under_a_seed(
    model: AveragedModel, table: DriveTable, default_agent: Agent
) -> None:
    course = load_course(COURSES / "slalom.yaml")
    track = default_agent.model.track

    def run(seed: int) -> CourseRun:
        return run_course(model, course, Camera(), track, seed=seed, time_limit=40.0, table=table)

    first, again, other = run(5), run(5), run(6)
    assert np.array_equal(first.poses, again.poses)
    assert np.array_equal(first.commands, again.commands)
    assert not np.array_equal(first.poses, other.poses)
    assert not first.completed and "time limit" in (first.reason or "")


def test_without_noise_the_seed_does_not_matter(
    model: AveragedModel, table: DriveTable, default_agent: Agent
) -> None:
    course = load_course(COURSES / "slalom.yaml")
    camera = Camera(pose_noise=0.0)
    runs = [
        run_course(model, course, camera, default_agent.model.track, seed, 60.0, table)
        for seed in (1, 2)
    ]
    assert np.array_equal(runs[0].poses, runs[1].poses)


def test_a_gate_against_the_wall_is_unreachable(table: DriveTable) -> None:
    data = {
        "field": {"width": "6 mm", "height": "5 mm"},
        "start": {"x": "3 mm", "y": "2.5 mm", "heading": "0 deg"},
        # passed eastwards 0.2 mm before the east wall: no room to turn after the gate
        "gates": [
            {"name": "g", "left": ["5.8 mm", "3 mm"], "right": ["5.8 mm", "2.4 mm"]},
            {"name": "h", "left": ["3 mm", "4 mm"], "right": ["3.6 mm", "4 mm"]},
        ],
    }
    with pytest.raises(ModelError) as err:
        plan_course(table, course_from_dict(data, "wall.yaml"), 150e-6)
    assert err.value.field == "gates[1]" and "unreachable" in str(err.value)


def test_the_course_figure_is_labelled_and_zoomed_to_the_field(figure8: CourseRun) -> None:
    from premo.viz.course import plot_course

    fig = plot_course(figure8, name="agent")
    field, timeline = fig.axes[0], fig.axes[1]
    assert field.get_xlabel() == "x [mm]" and field.get_ylabel() == "y [mm]"
    width, height = figure8.course.width * 1e3, figure8.course.height * 1e3
    lo, hi = field.get_xlim()
    assert lo < 0 < width < hi and hi - lo < 1.1 * width
    lo, hi = field.get_ylim()
    assert lo < 0 < height < hi and hi - lo < 1.1 * height
    assert "[Hz]" in timeline.get_ylabel() and timeline.get_xlabel() == "time [s]"
    assert any("[Hz]" in ax.get_ylabel() for ax in fig.axes[2:])  # the colour bar


def test_the_laser_acts_after_latency_and_switching_delay(
    model: AveragedModel, table: DriveTable, default_agent: Agent
) -> None:
    course = load_course(COURSES / "slalom.yaml")
    camera = Camera(latency=0.5, switching_delay=0.25)
    run = run_course(model, course, camera, default_agent.model.track, 0, 3.0, table)
    still = run.times < 0.75 - 1e-9
    # nothing moves the agent before the first command arrives: then it drives off
    assert np.all(run.poses[still] == np.array(course.start))
    assert np.hypot(*(run.poses[-1, :2] - run.poses[0, :2])) > 0
