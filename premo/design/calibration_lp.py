"""The linearised calibration constraints ``A d in R, d in D`` and what linear programming
proves about them, certified in interval arithmetic.

:class:`LinearSystem` holds a float matrix ``A`` (the midpoint of the interval Jacobian), an
interval right-hand side ``R`` (which absorbs the Jacobian's remainder over the box) and the
box ``D`` of ``d = x - c``. Every point of the calibrated set satisfies it. The linear
programmes are solved in floating point (:func:`scipy.optimize.linprog`, HiGHS); only their
dual multipliers ``y`` are used, in identities that hold for any ``y``:

- bound: ``u^T d = (u - A^T y)^T d + y^T (A d) >= min_D (u - A^T y)^T d + sum_i min(y_i R_i)``;
- infeasibility (Farkas): if ``y^T R`` and ``(A^T y)^T D`` are disjoint, no ``d`` exists.

Both right-hand sides are evaluated with outward rounding, so a wrong or inaccurate LP
solution can only make a bound weaker, never unsound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from premo import interval
from premo.interval import Interval

Float = NDArray[np.float64]

__all__ = ["LinearSystem"]


def _thin(x: Float) -> Interval:
    return Interval(x, x.copy())


@dataclass(frozen=True)
class LinearSystem:
    """``A (x - c) in R`` with ``x - c`` in ``D``.

    Attributes
    ----------
    a : ndarray, shape (M, m, n)
    rhs : Interval, shape (M, m)
    c : ndarray, shape (n,)
    d : Interval, shape (n,)
    """

    a: Float
    rhs: Interval
    c: Float
    d: Interval

    def _rows(self) -> tuple[Float, Float, Float]:
        n = self.d.shape[0]
        a = self.a.reshape(-1, n)
        lo = np.asarray(self.rhs.lo).reshape(-1)
        hi = np.asarray(self.rhs.hi).reshape(-1)
        ok = np.isfinite(lo) & np.isfinite(hi)
        return a[ok], lo[ok], hi[ok]

    def _certify(self, a: Float, lo: Float, hi: Float, y: Float, u: Float, d: Interval) -> float:
        """A rigorous lower bound of ``u^T d`` over the system, for multipliers ``y``."""
        g = _thin(u) - interval.matmul(_thin(a.T.copy()), _thin(y[:, None]))[:, 0]
        total = interval.dot(g, d, axis=-1) + interval.dot(_thin(y), Interval(lo, hi), axis=-1)
        return float(total.lo)

    def infeasible(self, d: Interval | None = None) -> bool:
        """Whether no ``d`` in the box (``D`` by default) satisfies the system, proven by
        the duals of the least-violation programme (a Farkas certificate)."""
        from scipy.optimize import linprog

        box = self.d if d is None else d
        a, lo, hi = self._rows()
        n_rows, n = a.shape
        scale = np.maximum(hi - lo, 1e-300)[:, None]
        # minimise the largest violation s (in units of each row's width) over d in D
        a_ub = np.block([[a, -scale], [-a, -scale]])
        b_ub = np.concatenate([hi, -lo])
        cost = np.zeros(n + 1)
        cost[-1] = 1.0
        bounds = [(float(x), float(z)) for x, z in zip(box.lo, box.hi, strict=True)]
        res = linprog(cost, A_ub=a_ub, b_ub=b_ub, bounds=[*bounds, (0, None)], method="highs")
        if res.status != 0 or res.fun <= 1e-9:
            return False
        lam = -np.asarray(res.ineqlin.marginals)
        y = lam[:n_rows] - lam[n_rows:]
        lhs = interval.dot(_thin(y), Interval(lo, hi), axis=-1)
        u = interval.matmul(_thin(a.T.copy()), _thin(y[:, None]))[:, 0]
        reach = interval.dot(u, box, axis=-1)
        return bool(lhs.hi < reach.lo or lhs.lo > reach.hi)

    def support(self, directions: Float, d: Interval | None = None) -> Float:
        """Rigorous upper bounds ``h_k`` of ``u_k^T d`` over the system, for directions
        (K, n); ``-inf`` everywhere when the system is proven infeasible, and the box's
        own bound where a programme fails."""
        from scipy.optimize import linprog

        box = self.d if d is None else d
        a, lo, hi = self._rows()
        a_ub = np.concatenate([a, -a])
        b_ub = np.concatenate([hi, -lo])
        bounds = [(float(x), float(z)) for x, z in zip(box.lo, box.hi, strict=True)]
        out = np.empty(directions.shape[0])
        n_rows = a.shape[0]
        for k, u in enumerate(directions):
            res = linprog(-u, A_ub=a_ub, b_ub=b_ub, bounds=bounds, method="highs")
            if res.status == 2 and self.infeasible(box):
                return np.full(directions.shape[0], -np.inf)
            # an unproven infeasibility (or any failure) leaves y = 0: the box's own bound
            y = np.zeros(n_rows)
            if res.status == 0:
                lam = -np.asarray(res.ineqlin.marginals)
                y = -(lam[:n_rows] - lam[n_rows:])
            # max u^T d = -min (-u)^T d
            out[k] = -self._certify(a, lo, hi, y, -u, box)
        return out
