"""Magnetically driven micro-agent (thesis 7.7.2): fields, forces, equilibria.

A permanent-magnet cube (the agent) lies on an arena; under the arena a cylindrical driver
magnet on the tip of an xy-theta stage pulls it. Fields, forces and torques come from
magpylib (``magpylib.getFT``: meshed target, finite-difference field gradient); premo writes
no field formula. Two pole arrangements:

* ``vertical``: both magnetized along z, attracting; the problem is axisymmetric about the
  driver's axis, so the agent settles above it and the stage's theta does nothing;
* ``horizontal``: the driver magnetized along its own x axis (turned by theta), so theta
  turns the agent. The field is strongest near the driver's north and south edges, which
  gives the two minima the agent snaps between.

In both the agent is a free magnet: its moment lies along the driver's field at its centre.

Forces are tabulated once on a grid in the driver's frame (:class:`ForceMap`) and
interpolated, because a drive simulation asks for thousands of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import brentq

from premo.errors import PremoError

__all__ = [
    "ARRANGEMENTS",
    "ForceMap",
    "MagneticSetup",
    "equilibria",
    "equilibrium_box",
    "force_torque",
    "gap_box",
]

#: the two pole arrangements of thesis 7.7.2
ARRANGEMENTS = ("vertical", "horizontal")
#: standard gravity, m/s^2
GRAVITY = 9.80665
#: cells of the meshed agent cube along each side (magpylib's ``meshing``)
MESH = (4, 4, 4)


@dataclass(frozen=True)
class MagneticSetup:
    """The agent, the driver and the arena, SI units.

    ``arena_thickness`` is the gap between the driver's top face and the agent's bottom face;
    ``drag`` is the lumped viscous coefficient of the sliding contact (N s/m), the only term
    that makes the quasi-static agent's speed finite; ``arena_size`` the side of the square
    arena centred on the stage origin.
    """

    agent_side: float = 500e-6
    agent_remanence: float = 1.3
    agent_mass: float = 0.94e-6
    driver_diameter: float = 1.5e-3
    driver_height: float = 1.0e-3
    driver_remanence: float = 1.3
    arena_thickness: float = 0.5e-3
    arena_size: float = 20e-3
    friction_static: float = 0.1
    friction_kinetic: float = 0.08
    drag: float = 0.05
    arrangement: str = "vertical"

    def __post_init__(self) -> None:
        if self.arrangement not in ARRANGEMENTS:
            raise PremoError(
                f"arrangement: expected one of {', '.join(ARRANGEMENTS)}, got {self.arrangement!r}"
            )

    def with_arrangement(self, arrangement: str) -> MagneticSetup:
        """The same set-up with the other pole arrangement."""
        return replace(self, arrangement=arrangement)

    @property
    def agent_height(self) -> float:
        """Height of the agent's centre above the driver's top face (m)."""
        return self.arena_thickness + self.agent_side / 2

    @property
    def weight(self) -> float:
        """The agent's weight (N)."""
        return self.agent_mass * GRAVITY


def _driver(setup: MagneticSetup) -> Any:
    import magpylib as magpy

    pol = (0.0, 0.0, setup.driver_remanence)
    if setup.arrangement == "horizontal":
        pol = (setup.driver_remanence, 0.0, 0.0)
    return magpy.magnet.Cylinder(
        dimension=(setup.driver_diameter, setup.driver_height),
        polarization=pol,
        position=(0.0, 0.0, -setup.driver_height / 2),
    )


def _agent_moments(centres: np.ndarray, driver: Any) -> np.ndarray:
    """Unit directions (n, 3) of the agent's moment: along the driver's field at each centre.

    A free magnet turns (and the cube tumbles) until its moment lies along the field, where
    the torque vanishes and the energy -m.B is lowest for the field's strength.
    """
    field = np.atleast_2d(driver.getB(centres))
    norm = np.linalg.norm(field, axis=1, keepdims=True)
    return np.where(norm > 0.0, field / np.where(norm > 0.0, norm, 1.0), [0.0, 0.0, 1.0])


