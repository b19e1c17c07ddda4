"""Velocity versus frequency from a camera log of a vibration-driven micro-agent.

Thesis 7.7.1 and appendix D: a PZT shakes the arena with a square wave whose frequency a
LabView program steps through a range, while a smart camera tracks the agent's pose at 60 fps.
This module does what that program did with the log. A log is a CSV file with the columns
``time``, ``x``, ``y``, ``theta`` and ``frequency`` (any order), each with its unit in brackets,
e.g. ``time [s],x [um],y [um],theta [deg],frequency [Hz]``; ``#`` lines are comments.

Consecutive rows with the same frequency form one segment (one dwell of the sweep). In each
segment the pose is fitted by ordinary least squares as a straight line in time, so that the
slopes are the velocities ``vx``, ``vy`` and ``omega`` (theta is unwrapped first: a camera
reports it modulo a turn). Each slope gets the t-interval ``slope +- t_{n-2} * se``, which
holds when the tracking noise is independent from frame to frame. The speed
``sqrt(vx^2 + vy^2)`` gets the delta-method interval of the same level.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from premo.errors import ModelError, PremoError
from premo.units import parse_quantity

FloatArray = NDArray[np.float64]

#: the log's columns and the SI unit each is converted to
COLUMNS = {"time": "s", "x": "m", "y": "m", "theta": "rad", "frequency": "Hz"}
_HEADER = re.compile(r"^\s*([A-Za-z_]\w*)\s*\[(.+)\]\s*$")


@dataclass(frozen=True)
class TrackingLog:
    """A camera log in SI units (s, m, rad, Hz), one entry per frame."""

    time: FloatArray
    x: FloatArray
    y: FloatArray
    theta: FloatArray
    frequency: FloatArray


@dataclass(frozen=True)
class Estimate:
    """A fitted value and its confidence interval."""

    value: float
    low: float
    high: float

    def to_list(self) -> list[float]:
        return [self.value, self.low, self.high]


@dataclass(frozen=True)
class Segment:
    """The velocities fitted over one dwell at one frequency (SI: m/s and rad/s)."""

    frequency: float
    start: float
    end: float
    frames: int
    vx: Estimate
    vy: Estimate
    speed: Estimate
    omega: Estimate

    def to_dict(self) -> dict[str, Any]:
        return {
            "frequency": self.frequency,
            "start": self.start,
            "end": self.end,
            "frames": self.frames,
            "vx": self.vx.to_list(),
            "vy": self.vy.to_list(),
            "speed": self.speed.to_list(),
            "omega": self.omega.to_list(),
        }


@dataclass(frozen=True)
class Peak:
    """A local maximum of a velocity over frequency.

    ``distinct`` when the peak's lower bound lies above the upper bound of the lowest point
    between it and the next higher point on each side (or the end of the sweep): a prominence
    that the confidence intervals resolve, not tracking noise.
    """

    frequency: float
    value: Estimate
    distinct: bool

    def to_dict(self) -> dict[str, Any]:
        return {
            "frequency": self.frequency,
            "value": self.value.to_list(),
            "distinct": self.distinct,
        }


@dataclass(frozen=True)
class TrackingResult:
    """What ``premo agent tracking`` reports: the segments sorted by frequency and the peaks of
    the speed and of ``|omega|``, largest first."""

    segments: tuple[Segment, ...]
    speed_peaks: tuple[Peak, ...]
    rotation_peaks: tuple[Peak, ...]
    level: float
    skipped: int

    def to_dict(self) -> dict[str, Any]:
        """The JSON form; each estimate is ``[value, low, high]``."""
        return {
            "level": self.level,
            "units": {"frequency": "Hz", "velocity": "m/s", "angular_velocity": "rad/s"},
            "segments": [s.to_dict() for s in self.segments],
            "speed_peaks": [p.to_dict() for p in self.speed_peaks],
            "rotation_peaks": [p.to_dict() for p in self.rotation_peaks],
            "skipped_segments": self.skipped,
        }


def _slope(t: FloatArray, v: FloatArray) -> tuple[float, float]:
    """OLS slope of ``v`` against ``t`` and its standard error."""
    tc = t - t.mean()
    sxx = float(tc @ tc)
    b = float(tc @ (v - v.mean())) / sxx
    resid = v - v.mean() - b * tc
    se = math.sqrt(float(resid @ resid) / (t.size - 2) / sxx)
    return b, se


def fit_segment(
    t: FloatArray, x: FloatArray, y: FloatArray, theta: FloatArray, frequency: float, level: float
) -> Segment:
    """Velocities of one dwell (at least 3 frames) with ``level`` t-intervals."""
    q = float(stats.t.ppf(0.5 + level / 2, t.size - 2))
    (vx, sx), (vy, sy), (om, so) = (_slope(t, v) for v in (x, y, np.unwrap(theta)))
    speed = math.hypot(vx, vy)
    # delta method; at zero speed the gradient is undefined and the larger se bounds it
    s_speed = math.hypot(vx * sx, vy * sy) / speed if speed > 0 else max(sx, sy)

    def est(b: float, se: float) -> Estimate:
        return Estimate(b, b - q * se, b + q * se)

    return Segment(
        frequency=frequency,
        start=float(t[0]),
        end=float(t[-1]),
        frames=int(t.size),
        vx=est(vx, sx),
        vy=est(vy, sy),
        speed=Estimate(speed, max(speed - q * s_speed, 0.0), speed + q * s_speed),
        omega=est(om, so),
    )


def _valley_high(values: list[Estimate], i: int, step: int) -> float | None:
    """Upper bound of the lowest value met walking from ``i`` by ``step`` until a higher value
    or the end; ``None`` if ``i`` is at that end."""
    top, k, low = values[i].value, i + step, None
    while 0 <= k < len(values) and values[k].value <= top:
        if low is None or values[k].value < low.value:
            low = values[k]
        k += step
    return None if low is None else low.high


def find_peaks(frequencies: FloatArray, values: list[Estimate]) -> tuple[Peak, ...]:
    """Local maxima of ``values`` over sorted ``frequencies``, largest first."""
    peaks = []
    n = len(values)
    for i in range(n if n > 1 else 0):
        v = values[i]
        if (i > 0 and values[i - 1].value >= v.value) or (
            i + 1 < n and values[i + 1].value >= v.value
        ):
            continue
        sides = [_valley_high(values, i, step) for step in (-1, 1)]
        distinct = all(h is None or v.low > h for h in sides)
        peaks.append(Peak(float(frequencies[i]), v, distinct))
    return tuple(sorted(peaks, key=lambda p: -p.value.value))


def analyse_log(log: TrackingLog, level: float = 0.95, min_frames: int = 3) -> TrackingResult:
    """Fit every segment of ``log`` and find the peaks of speed and ``|omega|``.

    Segments with fewer than ``max(min_frames, 3)`` frames are skipped (counted in
    ``skipped``). Raises :class:`PremoError` if no segment is left.
    """
    if not 0 < level < 1:
        raise PremoError(f"the confidence level must lie in (0, 1), got {level}")
    f = log.frequency
    breaks = np.flatnonzero(np.diff(f) != 0) + 1
    bounds = zip(np.r_[0, breaks], np.r_[breaks, f.size], strict=True)
    segments, skipped = [], 0
    for a, b in bounds:
        if b - a < max(min_frames, 3):
            skipped += 1
            continue
        sl = slice(int(a), int(b))
        segments.append(
            fit_segment(log.time[sl], log.x[sl], log.y[sl], log.theta[sl], float(f[a]), level)
        )
    if not segments:
        raise PremoError(f"no frequency segment has at least {max(min_frames, 3)} frames")
    segments.sort(key=lambda s: s.frequency)
    freqs = np.array([s.frequency for s in segments])
    rot = [_absolute(s.omega) for s in segments]
    return TrackingResult(
        segments=tuple(segments),
        speed_peaks=find_peaks(freqs, [s.speed for s in segments]),
        rotation_peaks=find_peaks(freqs, rot),
        level=level,
        skipped=skipped,
    )


def _absolute(e: Estimate) -> Estimate:
    """``|e|`` with its interval (folded at zero)."""
    if e.low >= 0:
        return e
    if e.high <= 0:
        return Estimate(-e.value, -e.high, -e.low)
    return Estimate(abs(e.value), 0.0, max(-e.low, e.high))


def _read_rows(path: str | Path) -> list[list[str]]:
    """The non-comment CSV rows of ``path``, refusing unreadable and binary files."""
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise ModelError(source, "(file)", f"a readable CSV file ({exc.strerror})") from None
    if b"\0" in raw:
        raise ModelError(source, "(file)", f"a text CSV file; NUL byte at offset {raw.index(0)}")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ModelError(
            source,
            "(file)",
            f"a UTF-8 text CSV file; byte {raw[exc.start]:#04x} at offset "
            f"{exc.start} is not UTF-8 (a binary file?)",
        ) from None
    keep = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    try:
        return list(csv.reader(keep))
    except csv.Error as exc:
        raise ModelError(source, "(file)", f"a CSV file ({exc})") from None


def _header(source: str, header: list[str]) -> tuple[list[int], list[float]]:
    """Column index and SI factor of each of :data:`COLUMNS`, in that order."""
    found: dict[str, tuple[int, float]] = {}
    for i, col in enumerate(header):
        m = _HEADER.match(col)
        name = m.group(1).lower() if m else col.strip()
        if not m or name not in COLUMNS:
            raise ModelError(
                source,
                "header",
                f"expected columns 'NAME [unit]' with NAME one of "
                f"{', '.join(COLUMNS)}; got {col.strip()!r}",
            )
        if name in found:
            raise ModelError(source, f"header.{name}", "expected each column once")
        try:
            factor = parse_quantity(f"1 {m.group(2)}", COLUMNS[name], source, f"header.{name}")
        except ModelError:
            raise ModelError(
                source,
                f"header.{name}",
                f"expected a unit convertible to {COLUMNS[name]}, got {m.group(2)!r}",
            ) from None
        found[name] = (i, factor)
    for name in COLUMNS:
        if name not in found:
            raise ModelError(
                source,
                "header",
                f"expected a column '{name} [unit]' (columns: {', '.join(COLUMNS)})",
            )
    return [found[n][0] for n in COLUMNS], [found[n][1] for n in COLUMNS]


def read_tracking_csv(path: str | Path) -> TrackingLog:
    """Read a camera log (see the module docstring) into SI units.

    Raises :class:`ModelError` naming the file and the header field or row: a missing or
    unknown column, a unit of the wrong dimension, a row that is not five finite numbers,
    time that does not increase strictly, a frequency that is not positive.
    """
    source = str(path)
    rows = _read_rows(path)
    if not rows:
        raise ModelError(
            source, "header", "expected 'time [s],x [um],y [um],theta [deg],frequency [Hz]'"
        )
    index, factors = _header(source, rows[0])
    data = np.empty((len(rows) - 1, len(COLUMNS)))
    for r, row in enumerate(rows[1:]):
        try:
            if len(row) != len(rows[0]):
                raise ValueError
            data[r] = [float(row[i]) for i in index]
        except ValueError:
            raise ModelError(
                source, f"row {r + 2}", f"expected {len(rows[0])} numbers, got {row!r}"
            ) from None
        if not np.all(np.isfinite(data[r])) or data[r, 4] <= 0:
            raise ModelError(
                source,
                f"row {r + 2}",
                f"expected finite numbers and a positive frequency, got {row!r}",
            )
    if data.shape[0] < 3:
        raise ModelError(source, "rows", f"expected at least 3 data rows, got {data.shape[0]}")
    bad = np.flatnonzero(np.diff(data[:, 0]) <= 0)
    if bad.size:
        r = int(bad[0]) + 3
        raise ModelError(
            source,
            f"row {r}.time",
            f"expected time to increase strictly, got "
            f"{rows[r - 1][index[0]]} after {rows[r - 2][index[0]]}",
        )
    si = data * np.array(factors)
    return TrackingLog(*(si[:, k].copy() for k in range(len(COLUMNS))))


def synthetic_log(
    frequencies: ArrayLike,
    vx: ArrayLike,
    vy: ArrayLike,
    omega: ArrayLike,
    dwell: float = 2.0,
    fps: float = 60.0,
    position_noise: float = 2e-6,
    angle_noise: float = 0.01,
    seed: int = 0,
) -> TrackingLog:
    """A camera log of an agent moving at the given velocities (m/s, rad/s) during a dwell of
    ``dwell`` s at each frequency, sampled at ``fps`` with independent Gaussian tracking noise
    (``position_noise`` m, ``angle_noise`` rad) drawn from ``numpy.random.default_rng(seed)``.
    The true pose is continuous across dwells; theta is reported wrapped to (-pi, pi].
    """
    rng = np.random.default_rng(seed)
    per = max(round(dwell * fps), 3)
    n = per * np.size(frequencies)
    t = np.arange(n) / fps
    f = np.repeat(np.asarray(frequencies, dtype=float), per)
    rates = [np.repeat(np.asarray(v, dtype=float), per) for v in (vx, vy, omega)]
    # integrate the piecewise-constant rates so that the pose does not jump between dwells
    pose = [np.r_[0.0, np.cumsum(r[:-1] / fps)] for r in rates]
    x = pose[0] + rng.normal(0.0, position_noise, n)
    y = pose[1] + rng.normal(0.0, position_noise, n)
    theta = np.angle(np.exp(1j * (pose[2] + rng.normal(0.0, angle_noise, n))))
    return TrackingLog(t, x, y, theta, f)


def write_tracking_csv(path: str | Path, log: TrackingLog, comments: tuple[str, ...] = ()) -> None:
    """Write ``log`` as a CSV in s, um, um, deg and Hz, after ``#`` comment lines."""
    lines = [f"# {c}" for c in comments]
    lines.append("time [s],x [um],y [um],theta [deg],frequency [Hz]")
    for row in zip(
        log.time, log.x * 1e6, log.y * 1e6, np.degrees(log.theta), log.frequency, strict=True
    ):
        lines.append(",".join(f"{v:.9g}" for v in row))
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
