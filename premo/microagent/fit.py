"""Identify a first-order thermal time constant from tip deflection vs laser on-time.

Thesis section 7.4 (fig. 7.20): a chevron actuator is pulsed with period ``P`` and growing
on-times ``t_on``; its peak tip deflection saturates once ``t_on`` is a few time constants. For
a first-order (single RC node, eq. 7.12) actuator whose deflection is proportional to its
temperature rise, the peak of the periodic response is

    d(t_on) = d_max (1 - exp(-t_on / tau)) / (1 - exp(-P / tau))

(the denominator is the carry-over from the previous pulse; it is 1 when the actuator cools
fully between pulses). ``d_max`` and ``tau`` are fitted by nonlinear least squares
(:func:`scipy.optimize.curve_fit`); the confidence intervals are the linearised ones,
``estimate +- t_{n-2, (1+level)/2} * standard error``.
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
from scipy.optimize import curve_fit

from premo.errors import ModelError, PremoError
from premo.units import parse_quantity

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TauFit:
    """Result of :func:`fit_time_constant` (SI: s and m).

    Attributes
    ----------
    tau, tau_interval : float, (float, float)
        Time constant and its confidence interval, s.
    max_deflection, max_deflection_interval : float, (float, float)
        Saturated deflection ``d_max`` and its interval, m.
    level : float
        Confidence level of the intervals.
    residual_rms : float
        Root-mean-square residual, m.
    settling_time : float
        ``tau ln 100``: on-time to reach 99 % of the saturated deflection, s.
    points : int
        Number of measurements fitted.
    """

    tau: float
    tau_interval: tuple[float, float]
    max_deflection: float
    max_deflection_interval: tuple[float, float]
    level: float
    residual_rms: float
    settling_time: float
    points: int = 0

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo agent fit-tau`` (s and m)."""
        return {
            "tau": self.tau,
            "tau_interval": list(self.tau_interval),
            "time_unit": "s",
            "max_deflection": self.max_deflection,
            "max_deflection_interval": list(self.max_deflection_interval),
            "length_unit": "m",
            "level": self.level,
            "settling_time": self.settling_time,
            "residual_rms": self.residual_rms,
            "points": self.points,
        }


def first_order_peaks(
    on_times: ArrayLike, tau: float, max_deflection: float, period: float = math.inf
) -> FloatArray:
    """Peak deflection of a first-order actuator pulsed with on-times ``t_on`` (s), in m."""
    t = np.asarray(on_times, dtype=float)
    carry = 1.0 if math.isinf(period) else -math.expm1(-period / tau)
    return max_deflection * -np.expm1(-t / tau) / carry


def fit_time_constant(
    on_times: ArrayLike, deflections: ArrayLike, period: float = math.inf, level: float = 0.95
) -> TauFit:
    """Fit ``tau`` and ``d_max`` to peak deflections measured at several on-times.

    Parameters
    ----------
    on_times : array_like, shape (m,)
        Laser on-time per pulse, s, > 0 (at least 3 distinct values).
    deflections : array_like, shape (m,)
        Measured peak tip deflection, m.
    period : float
        Pulse period, s (``inf``: the actuator cools fully between pulses).
    level : float
        Confidence level in (0, 1).

    Raises
    ------
    PremoError
        Too few points, non-positive on-times, or a fit that does not converge.
    """
    t = np.asarray(on_times, dtype=float)
    d = np.asarray(deflections, dtype=float)
    if t.shape != d.shape or t.ndim != 1:
        raise PremoError("on-times and deflections must be 1-D arrays of equal length")
    if np.unique(t).size < 3:
        raise PremoError("fit-tau needs at least 3 distinct on-times")
    if not np.all(np.isfinite(t) & (t > 0)) or not np.all(np.isfinite(d)):
        raise PremoError("on-times must be positive and finite, and deflections finite")
    if not 0 < level < 1:
        raise PremoError(f"the confidence level must lie in (0, 1), got {level}")
    # start: d_max from the largest reading, tau from where 63 % of it is first reached
    d0 = float(np.max(d))
    order = np.argsort(t)
    above = t[order][d[order] >= 0.632 * d0]
    tau0 = float(above[0]) if above.size else float(np.median(t))

    def model(tt: FloatArray, tau: float, dmax: float) -> FloatArray:
        return first_order_peaks(tt, tau, dmax, period)

    try:
        popt, pcov = curve_fit(
            model, t, d, p0=(tau0, d0), bounds=([1e-12, -np.inf], [np.inf, np.inf]), maxfev=10_000
        )
    except (RuntimeError, ValueError) as exc:
        raise PremoError(f"the first-order fit did not converge ({exc})") from None
    dof = max(t.size - 2, 1)
    resid = d - model(t, *popt)
    se = np.sqrt(np.clip(np.diag(pcov), 0.0, np.inf))
    q = float(stats.t.ppf(0.5 + level / 2, dof))
    tau, dmax = (float(v) for v in popt)
    return TauFit(
        tau=tau,
        tau_interval=(float(tau - q * se[0]), float(tau + q * se[0])),
        max_deflection=dmax,
        max_deflection_interval=(float(dmax - q * se[1]), float(dmax + q * se[1])),
        level=level,
        residual_rms=float(np.sqrt(np.mean(resid**2))),
        settling_time=tau * math.log(100.0),
        points=int(t.size),
    )


