"""Quasi-static driving of the magnetic agent: lag, loss, the largest speed, snaps."""

from __future__ import annotations

import numpy as np
import pytest

from premo.errors import PremoError
from premo.microagent.magnetic import ForceMap, MagneticSetup, equilibria
from premo.microagent.magnetic_drive import figure8, largest_speed, simulate, timed


@pytest.fixture(scope="module")
def maps() -> dict[str, ForceMap]:
    return {a: ForceMap.build(MagneticSetup(arrangement=a)) for a in ("vertical", "horizontal")}


def _radial(fmap: ForceMap) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r = np.linspace(0.0, 2.5e-3, 2501)
    p = np.column_stack([r, np.zeros_like(r)])
    return r, np.hypot(*fmap.lateral(p).T), fmap.normal(p)


def test_straight_line_speed_limit(maps: dict[str, ForceMap]) -> None:
    """On a straight line the agent keeps up while some lag d gives (F(d) - mu_k N(d)) / c
    at least the driver's speed: the largest speed is the maximum of that over d."""
    fmap = maps["vertical"]
    s = fmap.setup
    _, lateral, normal = _radial(fmap)
    limit = float(np.max((lateral - s.friction_kinetic * normal) / s.drag))
    line = np.column_stack([np.linspace(0.0, 60e-3, 300), np.zeros(300)])
    found = largest_speed(fmap, line)
    assert found is not None
    assert found == pytest.approx(limit, rel=0.05)


def test_slow_figure8_stays_in_the_dead_zone(maps: dict[str, ForceMap]) -> None:
    """Slowly the agent never trails further than where the pull beats static friction."""
    fmap = maps["vertical"]
    s = fmap.setup
    r, lateral, normal = _radial(fmap)
    dead_zone = float(r[np.argmax(lateral > s.friction_static * normal)])
    path = figure8()
    drive = simulate(fmap, timed(path, 1e-3), path)
    assert drive.followed
    assert 0.5 * dead_zone < drive.error.max() <= dead_zone + s.agent_side / 10


def test_too_fast_is_lost_not_an_error(maps: dict[str, ForceMap]) -> None:
    fmap = maps["vertical"]
    path = figure8()
    times = timed(path, 5.0)
    drive = simulate(fmap, times, path)
    assert not drive.followed
    assert drive.lost_at is not None and 0.0 < drive.lost_at < times[-1]
    assert drive.to_dict()["lost_at_s"] == drive.lost_at


def test_horizontal_figure8_snaps_between_the_minima(maps: dict[str, ForceMap]) -> None:
    fmap = maps["horizontal"]
    minima = equilibria(fmap)
    gap = float(np.hypot(*(minima[0] - minima[1])))
    path = figure8()
    drive = simulate(fmap, timed(path, 1e-3), path)
    assert drive.followed
    assert drive.jumps and all(j["from"] != j["to"] for j in drive.jumps)
    assert max(j["travel_m"] for j in drive.jumps) > 0.5 * gap


def test_vertical_theta_does_nothing(maps: dict[str, ForceMap]) -> None:
    fmap = maps["vertical"]
    turn = np.linspace(0.0, 2 * np.pi, 100)
    drive = simulate(fmap, turn, np.zeros((100, 2)), turn)
    assert np.abs(drive.agent).max() < 1e-6 and not drive.jumps


@pytest.mark.parametrize("speed", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_speed(speed: float) -> None:
    with pytest.raises(PremoError, match="speed"):
        timed(figure8(), speed)


def test_horizontal_theta_turns_the_agent(maps: dict[str, ForceMap]) -> None:
    """Turning the horizontal driver in place by a full turn carries the agent round with
    its minimum (lagging within the static-friction dead zone), at the minimum's distance
    from the axis; the vertical agent does not move (test above)."""
    fmap = maps["horizontal"]
    radius = float(np.hypot(*fmap.minima[0]))
    turn = np.linspace(0.0, 2 * np.pi, 400)
    drive = simulate(fmap, turn * 10.0, np.zeros((400, 2)), turn)
    assert drive.followed and not drive.jumps
    angle = np.unwrap(np.arctan2(drive.agent[:, 1], drive.agent[:, 0]))
    assert angle[-1] - angle[0] > 1.5 * np.pi
    # stiction makes it lag the driver, by less than a quarter turn
    assert (turn - (angle - angle[0])).max() < np.pi / 2
    assert np.hypot(*drive.agent.T).min() > 0.5 * radius
