"""A precision map: the guaranteed pose-error bound on a grid of configurations.

For every configuration of the grid the pose bounds of :func:`premo.analysis.bounds.bounds`
give an interval box of the tool point (and of the orientation-error rotation vector); the
map's value is an upper bound, computed in outward-rounded interval arithmetic, of the
Euclidean distance of every point of that box from the nominal tool point (or of the
rotation angle of every rotation vector of the orientation box). So every pose the real
machine can take at that configuration lies within the map's value of the nominal one.

The grid is evaluated in chunks; ``mapper`` runs the chunks (in order, one process by
default; the command line passes a Dask map for ``--workers``), and every configuration
gets the same bits in any chunk (the bounds take no decision over a batch).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.analysis.bounds import bounds
from premo.errors import PremoError
from premo.interval import Interval
from premo.interval import arithmetic as ar
from premo.kinematics.chain import Chain

__all__ = ["QUANTITIES", "GridAxis", "PrecisionMap", "grid_configs", "norm_bound", "precision_map"]

Float = npt.NDArray[np.float64]

#: what a map shows: the tool point's distance from nominal, or the rotation angle
QUANTITIES = ("position", "orientation")

#: configurations per chunk (a chunk is one batch of the bounds)
CHUNK = 2000
#: the largest grid (its configurations alone take n_joints * 8 bytes each)
MAX_CONFIGS = 4_000_000


@dataclass(frozen=True)
class GridAxis:
    """One joint swept over ``n`` evenly spaced values from ``lo`` to ``hi`` (model units)."""

    name: str
    lo: float
    hi: float
    n: int

    def values(self) -> Float:
        """The ``n`` values, shape (n,)."""
        return np.linspace(self.lo, self.hi, self.n)


@dataclass(frozen=True)
class PrecisionMap:
    """The map (see the module docstring).

    Attributes
    ----------
    axes : tuple of GridAxis
        The swept joints; the grid is their product, first axis slowest.
    configs : ndarray, shape (N, n_joints)
        Model units, ``N`` the product of the axes' counts.
    nominal : ndarray, shape (N, 3)
        Nominal tool points, model length unit.
    bound : ndarray, shape (N,)
        Guaranteed error bound: model length unit (position) or rad (orientation).
    quantity : {"position", "orientation"}
    accuracy : float or None
        Required accuracy, in the unit of ``bound``.
    method : str
    seconds : float
    """

    axes: tuple[GridAxis, ...]
    configs: Float
    nominal: Float
    bound: Float
    quantity: str
    accuracy: float | None
    method: str
    seconds: float

    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape, one entry per axis."""
        return tuple(a.n for a in self.axes)

    @property
    def guaranteed(self) -> npt.NDArray[np.bool_]:
        """Where the bound meets the accuracy (all False without one), shape (N,)."""
        if self.accuracy is None:
            return np.zeros(self.bound.shape, dtype=bool)
        return np.asarray(self.bound <= self.accuracy)

    def to_dict(self, length_unit: str) -> dict[str, Any]:
        """The JSON form (``premo analyze --grid --json``); lengths in ``length_unit``,
        angles of ``bound`` in rad."""
        unit = length_unit if self.quantity == "position" else "rad"
        good = self.guaranteed
        return {
            "quantity": self.quantity,
            "unit": unit,
            "accuracy": self.accuracy,
            "method": self.method,
            "grid": [{"name": a.name, "lo": a.lo, "hi": a.hi, "n": a.n} for a in self.axes],
            "summary": {
                "configurations": int(self.bound.size),
                "bound_min": float(self.bound.min()),
                "bound_max": float(self.bound.max()),
                "guaranteed": int(good.sum()) if self.accuracy is not None else None,
                "seconds": self.seconds,
            },
            "points": [
                {
                    "config": self.configs[i].tolist(),
                    "nominal": self.nominal[i].tolist(),
                    "bound": float(self.bound[i]),
                    "guaranteed": bool(good[i]) if self.accuracy is not None else None,
                }
                for i in range(self.bound.size)
            ],
        }


