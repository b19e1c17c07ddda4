"""The event-driven stick-slip integrator against the mass on a moving belt."""

from __future__ import annotations

import math

import numpy as np
import pytest

from premo.microagent.contact import Contact, integrate_stick_slip

M, K, N, MUS, MUK, BELT = 1.0, 10.0, 9.81, 0.5, 0.3, 0.1


def _belt_reference() -> dict[str, float]:
    # closed form: stick from x_b (re-stick) to x_s = mu_s N / k at belt speed; slip is a
    # harmonic oscillation about x_e = mu_k N / k that starts and ends at belt speed
    w = math.sqrt(K / M)
    xs, xe = MUS * N / K, MUK * N / K
    amp = math.hypot(xs - xe, BELT / w)
    phase = math.atan2(BELT / w, xs - xe)  # x - xe = amp cos(w t + ...)
    slip = (math.pi + 2 * phase) / w
    xb = 2 * xe - xs
    stick = (xs - xb) / BELT
    return {"stick": stick, "slip": slip, "period": stick + slip, "low": xe - amp, "high": xe + amp}


def test_reference_values() -> None:
    ref = _belt_reference()
    assert ref["period"] == pytest.approx(5.0185, abs=5e-4)
    assert ref["stick"] == pytest.approx(3.924, abs=5e-4)
    assert ref["slip"] == pytest.approx(1.0945, abs=5e-4)
    assert ref["low"] == pytest.approx(0.0956, abs=5e-5)
    assert ref["high"] == pytest.approx(0.4930, abs=5e-5)


def test_belt_limit_cycle() -> None:
    ref = _belt_reference()
    res = integrate_stick_slip(
        [M],
        [BELT],
        [MUS],
        [MUK],
        lambda t, x, v: -K * x,
        lambda t, x, f: np.array([N]),
        (0.0, 26.0),
        [0.0],
        sample_times=np.linspace(0.0, 26.0, 26001),
        rtol=1e-10,
        atol=1e-12,
    )
    starts = np.array([t for t, _, mode in res.transitions if mode != 0])
    ends = np.array([t for t, _, mode in res.transitions if mode == 0])
    assert starts.size >= 4 and ends.size >= 3
    assert starts[0] == pytest.approx(MUS * N / K / BELT, rel=1e-9)
    np.testing.assert_allclose(np.diff(starts), ref["period"], rtol=1e-7)
    np.testing.assert_allclose(ends[: starts.size] - starts[: ends.size], ref["slip"], rtol=1e-7)
    np.testing.assert_allclose(starts[1:] - ends[: starts.size - 1], ref["stick"], rtol=1e-7)
    x = res.positions[res.times > starts[0], 0]
    assert x.min() == pytest.approx(ref["low"], abs=2e-5)
    assert x.max() == pytest.approx(ref["high"], abs=2e-5)
    # while stuck the mass rides the belt
    stuck = res.modes[:, 0] == 0
    np.testing.assert_allclose(res.velocities[stuck, 0], BELT)


def test_contact_validation() -> None:
    with pytest.raises(ValueError, match="mu_d <= mu_s"):
        Contact(0.2, 0.3)
    with pytest.raises(ValueError, match="adhesion"):
        Contact(0.3, 0.2, -1.0)
    with pytest.raises(ValueError, match="sample_times"):
        integrate_stick_slip(
            [1.0],
            [0.0],
            [0.5],
            [0.3],
            lambda t, x, v: -x,
            lambda t, x, f: np.ones(1),
            (0.0, 1.0),
            [0.0],
            sample_times=[0.5, 0.2],
        )
