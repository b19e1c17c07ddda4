"""Photo-thermal absorption of a laser in a thin silicon film (thesis eqs. 7.1-7.4).

All quantities are SI: irradiance in W/m^2, lengths in m, absorption coefficients in 1/m,
volumetric heat in W/m^3.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Biot number above which a lumped (uniform-through-thickness) temperature is not valid
BIOT_LIMIT = 0.1


class LumpedModelWarning(UserWarning):
    """The lumped thermal model is used outside its range of validity."""


def absorbed_fraction(depths: ArrayLike, absorption: float) -> NDArray[np.float64]:
    """Fraction of the non-reflected light absorbed within a depth (Beer-Lambert, eq. 7.2).

    Parameters
    ----------
    depths : array_like, shape (...)
        Depths below the illuminated surface, in m; must be >= 0.
    absorption : float
        Absorption coefficient alpha, in 1/m.

    Returns
    -------
    ndarray, shape (...)
        ``1 - exp(-alpha z)``: in [0, 1), increasing with depth.
    """
    z = np.asarray(depths, dtype=float)
    if np.any(z < 0) or absorption < 0:
        raise ValueError("depths and the absorption coefficient must be non-negative")
    return -np.expm1(-absorption * z)


def depth_for_fraction(fraction: float, absorption: float) -> float:
    """Depth (m) within which ``fraction`` of the non-reflected light is absorbed.

    The inverse of :func:`absorbed_fraction`: ``-ln(1 - fraction) / alpha``.
    """
    if not 0.0 <= fraction < 1.0 or absorption <= 0:
        raise ValueError("fraction must lie in [0, 1) and absorption must be positive")
    return -math.log1p(-fraction) / absorption


def absorbed_flux(
    irradiance: float, reflectivity: float, absorption: float, thickness: float
) -> float:
    """Laser power absorbed per unit illuminated area of a film, in W/m^2 (eq. 7.2 at z = H).

    The light that is neither reflected nor absorbed within the film thickness ``H``
    leaves through the bottom face and does not heat the film.
    """
    if not 0.0 <= reflectivity <= 1.0:
        raise ValueError("reflectivity must lie in [0, 1]")
    return irradiance * (1.0 - reflectivity) * float(absorbed_fraction(thickness, absorption))


def volumetric_heat(
    irradiance: float, reflectivity: float, absorption: float, thickness: float
) -> float:
    """Mean volumetric heat generation Q_L through the thickness, in W/m^3 (eq. 7.4)."""
    return absorbed_flux(irradiance, reflectivity, absorption, thickness) / thickness


def biot_number(
    air_gap: float, thickness: float, air_conductivity: float, solid_conductivity: float
) -> float:
    """Biot number ``h L_c / k`` with ``h = k_air / gap`` and ``L_c`` the thickness (eq. 7.3)."""
    return (air_conductivity / air_gap) * thickness / solid_conductivity


def check_biot(
    air_gap: float,
    thickness: float,
    air_conductivity: float,
    solid_conductivity: float,
    where: str = "",
) -> float:
    """Return the Biot number and warn (:class:`LumpedModelWarning`) when it exceeds 0.1."""
    bi = biot_number(air_gap, thickness, air_conductivity, solid_conductivity)
    if bi > BIOT_LIMIT:
        warnings.warn(
            f"{where + ': ' if where else ''}Biot number {bi:.3g} > {BIOT_LIMIT}: the lumped "
            "temperature model is not valid through the thickness",
            LumpedModelWarning,
            stacklevel=2,
        )
    return bi
