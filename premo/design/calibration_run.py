"""The calibration loop: contract the free box to a fixed point, the q-relaxed set, the
smallest conflicting measurements, and the result object (:class:`Calibration`).

See :mod:`premo.design.calibration` for the contractions.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.design.calibration import CalibrationProblem, hull_relaxed, lp_bounds
from premo.design.calibration_data import Measurements
from premo.interval import Interval

Float = NDArray[np.float64]
#: called after each sweep of the fixed point with (sweep, relative width left)
Progress = Callable[[int, float], None]

__all__ = ["Calibration", "calibrate", "conflicting_set", "contract_box"]


@dataclass
class Calibration:
    """The result of :func:`calibrate`.

    Attributes
    ----------
    names : tuple of str
        The free parameters.
    units : tuple of str
        Their units (model length unit, rad, 1 for axis directions).
    prior : Interval, shape (n,)
        The model's box of the free parameters (axes normalised).
    box : Interval, shape (n,)
        Every free parameter vector consistent with all the measurements (or, with
        ``q > 0``, with all but at most ``q``) lies in it; all NaN when none is.
    consistent : bool
        Whether the box is not empty.
    conflict : tuple of int
        When inconsistent: indices of a set of measurements that conflict, from which no
        measurement can be dropped without the conflict going unproven.
    sweeps : int
    q : int
    rows : tuple of int
        The file line of each measurement.
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    prior: Interval
    box: Interval
    consistent: bool
    sweeps: int
    q: int
    rows: tuple[int, ...]
    conflict: tuple[int, ...] = ()
    extra: dict[str, Any] = field(default_factory=dict)

    def shrink(self) -> Float:
        """Width of the box over the prior's, per parameter."""
        w0 = np.asarray(self.prior.hi - self.prior.lo)
        w = np.asarray(self.box.hi - self.box.lo)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(w0 > 0, w / w0, 1.0)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo calibrate``."""
        params = []
        ratio = self.shrink()
        for i, n in enumerate(self.names):
            params.append(
                {
                    "name": n,
                    "unit": self.units[i],
                    "prior": [float(self.prior.lo[i]), float(self.prior.hi[i])],
                    "contracted": None
                    if not self.consistent
                    else [float(self.box.lo[i]), float(self.box.hi[i])],
                    "width_ratio": None if not self.consistent else float(ratio[i]),
                }
            )
        out: dict[str, Any] = {
            "consistent": self.consistent,
            "q": self.q,
            "measurements": len(self.rows),
            "sweeps": self.sweeps,
            "parameters": params,
            "conflicting_rows": [self.rows[i] for i in self.conflict],
        }
        out.update(self.extra)
        return out


def _units(problem: CalibrationProblem) -> tuple[str, ...]:
    model = problem.chain.model
    kinds = {"length": model.length_unit, "angle": "rad", "direction": "1", "number": "1"}
    out = []
    for c in problem.layout.free:
        kind = problem.chain.parameters[c].kind
        name = problem.chain.names[c]
        if kind == "pitch":
            out.append(f"{model.length_unit}/rad")
        elif kind == "number" and (name == "dT" or name.startswith("dT_")):
            out.append("K")  # a temperature of the thermal section: a deviation in K
        else:
            out.append(kinds.get(kind, "1"))
    return tuple(out)


def contract_box(
    problem: CalibrationProblem,
    data: Measurements,
    box: Interval | None = None,
    q: int = 0,
    tol: float = 1e-3,
    max_sweeps: int = 50,
    progress: Progress | None = None,
    stop: Callable[[], bool] | None = None,
    polish: int = 2,
) -> tuple[Interval, int]:
    """Contract ``box`` (the prior by default) to a fixed point; (box, sweeps).

    A sweep is the per-measurement forward-backward contraction followed by the linear
    relaxation over all the measurements (:class:`CalibrationProblem`); it stops when a
    sweep narrows the total relative width by less than ``tol``, after ``max_sweeps``, or
    when ``stop`` answers true (the box is then still sound). With ``q > 0`` both steps
    keep what all but at most ``q`` measurements allow. Then up to ``polish`` sweeps bound
    the parameters by linear programming (:func:`~premo.design.calibration.lp_bounds`;
    not with ``q > 0``).
    """
    nf = problem.nf
    x = problem.prior[:nf] if box is None else box
    w0 = np.asarray(problem.prior.hi[:nf] - problem.prior.lo[:nf])
    scale = np.where(w0 > 0, w0, 1.0)
    sweeps = 0
    for sweeps in range(1, max_sweeps + 1):
        before = float(np.sum((x.hi - x.lo) / scale))
        x = _sweep(problem, data, x, q)
        if np.isnan(x.lo).any():
            return x, sweeps
        after = float(np.sum((x.hi - x.lo) / scale))
        if progress is not None:
            progress(sweeps, after / max(float(nf), 1.0))
        if before - after <= tol * max(before, 1e-300) or (stop is not None and stop()):
            break
    for _ in range(polish if q == 0 else 0):
        if stop is not None and stop():
            break
        before = float(np.sum((x.hi - x.lo) / scale))
        x = _polish(problem, data, x)
        sweeps += 1
        if np.isnan(x.lo).any():
            break
        after = float(np.sum((x.hi - x.lo) / scale))
        if progress is not None:
            progress(sweeps, after / max(float(nf), 1.0))
        if before - after <= tol * max(before, 1e-300):
            break
    return x, sweeps


def _polish(problem: CalibrationProblem, data: Measurements, x: Interval) -> Interval:
    """One sweep with the linear-programming bounds."""
    nf = problem.nf
    rows = problem.contract_rows(problem.rows(x, data), data)
    if np.isnan(rows.lo).any():
        return _empty(nf)
    rows.lo[:, :nf], rows.hi[:, :nf] = x.lo, x.hi
    b = lp_bounds(problem.linear_system(rows, data))
    lo, hi = np.maximum(b.lo, x.lo), np.minimum(b.hi, x.hi)
    if np.isnan(b.lo).any() or np.any(~(lo <= hi)):
        return _empty(nf)
    return Interval(lo, hi)


def _empty(n: int) -> Interval:
    return Interval(np.full(n, np.nan), np.full(n, np.nan))


def _sweep(problem: CalibrationProblem, data: Measurements, x: Interval, q: int) -> Interval:
    nf = problem.nf
    rows = problem.contract_rows(problem.rows(x, data), data)
    lo, hi = hull_relaxed(rows.lo[:, :nf], rows.hi[:, :nf], q)
    if np.isnan(lo).any():
        return _empty(nf)
    x = Interval(np.maximum(lo, x.lo), np.minimum(hi, x.hi))
    # the measurements' own boxes (joints, nuisance) as contracted, the common free box
    alive = ~np.isnan(rows.lo).any(axis=1)
    keep = np.flatnonzero(alive)
    if len(keep) < len(data) - q:
        return _empty(nf)
    sub = data.subset(keep)
    r = Interval(rows.lo[keep], rows.hi[keep])
    r.lo[:, :nf], r.hi[:, :nf] = x.lo, x.hi
    exact, relaxed = problem.linear_bounds(r, sub, max(0, q - (len(data) - len(keep))))
    b = exact if q == 0 else relaxed
    lo2, hi2 = np.maximum(b.lo, x.lo), np.minimum(b.hi, x.hi)
    if np.any(~(lo2 <= hi2)):
        return _empty(nf)
    return Interval(lo2, hi2)


def conflicting_set(
    problem: CalibrationProblem, data: Measurements, max_sweeps: int = 50
) -> tuple[int, ...]:
    """A set of measurements proven inconsistent from which none can be dropped without
    the proof failing (a deletion filter: each measurement in turn is left out for good
    when the rest still conflict). Empty when all the measurements are not proven
    inconsistent."""

    def inconsistent(keep: Sequence[int]) -> bool:
        box, _ = contract_box(problem, data.subset(list(keep)), max_sweeps=max_sweeps, polish=0)
        return bool(np.isnan(box.lo).any())

    members = list(range(len(data)))
    if not inconsistent(members):
        return ()
    # a measurement that conflicts with the prior alone is a conflict by itself
    rows = problem.contract_rows(problem.rows(problem.prior[: problem.nf], data), data)
    alone = np.flatnonzero(np.isnan(rows.lo).any(axis=1))
    if alone.size:
        return (int(alone[0]),)
    i = 0
    while i < len(members):
        trial = members[:i] + members[i + 1 :]
        if trial and inconsistent(trial):
            members = trial
        else:
            i += 1
    return tuple(members)


def calibrate(
    problem: CalibrationProblem,
    data: Measurements,
    q: int = 0,
    tol: float = 1e-3,
    max_sweeps: int = 50,
    progress: Progress | None = None,
    stop: Callable[[], bool] | None = None,
    polish: int = 2,
) -> Calibration:
    """The free parameters consistent with the measurements (see :func:`contract_box`);
    when none is, the smallest conflicting set of measurements
    (:func:`conflicting_set`)."""
    if q < 0 or q >= len(data):
        from premo.errors import PremoError

        raise PremoError(f"--outliers: expected 0 <= q < {len(data)} measurements, got {q}")
    box, sweeps = contract_box(problem, data, None, q, tol, max_sweeps, progress, stop, polish)
    ok = not bool(np.isnan(box.lo).any())
    conflict = () if ok or q else conflicting_set(problem, data, max_sweeps)
    nf = problem.nf
    extra: dict[str, Any] = {"length_unit": problem.chain.model.length_unit}
    if ok and q:
        # a measurement that no vector of the relaxed box fits is an outlier for sure
        rows = problem.contract_rows(problem.rows(box, data), data)
        dead = np.flatnonzero(np.isnan(rows.lo).any(axis=1))
        extra["outliers"] = [data.rows[i] for i in dead]
    return Calibration(
        names=problem.names,
        units=_units(problem),
        prior=problem.prior[:nf],
        box=box,
        consistent=ok,
        sweeps=sweeps,
        q=q,
        rows=data.rows,
        conflict=conflict,
        extra=extra,
    )
