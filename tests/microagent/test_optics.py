"""Beer-Lambert absorption and the Biot-number check (thesis eqs. 7.1-7.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.microagent.optics import (
    LumpedModelWarning,
    absorbed_flux,
    absorbed_fraction,
    biot_number,
    check_biot,
    depth_for_fraction,
    volumetric_heat,
)


def test_95_percent_within_30_um() -> None:
    # alpha = 1e5 /m: 1 - exp(-3) = 0.9502 of the non-reflected light is absorbed in 30 um
    assert absorbed_fraction(30e-6, 1e5) == pytest.approx(0.950213, abs=1e-6)
    depth = depth_for_fraction(0.95, 1e5)
    assert 29.9e-6 < depth < 30.0e-6
    assert depth == pytest.approx(math.log(20) / 1e5, rel=1e-12)


def test_thesis_photothermal_example(thesis_cases: dict) -> None:
    ex = thesis_cases["photothermal"]["beer_law_example"]
    depth = depth_for_fraction(0.95, float(ex["absorption_per_m"]))
    reported = float(thesis_cases["photothermal"]["reported_95_percent_depth_um"])
    assert depth * 1e6 == pytest.approx(reported, rel=0.01)
    bi = thesis_cases["photothermal"]["biot_example"]
    c = thesis_cases["constants"]
    value = biot_number(
        float(bi["air_gap_um"]) * 1e-6,
        float(bi["thickness_um"]) * 1e-6,
        float(c["air_conductivity_W_per_mK"]),
        float(c["si_conductivity_W_per_mK"]),
    )
    assert value == pytest.approx(float(bi["reported_biot"]), rel=0.01)


@settings(max_examples=40, deadline=None)
@given(st.floats(1e3, 1e7), st.floats(1e-8, 1e-4), st.floats(1e-8, 1e-4))
def test_absorption_is_additive_over_layers(alpha: float, z1: float, z2: float) -> None:
    # what passes the first layer is absorbed in the second like at the surface
    f1 = absorbed_fraction(z1, alpha)
    f12 = absorbed_fraction(z1 + z2, alpha)
    assert f12 == pytest.approx(f1 + (1 - f1) * absorbed_fraction(z2, alpha), rel=1e-10)


def test_volumetric_heat_is_flux_over_thickness() -> None:
    g, refl, alpha, h = 4e5, 0.3, 1e5, 1.5e-6
    flux = absorbed_flux(g, refl, alpha, h)
    assert flux == pytest.approx(g * 0.7 * (1 - np.exp(-0.15)), rel=1e-12)
    assert volumetric_heat(g, refl, alpha, h) == pytest.approx(flux / h, rel=1e-12)
    # thin-film limit: Q_L -> G (1 - R) alpha
    assert volumetric_heat(g, refl, alpha, 1e-12) == pytest.approx(g * 0.7 * alpha, rel=1e-6)


def test_biot_warning() -> None:
    with pytest.warns(LumpedModelWarning, match=r"part: Biot number 0\.2 > 0\.1"):
        check_biot(1e-6, 1e-6, 26.0, 130, where="part")
    assert check_biot(5e-6, 1e-5, 0.026, 130) == pytest.approx(4e-4)


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="non-negative"):
        absorbed_fraction(-1.0, 1e5)
    with pytest.raises(ValueError, match="fraction must lie in"):
        depth_for_fraction(1.0, 1e5)
    with pytest.raises(ValueError, match="reflectivity"):
        absorbed_flux(1.0, 1.5, 1e5, 1e-6)
