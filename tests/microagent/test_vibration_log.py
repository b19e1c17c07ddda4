"""Velocity versus frequency from a camera log (thesis 7.7.1, app. D): fits, intervals, peaks,
and the CSV reader's refusals."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from premo.errors import ModelError, PremoError
from premo.microagent.vibration_log import (
    TrackingLog,
    analyse_log,
    read_tracking_csv,
    synthetic_log,
    write_tracking_csv,
)

FREQS = np.array([3000.0, 3700.0, 5000.0, 10300.0, 12000.0])
VX = np.array([20e-6, 150e-6, 40e-6, 30e-6, 10e-6])
VY = np.array([-5e-6, 60e-6, 10e-6, -20e-6, 0.0])
OMEGA = np.array([0.05, 0.8, 0.1, 1.5, -0.2])


def test_noiseless_line_gives_exact_slopes() -> None:
    # a pose linear in time: least squares returns the slopes exactly and zero-width intervals
    log = synthetic_log(FREQS, VX, VY, OMEGA, dwell=1.0, position_noise=0.0, angle_noise=0.0)
    res = analyse_log(log)
    for seg, vx, vy, om in zip(res.segments, VX, VY, OMEGA, strict=True):
        assert seg.vx.value == pytest.approx(vx, rel=1e-9, abs=1e-15)
        assert seg.vy.value == pytest.approx(vy, rel=1e-9, abs=1e-15)
        assert seg.omega.value == pytest.approx(om, rel=1e-9, abs=1e-12)
        assert seg.speed.value == pytest.approx(math.hypot(vx, vy), rel=1e-9)
        assert seg.vx.high - seg.vx.low < 1e-12


def test_known_velocities_lie_in_their_intervals() -> None:
    log = synthetic_log(FREQS, VX, VY, OMEGA, dwell=2.0, seed=7)
    res = analyse_log(log, level=0.99)
    assert [s.frequency for s in res.segments] == list(FREQS)
    for seg, vx, vy, om in zip(res.segments, VX, VY, OMEGA, strict=True):
        assert seg.frames == 120
        assert seg.vx.low <= vx <= seg.vx.high
        assert seg.vy.low <= vy <= seg.vy.high
        assert seg.omega.low <= om <= seg.omega.high
        assert seg.speed.low <= math.hypot(vx, vy) <= seg.speed.high


def test_interval_coverage_matches_the_level() -> None:
    # 400 dwells with white noise: the 90 % t-interval of vx holds the truth ~90 % of the time
    rng = np.random.default_rng(1)
    n = 400
    vx = rng.uniform(-1e-4, 1e-4, n)
    om = rng.uniform(-1.0, 1.0, n)
    freqs = np.arange(1, n + 1) * 100.0
    log = synthetic_log(freqs, vx, np.zeros(n), om, dwell=0.25, seed=3)
    res = analyse_log(log, level=0.9)
    hits_x = np.mean([s.vx.low <= v <= s.vx.high for s, v in zip(res.segments, vx, strict=True)])
    hits_w = np.mean(
        [s.omega.low <= w <= s.omega.high for s, w in zip(res.segments, om, strict=True)]
    )
    # binomial sd at n = 400 is 1.5 %: 4 sd either side
    assert 0.84 <= hits_x <= 0.96
    assert 0.84 <= hits_w <= 0.96


def test_peaks_are_found_and_ranked() -> None:
    log = synthetic_log(FREQS, VX, VY, OMEGA, seed=2)
    res = analyse_log(log)
    assert res.speed_peaks[0].frequency == 3700.0
    assert res.speed_peaks[0].distinct
    assert [p.frequency for p in res.rotation_peaks] == [10300.0, 3700.0]
    assert res.rotation_peaks[0].value.value == pytest.approx(1.5, rel=0.05)


def test_theta_is_unwrapped() -> None:
    # 3 rad/s for 2 s turns past +-pi: the wrapped angle must not break the fit
    log = synthetic_log(np.array([1000.0]), [0.0], [0.0], [3.0], dwell=2.0, angle_noise=0.0)
    assert np.max(np.abs(log.theta)) <= math.pi
    assert analyse_log(log).segments[0].omega.value == pytest.approx(3.0, rel=1e-9)


def test_short_segments_are_skipped() -> None:
    t = np.arange(8) / 60.0
    f = np.array([100.0, 100.0, 200.0, 300.0, 300.0, 300.0, 300.0, 300.0])
    z = np.zeros(8)
    res = analyse_log(TrackingLog(t, t * 1e-5, z, z, f))
    assert res.skipped == 2
    assert [s.frequency for s in res.segments] == [300.0]
    with pytest.raises(PremoError, match="at least 6 frames"):
        analyse_log(TrackingLog(t, z, z, z, f), min_frames=6)


def test_csv_round_trip_in_stated_units(tmp_path: Path) -> None:
    log = synthetic_log(FREQS, VX, VY, OMEGA, dwell=0.5, seed=4)
    path = tmp_path / "log.csv"
    write_tracking_csv(path, log, ("synthetic",))
    back = read_tracking_csv(path)
    for a, b in zip(
        (log.time, log.x, log.y, log.theta, log.frequency),
        (back.time, back.x, back.y, back.theta, back.frequency),
        strict=True,
    ):
        np.testing.assert_allclose(b, a, rtol=1e-8, atol=1e-14)


def test_columns_in_any_order_and_units(tmp_path: Path) -> None:
    path = tmp_path / "log.csv"
    rows = [f"{i * 2 + 1},{i * 0.5},{i},0,{i * 100}" for i in range(4)]
    path.write_text("frequency [kHz],theta [rad],x [mm],y [mm],time [ms]\n" + "\n".join(rows))
    log = read_tracking_csv(path)
    np.testing.assert_allclose(log.time, [0, 0.1, 0.2, 0.3])
    np.testing.assert_allclose(log.x, [0, 1e-3, 2e-3, 3e-3])
    np.testing.assert_allclose(log.frequency, [1000, 3000, 5000, 7000])
    np.testing.assert_allclose(log.theta, [0, 0.5, 1.0, 1.5])


@pytest.mark.parametrize(
    ("content", "field", "words"),
    [
        ("time [s],x [um],y [um],theta [deg]\n0,0,0,0\n", "header", "'frequency [unit]'"),
        ("time [s],x [um],y [um],theta [deg],frequency [m]\n", "header.frequency", "Hz"),
        ("time [s],x,y [um],theta [deg],frequency [Hz]\n", "header", "'NAME [unit]'"),
        (
            "time [s],x [um],y [um],theta [deg],frequency [Hz]\n0,0,0,0,1\n1,0,0,0,1\n"
            "0.5,0,0,0,1\n",
            "row 4.time",
            "increase strictly",
        ),
        (
            "time [s],x [um],y [um],theta [deg],frequency [Hz]\n0,0,0,0,1\n1,0,a,0,1\n",
            "row 3",
            "5 numbers",
        ),
        ("time [s],x [um],y [um],theta [deg],frequency [Hz]\n0,0,0,0,-1\n", "row 2", "positive"),
        ("time [s],x [um],y [um],theta [deg],frequency [Hz]\n0,0,0,0,1\n", "rows", "at least 3"),
    ],
)
def test_bad_logs_name_the_field(tmp_path: Path, content: str, field: str, words: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(ModelError) as err:
        read_tracking_csv(path)
    assert err.value.field == field
    assert words in err.value.expected
    assert "\n" not in str(err.value)


def test_binary_file_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "video.avi"
    path.write_bytes(b"RIFF\x00\x01\xff\xfe")
    with pytest.raises(ModelError, match="NUL byte"):
        read_tracking_csv(path)
    path.write_bytes(b"time [s]\xff\xfe")
    with pytest.raises(ModelError, match="not UTF-8"):
        read_tracking_csv(path)