def force_torque(
    setup: MagneticSetup, points: np.ndarray, theta: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Force and torque on the agent, and its heading, for agent positions ``points``.

    Parameters
    ----------
    setup : MagneticSetup
    points : ndarray, shape (n, 2)
        Agent centres relative to the driver's axis in the stage frame (m).
    theta : float
        The driver's rotation (rad); only the horizontal arrangement feels it.

    Returns
    -------
    force, torque : ndarray, shape (n, 3)
        On the agent, in the stage frame (N, N m; torque about the agent's centre).
    heading : ndarray, shape (n,)
        In-plane angle of the agent's moment (rad, stage frame).
    """
    import magpylib as magpy

    pts = np.atleast_2d(np.asarray(points, dtype=float))
    c, s = math.cos(theta), math.sin(theta)
    # into the driver's frame, where the driver is magnetized along +x or +z
    local = pts @ np.array([[c, -s], [s, c]])
    centres = np.column_stack([local, np.full(len(local), setup.agent_height)])
    driver = _driver(setup)
    pol = setup.agent_remanence * _agent_moments(centres, driver)
    # the heading of a moment along z (above the vertical driver's axis) is taken as 0
    flat = np.hypot(pol[:, 0], pol[:, 1]) < 1e-9 * setup.agent_remanence
    heading = np.where(flat, 0.0, np.arctan2(pol[:, 1], pol[:, 0]))
    agents = [
        magpy.magnet.Cuboid(dimension=(setup.agent_side,) * 3, polarization=p, position=q)
        for p, q in zip(pol, centres, strict=True)
    ]
    f, t = magpy.getFT(driver, agents, meshing=MESH, eps=1e-5 * setup.agent_side, squeeze=False)
    f, t = f.reshape(-1, 3), t.reshape(-1, 3)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return f @ rot.T, t @ rot.T, heading + theta


@dataclass(frozen=True)
class ForceMap:
    """Force on the agent tabulated over a square grid in the driver's frame (theta = 0).

    ``lateral(p, theta)`` and ``normal(p, theta)`` interpolate the in-plane force and the
    downward pull at agent positions relative to the driver, in the stage frame;
    ``forces(p, theta)`` gives both from one interpolation (the drive's inner loop).
    """

    setup: MagneticSetup
    axis: np.ndarray
    force: RegularGridInterpolator
    heading: RegularGridInterpolator

    @classmethod
    def build(
        cls, setup: MagneticSetup, half_width: float | None = None, num: int = 41
    ) -> ForceMap:
        """Tabulate ``num x num`` forces on ``[-half_width, half_width]^2``; by default 3 mm,
        or twice the driver's diameter where that is wider (the agent is lost beyond it)."""
        if half_width is None:
            half_width = max(3e-3, 2 * setup.driver_diameter)
        axis = np.linspace(-half_width, half_width, num)
        gx, gy = np.meshgrid(axis, axis, indexing="ij")
        force, _, heading = force_torque(setup, np.column_stack([gx.ravel(), gy.ravel()]))
        grid = force.reshape(num, num, 3)

        def interp(values: np.ndarray) -> RegularGridInterpolator:
            return RegularGridInterpolator((axis, axis), values, bounds_error=False, fill_value=0.0)

        return cls(setup, axis, interp(grid), interp(heading.reshape(num, num)))

    @property
    def half_width(self) -> float:
        """Half the side of the tabulated square (m)."""
        return float(self.axis[-1])

    @cached_property
    def minima(self) -> np.ndarray:
        """:func:`equilibria` of this map, found once (every drive on the map starts there)."""
        return equilibria(self)

    @property
    def cell(self) -> float:
        """The grid's spacing (m)."""
        return float(self.axis[1] - self.axis[0])

    def _local(self, p: np.ndarray, theta: float) -> np.ndarray:
        c, s = math.cos(theta), math.sin(theta)
        return np.atleast_2d(p) @ np.array([[c, -s], [s, c]])

    def forces(self, p: np.ndarray, theta: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`lateral` and :meth:`normal` at once: shapes (n, 2) and (n,), N."""
        f = self.force(self._local(p, theta))
        c, s = math.cos(theta), math.sin(theta)
        return f[:, :2] @ np.array([[c, s], [-s, c]]), self.setup.weight - f[:, 2]

    def lateral(self, p: np.ndarray, theta: float = 0.0) -> np.ndarray:
        """In-plane force (n, 2) on the agent at ``p`` (n, 2) relative to the driver (N)."""
        return self.forces(p, theta)[0]

    def normal(self, p: np.ndarray, theta: float = 0.0) -> np.ndarray:
        """Contact force (n,) pressing the agent on the arena: weight plus downward pull (N)."""
        return self.forces(p, theta)[1]


def equilibria(fmap: ForceMap, starts: int = 24, steps: int = 400) -> np.ndarray:
    """Stable frictionless equilibria (m, 2) of the agent, driver frame, theta = 0.

    The agent is let slide along the in-plane force from ``starts`` points on a ring of
    half the driver's diameter (plus the axis) until the force vanishes; the end points
    are merged within a tenth of the agent's side.
    """
    setup = fmap.setup
    if not np.abs(fmap.lateral(np.column_stack([fmap.axis, fmap.axis[::-1]]))).max() > 0.0:
        return np.zeros((0, 2))  # no field reaches the agent: nothing holds it
    ring = 0.5 * setup.driver_diameter
    angles = np.linspace(0.0, 2 * math.pi, starts, endpoint=False) + 0.1
    p = np.vstack([[1e-6, 1e-6], ring * np.column_stack([np.cos(angles), np.sin(angles)])])
    # a step of one grid cell at the largest force, so that no start jumps a minimum
    cell = fmap.cell
    for _ in range(steps):
        f = fmap.lateral(p)
        scale = np.abs(f).max()
        if scale == 0.0:
            break
        p = np.clip(p + 0.2 * cell * f / scale, -fmap.half_width, fmap.half_width)
    out: list[np.ndarray] = []
    for q in p:
        inside = abs(q).max() < fmap.half_width * 0.99
        if inside and all(np.hypot(*(q - r)) > setup.agent_side / 10 for r in out):
            out.append(q)
    return np.array(out).reshape(-1, 2)


def equilibrium_box(
    setup: MagneticSetup, approx: np.ndarray, reach: float, width: float = 1e-9
) -> tuple[np.ndarray, np.ndarray] | None:
    """A box ``(lo, hi)`` (m, driver frame, theta = 0) that holds the frictionless
    equilibrium within ``reach`` (m) of ``approx`` (a point of :func:`equilibria`), from
    magpylib's force itself rather than the interpolated map (whose minima are off by a few
    um); ``None`` where no equilibrium could be proven there.

    The box rests on the set-up's symmetry and on the intermediate value theorem. Vertical
    poles are axisymmetric but for the cube's own shape: the lateral force vanishes on the
    axis, which is the box; off the axis the minima lie on a ring, whose radius is bracketed
    along the ray through ``approx``, and the box is the square around that circle.
    Horizontal poles are symmetric under ``y -> -y``, so the force along y vanishes on the x
    axis and a minimum near it lies on it (one off the axis gets ``None``); along the axis
    the force's x component is evaluated at both ends of the box and has opposite signs
    there, so a zero lies inside.
    """
    q = np.asarray(approx, dtype=float)
    if setup.arrangement == "vertical" and math.hypot(*q) < reach:
        return np.zeros(2), np.zeros(2)
    if setup.arrangement == "horizontal" and abs(q[1]) >= reach:
        return None
    # the line: the ray through q (vertical) or the x axis (horizontal), and the force along it
    u = q / math.hypot(*q) if setup.arrangement == "vertical" else np.array([1.0, 0.0])
    t0 = float(q @ u)

    def along(t: float) -> float:
        return float(force_torque(setup, (t * u)[None])[0][0, :2] @ u)

    def restoring(a: float, b: float) -> bool:
        # strictly outward below and inward above: a stable zero lies between (signs, not a
        # product of forces, which would underflow; a force of exactly 0 proves nothing)
        return along(a) > 0.0 > along(b)

    a, b = t0 - reach, t0 + reach
    if not restoring(a, b):
        return None
    root = float(brentq(along, a, b, xtol=width / 4))
    # checked by evaluation whatever brentq did: a sign change across [lo, hi]
    for w in width * 10.0 ** np.arange(6):
        lo, hi = max(a, root - w), min(b, root + w)
        if restoring(lo, hi):
            break
    else:
        lo, hi = a, b
    if setup.arrangement == "vertical":
        return np.full(2, -hi), np.full(2, hi)
    return np.array([lo, 0.0]), np.array([hi, 0.0])


def gap_box(
    setup: MagneticSetup, approx: np.ndarray, reach: float, rise: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray] | None:
    """:func:`equilibrium_box` over every gap the driver's vertical error allows.

    ``rise`` (m) is the range of the driver's rise above its nominal height, so the gap is
    ``arena_thickness - rise``. Vertical poles keep their minimum on the axis at every gap.
    For horizontal poles the box is the hull of the boxes at both ends of the range and at
    the nominal gap: the minima move monotonically with the gap (in the example, by 0.28 um
    per um of gap), which this takes for granted and does not prove. ``None`` where a box
    is not proven, or the driver may rise to the arena.
    """
    low, high = rise
    if not setup.arena_thickness - high > 0.0:
        return None
    gaps = {setup.arena_thickness - low, setup.arena_thickness, setup.arena_thickness - high}
    boxes = [equilibrium_box(replace(setup, arena_thickness=g), approx, reach) for g in gaps]
    if any(b is None for b in boxes):
        return None
    proven = [b for b in boxes if b is not None]
    return np.min([b[0] for b in proven], axis=0), np.max([b[1] for b in proven], axis=0)
