"""Measurements for set-membership calibration: a CSV file of commanded configurations and
measured tool positions, each with its bounded error, read exactly in the model's units.

One row per pose. The header names every column with its unit in brackets, as the other
CSV files premo reads (``# `` lines are comments)::

    theta1 [deg],theta1_tol [deg],...,x [mm],y [mm],z [mm],x_tol [um],y_tol [um],z_tol [um]

- ``<joint> [unit]`` is the commanded joint value and ``<joint>_tol [unit]`` the encoder's
  resolution: the joint stood somewhere in ``value +- tol`` (an angle for revolute and
  helical joints, a length for prismatic ones);
- ``x, y, z [unit]`` is the measured tool point and ``x_tol, y_tol, z_tol [unit]`` the
  sensor's uncertainty (camera resolution, laser-tracker accuracy): the true point lies in
  ``value +- tol`` on each axis.

Every cell is a plain decimal number; it is read exactly, multiplied by the exact unit
factor and rounded outward once, so the boxes hold what was written.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.errors import ModelError
from premo.interval.exact import Exact
from premo.kinematics.manipulator import Model
from premo.units import QuantityError, parse_exact

Float = NDArray[np.float64]
_HEADER = re.compile(r"^\s*([A-Za-z_][\w.]*)\s*\[(.+)\]\s*$")
AXES = ("x", "y", "z")
#: the optional orientation columns: R = Rz(yaw) Ry(pitch) Rx(roll), within angle_tol
ORIENTATION = ("roll", "pitch", "yaw", "angle_tol")

__all__ = ["Measurements", "read_measurements", "simulate", "write_measurements"]


@dataclass(frozen=True)
class Measurements:
    """Poses measured on a machine, internal units (rad, the model's length unit).

    Attributes
    ----------
    q_lo, q_hi : ndarray, shape (M, n_joints)
        Enclosure of the joint values the machine stood at (commanded +- resolution).
    q : ndarray, shape (M, n_joints)
        The commanded values (nearest floats).
    y_lo, y_hi : ndarray, shape (M, 3)
        Enclosure of the true tool point (measured +- sensor uncertainty).
    y : ndarray, shape (M, 3)
        The measured points (nearest floats).
    rows : tuple of int
        The file line of each measurement (for reports).
    source : str
    """

    q_lo: Float
    q_hi: Float
    q: Float
    y_lo: Float
    y_hi: Float
    y: Float
    rows: tuple[int, ...]
    source: str = "<arrays>"
    #: (M, 9) enclosure of the true tool rotation's entries, row-major, when the file
    #: gives orientations; and the measured roll, pitch, yaw (M, 3), rad
    r_lo: Float | None = None
    r_hi: Float | None = None
    rpy: Float | None = None

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def subset(self, keep: NDArray[np.intp] | list[int]) -> Measurements:
        """The measurements ``keep`` (indices), in that order."""
        k = np.asarray(keep, dtype=np.intp)
        rows = tuple(self.rows[i] for i in k)
        pick = (None if a is None else a[k] for a in (self.r_lo, self.r_hi, self.rpy))
        return Measurements(
            self.q_lo[k],
            self.q_hi[k],
            self.q[k],
            self.y_lo[k],
            self.y_hi[k],
            self.y[k],
            rows,
            self.source,
            *pick,
        )


def _text_rows(path: str | Path) -> list[tuple[int, list[str]]]:
    """(line number, cells) of the non-comment lines; binary and unreadable files refused."""
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise ModelError(source, "(file)", f"a readable CSV file ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ModelError(
            source, "(file)", f"a UTF-8 text CSV file (byte at offset {exc.start} is not)"
        ) from None
    if "\0" in text:
        raise ModelError(source, "(file)", "a text CSV file, not a binary one (NUL byte)")
    numbered = [
        (n, line)
        for n, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    try:
        cells = list(csv.reader(line for _, line in numbered))
    except csv.Error as exc:
        raise ModelError(source, "(file)", f"a CSV file ({exc})") from None
    return [(n, c) for (n, _), c in zip(numbered, cells, strict=True)]


def _columns(model: Model) -> dict[str, str]:
    """Every column a measurement file must have and the kind of its unit."""
    kinds: dict[str, str] = {}
    for j in model.joints:
        kind = "angle" if j.is_angular else "length"
        kinds[j.name] = kinds[f"{j.name}_tol"] = kind
    for a in AXES:
        kinds[a] = kinds[f"{a}_tol"] = "length"
    for a in ORIENTATION:
        kinds[a] = "angle"
    return kinds


def _header(source: str, header: list[str], model: Model) -> dict[str, tuple[int, Exact]]:
    """Column index and exact unit factor (to internal units) of every column."""
    wanted = _columns(model)
    found: dict[str, tuple[int, Exact]] = {}
    for i, col in enumerate(header):
        m = _HEADER.match(col)
        name = m.group(1) if m else col.strip()
        if m is None or name not in wanted:
            raise ModelError(
                source,
                "header",
                f"expected columns 'NAME [unit]' with NAME one of {', '.join(wanted)}; "
                f"got {col.strip()!r}",
            )
        if name in found:
            raise ModelError(source, f"header.{name}", "expected each column once")
        kind = wanted[name]
        try:
            factor = parse_exact(f"1 {m.group(2)}", kind, model.length_unit, model.angle_unit)  # type: ignore[arg-type]
        except QuantityError:
            raise ModelError(
                source, f"header.{name}", f"expected a unit of {kind}, got {m.group(2)!r}"
            ) from None
        found[name] = (i, factor)
    optional = ORIENTATION if not any(n in found for n in ORIENTATION) else ()
    missing = [n for n in wanted if n not in found and n not in optional]
    if missing:
        raise ModelError(
            source,
            "header",
            f"expected a column '{missing[0]} [unit]' (missing: {', '.join(missing)})",
        )
    return found


def _cell(source: str, line: int, name: str, text: str, tol: bool) -> Exact:
    """A cell as the exact decimal it is (a tolerance must be >= 0)."""
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise ModelError(source, f"row {line}.{name}", f"expected a finite number, got {text!r}")
    if tol and value < 0:
        raise ModelError(source, f"row {line}.{name}", f"expected a tolerance >= 0, got {text!r}")
    return Exact(Fraction(text.strip()), Fraction(text.strip()))


def _box(
    source: str, line: int, cells: list[str], cols: dict[str, tuple[int, Exact]], name: str
) -> tuple[float, float, float]:
    """``value +- tol`` of column ``name`` in a row, enclosed, and the value's float."""
    i, factor = cols[name]
    value = _cell(source, line, name, cells[i], False) * factor
    ti, tf = cols[f"{name}_tol"]
    tol = _cell(source, line, f"{name}_tol", cells[ti], True) * tf
    lo, hi = (value + Exact(-tol.hi, tol.hi)).enclose()
    return lo, hi, value.nearest()


def read_measurements(path: str | Path, model: Model) -> Measurements:
    """Read a measurement CSV file (see the module docstring) for ``model``.

    Raises
    ------
    ModelError
        Naming the file, the header field or the row and column, and what was expected: a
        missing, unknown or repeated column, a unit of the wrong kind, a cell that is not a
        finite number, a negative tolerance, a file without data rows.
    """
    source = str(path)
    rows = _text_rows(path)
    if not rows:
        raise ModelError(source, "header", "expected a header of columns 'NAME [unit]'")
    cols = _header(source, rows[0][1], model)
    names = [j.name for j in model.joints]
    nj = len(names)
    m = len(rows) - 1
    q_lo, q_hi, q = np.empty((m, nj)), np.empty((m, nj)), np.empty((m, nj))
    y_lo, y_hi, y = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
    a_lo, a_hi = np.empty((m, 4)), np.empty((m, 4))
    for r, (line, cells) in enumerate(rows[1:]):
        if len(cells) != len(rows[0][1]):
            raise ModelError(
                source, f"row {line}", f"expected {len(rows[0][1])} cells, got {len(cells)}"
            )

        for k, name in enumerate(names):
            q_lo[r, k], q_hi[r, k], q[r, k] = _box(source, line, cells, cols, name)
        for k, name in enumerate(AXES):
            y_lo[r, k], y_hi[r, k], y[r, k] = _box(source, line, cells, cols, name)
        if "roll" in cols:
            for k, name in enumerate(ORIENTATION):
                i, factor = cols[name]
                value = _cell(source, line, name, cells[i], name == "angle_tol") * factor
                a_lo[r, k], a_hi[r, k] = value.enclose()
    if m == 0:
        raise ModelError(source, "rows", "expected at least one measurement row")
    lines = tuple(line for line, _ in rows[1:])
    if "roll" not in cols:
        return Measurements(q_lo, q_hi, q, y_lo, y_hi, y, lines, source)
    r_lo, r_hi = rotation_box(a_lo[:, :3], a_hi[:, :3], a_hi[:, 3])
    rpy = 0.5 * a_lo[:, :3] + 0.5 * a_hi[:, :3]
    return Measurements(q_lo, q_hi, q, y_lo, y_hi, y, lines, source, r_lo, r_hi, rpy)


def rotation_box(ang_lo: Float, ang_hi: Float, delta: Float) -> tuple[Float, Float]:
    """Entries (M, 9) that hold every rotation within angle ``delta`` (M,) of
    ``Rz(yaw) Ry(pitch) Rx(roll)`` for roll, pitch, yaw (M, 3) in their boxes: each entry
    of ``R_meas E`` differs from ``R_meas``'s by at most ``|E - I| = 2 sin(delta / 2)``."""
    from premo import interval
    from premo.interval import Interval

    a = Interval(ang_lo, ang_hi)
    c, s = interval.cos(a), interval.sin(a)
    cr, cp, cy = c[:, 0], c[:, 1], c[:, 2]
    sr, sp, sy = s[:, 0], s[:, 1], s[:, 2]
    entries = [
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    ]  # fmt: skip
    half = interval.mul(Interval(delta, delta.copy()), 0.5)
    e = interval.mul(interval.sin(half), 2.0)
    widen = Interval(-e.hi, e.hi)
    lo = np.stack([(x + widen).lo for x in entries], axis=-1)
    hi = np.stack([(x + widen).hi for x in entries], axis=-1)
    return lo, hi


def simulate(
    chain: Any,
    parameters: Float,
    configs: Float,
    encoder_tol: float,
    sensor_tol: float,
    rng: np.random.Generator,
    angle_tol: float | None = None,
) -> Measurements:
    """Measurements of a machine whose true parameter vector is ``parameters`` (internal
    units): each joint stands within ``encoder_tol`` (internal units) of its commanded
    value ``configs`` (M, n_joints, internal units) and each measured coordinate is within
    ``sensor_tol`` (model length unit) of the true point, both drawn uniformly; with
    ``angle_tol`` (rad) also the tool's orientation, within that angle. For planning
    experiments and for tests."""
    from premo.interval.ctx import fp

    q = np.asarray(configs, dtype=np.float64)
    m = q.shape[0]
    # drawn a few ulps inside the bounds: the decimals a file holds are within half an ulp
    # of the floats, so the file's boxes hold the truth too
    q_in = encoder_tol - 8 * np.spacing(np.abs(q) + encoder_tol)
    actual = q + rng.uniform(-1.0, 1.0, q.shape) * np.maximum(q_in, 0.0)
    pos = chain.position(fp, np.asarray(parameters)[None, :], actual)
    true = np.stack([np.broadcast_to(c, (m,)) for c in pos], axis=-1)
    y_in = sensor_tol - 8 * np.spacing(np.abs(true) + sensor_tol)
    y = true + rng.uniform(-1.0, 1.0, true.shape) * np.maximum(y_in, 0.0)
    # the boxes of the decimals a file would hold are a few ulps wider: widen likewise
    ql, qh = np.nextafter(q - encoder_tol, -np.inf), np.nextafter(q + encoder_tol, np.inf)
    yl, yh = np.nextafter(y - sensor_tol, -np.inf), np.nextafter(y + sensor_tol, np.inf)
    rows = tuple(range(2, m + 2))
    if angle_tol is None:
        return Measurements(ql, qh, q, yl, yh, y, rows)
    from scipy.spatial.transform import Rotation

    rot, _ = chain.pose(fp, np.asarray(parameters)[None, :], actual)
    r = np.stack([np.stack([np.broadcast_to(x, (m,)) for x in row], -1) for row in rot], -2)
    axis = rng.normal(size=(m, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    # a sensor error within the angle (a margin for the decimals a file holds)
    err = Rotation.from_rotvec(axis * rng.uniform(0, angle_tol * (1 - 1e-9) - 1e-12, (m, 1)))
    rpy = (Rotation.from_matrix(r) * err).as_euler("xyz")
    r_lo, r_hi = rotation_box(rpy, rpy.copy(), np.full(m, angle_tol))
    return Measurements(ql, qh, q, yl, yh, y, rows, "<arrays>", r_lo, r_hi, rpy)


def write_measurements(path: str | Path, model: Model, data: Measurements, tol: Float) -> None:
    """Write ``data`` as a measurement CSV file (joint values in rad or the model length
    unit, points in the model length unit); ``tol`` = (encoder, sensor[, angle])
    half-widths (the angle in rad, with orientations). The
    decimals are the floats' shortest forms, the tolerances rounded up."""
    lu = model.length_unit
    head: list[str] = []
    for j in model.joints:
        u = "rad" if j.is_angular else lu
        head += [f"{j.name} [{u}]", f"{j.name}_tol [{u}]"]
    head += [f"{a} [{lu}]" for a in AXES] + [f"{a}_tol [{lu}]" for a in AXES]
    if data.rpy is not None:
        head += [f"{a} [rad]" for a in ORIENTATION]
    up = [repr(math.nextafter(float(t), math.inf)) for t in tol]
    lines = [",".join(head)]
    for r in range(len(data)):
        cells = []
        for k in range(data.q.shape[1]):
            cells += [repr(float(data.q[r, k])), up[0]]
        cells += [repr(float(v)) for v in data.y[r]] + [up[1]] * 3
        if data.rpy is not None:
            cells += [repr(float(v)) for v in data.rpy[r]] + [up[2]]
        lines.append(",".join(cells))
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
