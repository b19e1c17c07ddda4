"""Planner and course geometry: arc-straight-arc words end at their goal, gates count only
passages in their direction, course files refuse what they cannot mean."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.errors import ModelError
from premo.microagent.course import Gate, course_from_dict, load_course
from premo.microagent.plan import csc_words

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "courses"

coordinate = st.floats(-5e-3, 5e-3)
heading = st.floats(-math.pi, math.pi)
radius = st.floats(1e-4, 3e-3)


@settings(max_examples=60, deadline=None)
@given(coordinate, coordinate, heading, coordinate, coordinate, heading, radius, radius)
def test_every_word_ends_at_the_goal_pose(
    x0: float, y0: float, p0: float, x1: float, y1: float, p1: float, r_left: float, r_right: float
) -> None:
    words = csc_words((x0, y0, p0), (x1, y1, p1), {1: r_left, -1: r_right})
    # left-straight-left and right-straight-right exist between any two poses
    assert len(words) >= 2
    for word in words:
        assert all(p.length >= 0 for p in word)
        x, y, psi = word[-1].end()
        assert math.hypot(x - x1, y - y1) < 1e-9
        assert abs(math.remainder(psi - p1, 2 * math.pi)) < 1e-9
        # the sampled path is continuous: no step longer than the sampling step
        moving = [p.sample(1e-5) for p in word if p.length > 0]
        if not moving:  # the goal is the start: nothing to travel
            continue
        samples = np.concatenate(moving)
        steps = np.hypot(*np.diff(samples[:, :2], axis=0).T)
        assert steps.max(initial=0.0) <= 1e-5 * (1 + 1e-9)


def test_a_one_sided_agent_gets_left_words_only() -> None:
    words = csc_words((0.0, 0.0, 0.0), (1e-3, -1e-3, -math.pi / 2), {1: 2e-4})
    assert len(words) == 1 and [p.turn for p in words[0]] == [1, 0, 1]
    # a right turn of 90 degrees made by turning left: 270 degrees of left arcs, plus
    # whole turns (here one, to reach a goal behind the first circle)
    turned = sum(p.length / p.radius for p in words[0] if p.turn)
    assert turned % (2 * math.pi) == pytest.approx(1.5 * math.pi)
    assert turned > 0


@settings(max_examples=60, deadline=None)
@given(st.floats(-1.0, 1.0), st.floats(0.05, 0.95), st.floats(0.01, 0.5))
def test_a_gate_counts_a_passage_in_its_direction_only(
    angle: float, where: float, depth: float
) -> None:
    gate = Gate("g", left=(0.0, 0.0), right=(1.0, 0.0))  # passed northwards (+y)
    assert gate.heading == pytest.approx(math.pi / 2)
    dx = math.tan(angle) * depth
    before, after = (where - dx, -depth), (where + dx, depth)
    assert gate.crossed(*before, *after)
    assert not gate.crossed(*after, *before)
    # beside the posts it does not count
    assert not gate.crossed(before[0] + 2.0, before[1], after[0] + 2.0, after[1])


def test_the_bundled_courses_read() -> None:
    eight = load_course(EXAMPLES / "nist_figure8.yaml")
    assert [g.name for g in eight.gates] == ["1", "2", "3", "4"]
    assert eight.width == pytest.approx(6e-3) and eight.height == pytest.approx(5e-3)
    # gates wider than a 500 um agent (thesis app. E), inside the field
    assert all(g.width > 500e-6 for g in eight.gates)
    slalom = load_course(EXAMPLES / "slalom.yaml")
    assert len(slalom.gates) == 4 and slalom.start == pytest.approx((0.5e-3, 1.8e-3, 0.0))


def _course(**changes: object) -> dict[str, object]:
    data: dict[str, object] = {
        "field": {"width": "4 mm", "height": "3 mm"},
        "start": {"x": "1 mm", "y": "1 mm", "heading": "0 deg"},
        "gates": [{"name": "a", "left": ["2 mm", "2 mm"], "right": ["2 mm", "1 mm"]}],
    }
    data.update(changes)
    return data


@pytest.mark.parametrize(
    ("changes", "field", "words"),
    [
        ({"feild": {}}, "feild", "did you mean 'field'"),
        ({"start": {"x": "9 mm", "y": "1 mm", "heading": "0 deg"}}, "start", "inside the field"),
        ({"start": {"x": "1 mm", "y": "1 mm"}}, "start.heading", "missing"),
        ({"field": {"width": "4 mm", "height": "-3 mm"}}, "field.height", "positive"),
        ({"field": {"width": "4 kg", "height": "3 mm"}}, "field.width", "length"),
        ({"field": {"width": 4, "height": "3 mm"}}, "field.width", "stated explicitly"),
        ({"gates": []}, "gates", "at least one gate"),
        (
            {"gates": [{"name": "a", "left": ["2 mm", "5 mm"], "right": ["2 mm", "1 mm"]}]},
            "gates[0].left",
            "inside the field",
        ),
        (
            {"gates": [{"name": "a", "left": ["2 mm", "1 mm"], "right": ["2 mm", "1 mm"]}]},
            "gates[0]",
            "distinct posts",
        ),
        (
            {"gates": [{"name": "a", "left": ["2 mm", "2 mm"], "rigth": ["2 mm", "1 mm"]}]},
            "gates[0].rigth",
            "did you mean 'right'",
        ),
        ({"time_limit": "nan s"}, "time_limit", "finite"),
    ],
)
def test_bad_course_files_name_the_field(
    changes: dict[str, object], field: str, words: str
) -> None:
    with pytest.raises(ModelError) as err:
        course_from_dict(_course(**changes), "c.yaml")
    assert err.value.field == field and words in str(err.value)


def test_a_goal_at_the_start_pose_is_reached_by_every_same_turn_word() -> None:
    pose = (1e-3, -2e-3, 0.7)
    words = csc_words(pose, pose, {1: 5e-4, -1: 8e-4})
    turns = sorted((w[0].turn, w[2].turn) for w in words)
    # left-straight-left and right-straight-right share one circle: nothing to travel
    assert (-1, -1) in turns and (1, 1) in turns
    for word in words:
        x, y, psi = word[-1].end()
        assert math.hypot(x - pose[0], y - pose[1]) < 1e-12
        assert abs(math.remainder(psi - pose[2], 2 * math.pi)) < 1e-12
        if word[0].turn == word[2].turn:
            assert sum(p.length for p in word) == 0.0
