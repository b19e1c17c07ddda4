"""Planar pose: differential-drive kinematics, trajectories, time series of the agent."""

from __future__ import annotations

import numpy as np
import pytest

from premo.microagent.agent import Agent, differential_drive, pose_from_tracks, trajectories


def test_pose_straight_and_turning() -> None:
    adv = np.linspace(0, 1e-3, 11)
    straight = pose_from_tracks(np.stack([adv, adv], axis=1), 3e-4)
    np.testing.assert_allclose(straight[:, 0], adv, atol=1e-18)
    np.testing.assert_allclose(straight[:, 1:], 0.0, atol=1e-18)
    # the right side runs twice as far: a circle of radius 1.5 track, turning left
    track = 3e-4
    c = np.stack([adv, 2 * adv], axis=1)
    pose = pose_from_tracks(c, track)
    radius = 0.5 * (1 + 2) / (2 - 1) * track
    centre = np.array([0.0, radius])
    np.testing.assert_allclose(np.hypot(*(pose[:, :2] - centre).T), radius, rtol=1e-12)
    np.testing.assert_allclose(pose[:, 2], adv / track, rtol=1e-12)


def test_differential_drive() -> None:
    v, w = differential_drive(1.0, 3.0, 2.0)
    assert (v, w) == (2.0, 1.0)


def test_trajectories_are_steady_arcs(default_agent: Agent) -> None:
    paths = trajectories(default_agent, [800.0, 1600.0], 100.0, num=50)
    for p in paths:
        v, w = p.forward_velocity, p.angular_velocity
        radius = v / w
        # a circle through the origin tangent to x, centred at (0, radius)
        np.testing.assert_allclose(
            np.hypot(p.poses[:, 0], p.poses[:, 1] - radius), abs(radius), rtol=1e-9
        )
        np.testing.assert_allclose(p.poses[:, 2], w * p.times, rtol=1e-12)
    # below the crossover it turns one way, above the other
    assert paths[0].angular_velocity * paths[1].angular_velocity < 0


def test_simulation_series(default_agent: Agent, symmetric_agent: Agent) -> None:
    agent = default_agent.with_drive(frequency=1000.0)
    sim = agent.simulate(3e-3, start="periodic")
    m = sim.times.size
    assert sim.temperatures.shape == (m, len(sim.section_names))
    assert sim.pose.shape == (m, 3) and sim.forces.shape == (m, 2)
    assert np.all(np.diff(sim.times) > 0)
    assert sim.times[-1] == pytest.approx(3e-3)
    # periodic start: advance over the last two periods matches the steady velocity
    v, _ = agent.steady_velocity()
    advance = 0.5 * (sim.dimple + sim.foot).mean(axis=1)
    i1 = int(np.searchsorted(sim.times, 1e-3 - 1e-12))
    assert (advance[-1] - advance[i1]) / 2e-3 == pytest.approx(v, rel=1e-6)
    # positions never decrease (no backward motion); laser flag alternates
    assert np.all(np.diff(sim.dimple, axis=0) >= -1e-18)
    assert set(np.unique(sim.laser)) == {0.0, 1.0}
    # contact states: the foot slips while heating, the dimple while cooling (fig. 7.29)
    assert sim.contacts.shape == (m, 2)
    heating = (sim.laser == 1.0) & (sim.contacts[:, 0] != 0)
    cooling = (sim.laser == 0.0) & (sim.contacts[:, 0] != 0)
    assert set(np.unique(sim.contacts[heating, 0])) == {1}
    assert set(np.unique(sim.contacts[cooling, 0])) == {2}
    # the positions move only while a contact slips
    still = sim.contacts[1:, 0] == 0
    moved = np.abs(np.diff(sim.dimple[:, 0] + sim.foot[:, 0]))
    assert np.all(moved[still & (sim.contacts[:-1, 0] == 0)] == 0.0)
    sym = symmetric_agent.with_drive(frequency=1000.0).simulate(2e-3)
    assert np.all(sym.pose[:, 2] == 0.0) and np.all(sym.pose[:, 1] == 0.0)
    assert np.all(sym.torque == 0.0)
    # the dynamic model gives the same kind of series
    dyn = agent.simulate(1e-3, model="dynamic", start="periodic")
    assert dyn.times.size == 33 and any("slips" in e[2] for e in dyn.events)
    dyn_advance = 0.5 * (dyn.dimple + dyn.foot).mean(axis=1)
    assert dyn_advance[-1] == pytest.approx(advance[i1], rel=0.1)