def grid_configs(chain: Chain, axes: Sequence[GridAxis], base: Float | None = None) -> Float:
    """The grid's configurations, shape (N, n_joints), model units: the product of the
    axes (first slowest), the other joints at ``base`` (zeros by default)."""
    names = chain.model.joint_names
    for a in axes:
        if a.name not in names:
            raise PremoError(f"--grid: unknown joint {a.name!r}; joints are: {', '.join(names)}")
        if a.n < 1:
            raise PremoError(f"--grid {a.name}: N must be >= 1, got {a.n}")
    if len({a.name for a in axes}) != len(axes):
        raise PremoError("--grid: each joint at most once")
    total = int(np.prod([a.n for a in axes], dtype=object))
    if total > MAX_CONFIGS:
        raise PremoError(f"--grid: at most {MAX_CONFIGS:,} configurations, got {total:,}")
    row = np.zeros(chain.n_joints) if base is None else np.asarray(base, dtype=float)
    mesh = np.meshgrid(*(a.values() for a in axes), indexing="ij")
    configs = np.tile(row, (mesh[0].size, 1))
    for a, m in zip(axes, mesh, strict=True):
        configs[:, names.index(a.name)] = m.reshape(-1)
    return configs


def norm_bound(box: Interval, centre: Float) -> Float:
    """An upper bound of ``|x - centre|`` (Euclidean, last axis) over the box, rounded
    outward: box ``(..., 3)``, centre broadcastable, result ``(...)``."""
    diff = ar.sub(box, Interval(centre, centre))
    mag = np.maximum(np.abs(diff.lo), np.abs(diff.hi))
    m = Interval(mag, mag)
    total = ar.add(ar.add(ar.sqr(m[..., 0]), ar.sqr(m[..., 1])), ar.sqr(m[..., 2]))
    return np.asarray(ar.sqrt(total).hi, dtype=float)


def _chunk(chain: Chain, configs: Float, method: str, quantity: str) -> tuple[Float, Float]:
    b = bounds(chain, configs, method=method)
    nominal = b.nominal[:, :3, 3]
    if quantity == "orientation":
        return nominal, norm_bound(b.orientation_error, np.zeros(3))
    return nominal, norm_bound(b.position, nominal)


class _ChunkTask:
    """One chunk's work, picklable for Dask workers."""

    def __init__(self, chain: Chain, method: str, quantity: str) -> None:
        self.chain, self.method, self.quantity = chain, method, quantity

    def __call__(self, configs: Float) -> tuple[Float, Float]:
        return _chunk(self.chain, configs, self.method, self.quantity)


def _serial(func: Callable[[Float], Any], items: Iterable[Float]) -> list[Any]:
    return [func(item) for item in items]


def precision_map(
    chain: Chain,
    axes: Sequence[GridAxis],
    base: Float | None = None,
    *,
    quantity: str = "position",
    accuracy: float | None = None,
    method: str = "auto",
    chunk: int = CHUNK,
    mapper: Callable[[Callable[[Float], Any], list[Float]], list[Any]] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> PrecisionMap:
    """The guaranteed error bound on the grid of ``axes`` (see the module docstring).

    Parameters
    ----------
    chain : Chain
    axes : sequence of GridAxis
        One or more joints to sweep; the others stay at ``base``.
    base : ndarray, shape (n_joints,), optional
        Model units; zeros by default.
    quantity : {"position", "orientation"}
    accuracy : float, optional
        Required accuracy (model length unit, or rad for orientation).
    method : str
        A bounds method (:data:`premo.analysis.bounds.METHODS`).
    chunk : int
        Configurations per batch.
    mapper : callable, optional
        ``mapper(func, chunks) -> results`` in order (one process by default).
    progress : callable, optional
        ``progress(done, total)`` after each group of chunks (one process: each chunk).
    """
    import time

    if quantity not in QUANTITIES:
        raise PremoError(f"quantity: one of {', '.join(QUANTITIES)} (got {quantity!r})")
    t0 = time.perf_counter()
    configs = grid_configs(chain, axes, base)
    parts = [configs[i : i + chunk] for i in range(0, len(configs), chunk)]
    task = _ChunkTask(chain, method, quantity)
    results: list[tuple[Float, Float]] = []
    if mapper is None:
        for part in parts:
            results.extend(_serial(task, [part]))
            if progress is not None:
                progress(sum(len(r[1]) for r in results), len(configs))
    else:
        results = mapper(task, parts)
        if progress is not None:
            progress(len(configs), len(configs))
    nominal = np.concatenate([r[0] for r in results])
    bound = np.concatenate([r[1] for r in results])
    seconds = time.perf_counter() - t0
    return PrecisionMap(tuple(axes), configs, nominal, bound, quantity, accuracy, method, seconds)
