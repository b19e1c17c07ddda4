"""Chevron (bent-beam) thermal actuator: angle, deflection, stiffness, force (eqs. 7.18-7.20).

A chevron beam of length ``L`` is pinned between anchors a projected distance
``L_B = L cos(theta0)`` apart. Heating it by ``dT`` lengthens it to ``L (1 + alpha dT)``;
with the anchors fixed the beam must tilt further, to

    cos(theta) = cos(theta0) / (1 + alpha dT)                     (eq. 7.20)

and its apex moves by the free deflection

    d = L_B (tan(theta) - tan(theta0))                             (eq. 7.19).

Holding the apex back by ``dx`` from its free position takes the force
``F = k dx`` with ``k = 2 N A_B E sin(theta)^2 / L_B`` (eq. 7.18, ``N`` beams of section
``A_B``). Units: m, K, Pa, N.

Numerics: ``arccos`` loses about half the digits near the small pre-bend angles of chevrons,
so the same relations are evaluated in the equivalent, well-conditioned form (``e = alpha dT``)

    L_B tan(theta) = L sqrt(sin(theta0)^2 + e (2 + e)),
    d = L e (2 + e) / (sqrt(sin(theta0)^2 + e (2 + e)) + sin(theta0)),

which is exactly 0 at ``dT = 0`` and never negative for a heated beam.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def bending_angle(rises: ArrayLike, initial_angle: float, expansion: float) -> FloatArray:
    """Beam angle ``theta`` (rad) after a temperature rise (eq. 7.20).

    Parameters
    ----------
    rises : array_like, shape (...)
        Temperature rise of the beams above their stress-free temperature, K (> -1/alpha).
    initial_angle : float
        ``theta0`` in rad, in (0, pi/2).
    expansion : float
        Coefficient of thermal expansion ``alpha_e``, 1/K.

    Returns
    -------
    ndarray, shape (...): theta in rad; increasing in the rise, equal to theta0 at 0.
    """
    return np.arctan2(_rise_term(rises, initial_angle, expansion), np.cos(initial_angle))


def _rise_term(rises: ArrayLike, initial_angle: float, expansion: float) -> FloatArray:
    # sqrt(sin(theta0)^2 + e (2 + e)) = (1 + e) sin(theta), e = alpha dT
    e = expansion * np.asarray(rises, dtype=float)
    return np.sqrt(np.maximum(np.sin(initial_angle) ** 2 + e * (2.0 + e), 0.0))


@dataclass(frozen=True)
class Chevron:
    """One chevron actuator: ``count`` parallel beams.

    Parameters
    ----------
    count : int
        Number of beams ``N``.
    length : float
        Beam length ``L``, m.
    width : float
        Beam width (in plane), m.
    thickness : float
        Beam thickness, m.
    initial_angle : float
        Pre-bend angle ``theta0``, rad.
    youngs_modulus : float
        ``E``, Pa.
    expansion : float
        ``alpha_e``, 1/K.
    """

    count: int
    length: float
    width: float
    thickness: float
    initial_angle: float
    youngs_modulus: float
    expansion: float

    @property
    def projected_length(self) -> float:
        """Anchor-to-apex distance ``L_B = L cos(theta0)``, m."""
        return float(self.length * np.cos(self.initial_angle))

    @property
    def section_area(self) -> float:
        """Cross-section ``A_B`` of one beam, m^2."""
        return self.width * self.thickness

    def angle(self, rises: ArrayLike) -> FloatArray:
        """Beam angle after the rise, rad (eq. 7.20); shape of ``rises``."""
        return bending_angle(rises, self.initial_angle, self.expansion)

    def deflection(self, rises: ArrayLike) -> FloatArray:
        """Free apex deflection ``d(dT)``, m (eq. 7.19); 0 at 0 K, increasing."""
        e = self.expansion * np.asarray(rises, dtype=float)
        root = _rise_term(rises, self.initial_angle, self.expansion)
        return self.length * e * (2.0 + e) / (root + np.sin(self.initial_angle))

    def stiffness(self, rises: ArrayLike) -> FloatArray:
        """Axial stiffness ``k = 2 N A_B E sin^2(theta) / L_B``, N/m (eq. 7.18)."""
        stretch = 1.0 + self.expansion * np.asarray(rises, dtype=float)
        sin2 = (_rise_term(rises, self.initial_angle, self.expansion) / stretch) ** 2
        return (
            2.0
            * self.count
            * self.section_area
            * self.youngs_modulus
            * sin2
            / self.projected_length
        )

    def force(self, rises: ArrayLike, contractions: ArrayLike) -> FloatArray:
        """Actuator tension ``F = k (d - s)``, N (eq. 7.18).

        ``contractions`` ``s = l0 - l`` (m) is how much shorter the agent is than at rest;
        positive ``F`` pulls the feet towards the frame, negative pushes them apart.
        """
        r = np.asarray(rises, dtype=float)
        return self.stiffness(r) * (self.deflection(r) - np.asarray(contractions, dtype=float))