_HEADER = re.compile(r"^\s*([A-Za-z_][\w ]*?)\s*\[(.+)\]\s*$")


def read_deflection_csv(path: str | Path) -> tuple[FloatArray, FloatArray]:
    """Read ``on_time [unit], deflection [unit]`` columns; return on-times (s), deflections (m).

    Lines starting with ``#`` are comments. The header must state both units in brackets,
    e.g. ``on_time [ms],deflection [um]``.
    """
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelError(source, "(file)", f"a readable CSV file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ModelError(
            source,
            "(file)",
            f"a UTF-8 text CSV file; byte {exc.object[exc.start]:#04x} at offset {exc.start} "
            "is not UTF-8 (a binary file?)",
        ) from None
    if "\0" in text:
        raise ModelError(
            source, "(file)", f"a text CSV file; NUL byte at offset {text.index(chr(0))}"
        )
    lines = (
        line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")
    )
    try:
        rows = list(csv.reader(lines))
    except csv.Error as exc:
        raise ModelError(source, "(file)", f"a CSV file ({exc})") from None
    if not rows:
        raise ModelError(source, "header", "expected 'on_time [ms],deflection [um]'")
    header = rows[0]
    if len(header) != 2:
        raise ModelError(
            source,
            "header",
            f"expected two columns 'on_time [unit]' and 'deflection [unit]', got {len(header)}",
        )
    factors = []
    for col, (expect, dim) in zip(header, (("on_time", "s"), ("deflection", "m")), strict=True):
        m = _HEADER.match(col)
        if not m or m.group(1).strip() != expect:
            raise ModelError(
                source, "header", f"expected a column '{expect} [unit]', got {col.strip()!r}"
            )
        try:
            factors.append(parse_quantity(m.group(2), dim, source, f"header.{expect}"))
        except Exception:  # any reason the unit cannot be read gets this one message
            raise ModelError(
                source,
                f"header.{expect}",
                f"expected a unit of {'time' if dim == 's' else 'length'}, got {m.group(2)!r}",
            ) from None
    values = []
    for i, row in enumerate(rows[1:], start=2):
        try:
            if len(row) != 2:
                raise ValueError
            on, dev = float(row[0]), float(row[1])
        except ValueError:
            raise ModelError(source, f"row {i}", f"expected two numbers, got {row!r}") from None
        if not (math.isfinite(on) and on > 0 and math.isfinite(dev)):
            raise ModelError(
                source,
                f"row {i}",
                f"expected a positive finite on-time and a finite deflection, got {row!r}",
            )
        values.append((on, dev))
    if not values:
        raise ModelError(source, "rows", "expected at least one data row")
    arr = np.array(values)
    return arr[:, 0] * factors[0], arr[:, 1] * factors[1]
