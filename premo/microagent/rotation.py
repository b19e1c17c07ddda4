"""The heading by thesis eq. 7.21: the drive torque against the friction moment.

Reading ``rotation: eq7.21`` of the agent file. Instead of the kinematic heading ``(c_R -
c_L) / track`` of the two walkers, the agent turns as a rigid body about the vertical axis,

    I psi'' = (F_L - F_R) cos(beta1) (L_L + W_s / 2) - M_f,

where ``M_f`` is the Coulomb friction moment of the three contacts at the same lever: stuck
while ``|tau| <= mu_s N (L_L + W_s / 2)``, sliding against ``mu_d N (L_L + W_s / 2)``, with
``N`` the total normal load of the dimple and the feet and ``mu`` their load-weighted
friction coefficients. ``I`` lumps each walker's mass at half the track from the axis, ``I =
(m_L + m_R) (track / 2)^2``. The stick-slip of the yaw is located by the same event-driven
integrator as the walkers' (:func:`premo.microagent.contact.integrate_stick_slip`), driven by
the actuator forces of the time series (linear between samples).

With the tilt loading one contact and unloading the other by the same ``F sin(beta)``, the
total normal load does not depend on the actuator forces; each force is capped by its
walker's slip threshold, so ``|F_L - F_R|`` rarely reaches the friction moment and the agent
then does not turn at all (see ``docs/guide-agent-readings.md``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo.microagent.agentmodel import AgentModel
from premo.microagent.contact import integrate_stick_slip
from premo.microagent.walker import Walker

FloatArray = NDArray[np.float64]

__all__ = [
    "friction_moment",
    "heading",
    "moment_of_inertia",
    "pose_from_tracks",
    "pose_with_heading",
]


def moment_of_inertia(walkers: tuple[Walker, Walker], track: float) -> float:
    """``(m_L + m_R) (track / 2)^2``, kg m^2."""
    return float(sum(sum(w.masses) for w in walkers) * (0.5 * track) ** 2)


def friction_moment(model: AgentModel, walkers: tuple[Walker, Walker]) -> tuple[float, float]:
    """Static and kinetic friction moment (N m) of the three contacts at the eq. 7.21 lever."""
    lever = model.leg_length + 0.5 * model.shuttle_width
    static = kinetic = 0.0
    for w in walkers:
        for contact, load in zip((w.dimple, w.foot), w.loads, strict=True):
            static += contact.static_friction * load
            kinetic += contact.dynamic_friction * load
    return static * lever, kinetic * lever


def heading(
    model: AgentModel, walkers: tuple[Walker, Walker], times: FloatArray, forces: FloatArray
) -> FloatArray:
    """Heading (rad) at ``times`` (m,) from the actuator forces (m, 2) of a time series."""
    lever = model.leg_length + 0.5 * model.shuttle_width
    beta = model.tilt_contracted
    torque = (forces[:, 0] - forces[:, 1]) * np.cos(beta) * lever
    m_static, m_kinetic = friction_moment(model, walkers)
    inertia = moment_of_inertia(walkers, model.track)
    if m_static <= 0 or np.max(np.abs(torque)) <= m_static:
        return np.zeros_like(times)

    def applied(t: float, x: FloatArray, v: FloatArray) -> FloatArray:
        return np.array([np.interp(t, times, torque)])

    def normals(t: float, x: FloatArray, f: FloatArray) -> FloatArray:
        return np.array([m_static])

    res = integrate_stick_slip(
        np.array([inertia]),
        np.zeros(1),
        np.ones(1),
        np.array([m_kinetic / m_static]),
        applied,
        normals,
        (float(times[0]), float(times[-1])),
        np.zeros(1),
        sample_times=times,
        max_step=float(np.min(np.diff(times))) if times.size > 1 else np.inf,
    )
    return np.asarray(res.positions[:, 0], dtype=float)


def pose_with_heading(advance: FloatArray, psi: FloatArray) -> FloatArray:
    """Planar pose (m, 3) of an agent that advances by ``advance`` (m,) along ``psi`` (m,),
    each step integrated exactly as a circular arc."""
    ds, dpsi = np.diff(advance - advance[0]), np.diff(psi)
    mid = psi[:-1] + 0.5 * dpsi
    chord = ds * np.sinc(dpsi / (2 * np.pi))
    x = np.concatenate([[0.0], np.cumsum(chord * np.cos(mid))])
    y = np.concatenate([[0.0], np.cumsum(chord * np.sin(mid))])
    return np.stack([x, y, psi - psi[0]], axis=1)


def pose_from_tracks(tracks: ArrayLike, track: float) -> FloatArray:
    """Planar pose from the cumulative advance of the left and right sides (kinematic).

    Parameters
    ----------
    tracks : array_like, shape (m, 2)
        Advance (m) of the left and right sides, starting at the pose origin.
    track : float
        Distance between the sides, m.

    Returns
    -------
    ndarray, shape (m, 3)
        ``x, y`` (m) and heading ``(c_R - c_L) / track`` (rad); each sample-to-sample step
        is integrated exactly as a circular arc.
    """
    c = np.asarray(tracks, dtype=float)
    c = c - c[0]
    return pose_with_heading(0.5 * (c[:, 0] + c[:, 1]), (c[:, 1] - c[:, 0]) / track)
