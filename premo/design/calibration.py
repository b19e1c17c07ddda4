"""Guaranteed (set-membership) kinematic calibration of a POE model from measured poses.

Given measurements (:mod:`premo.design.calibration_data`: commanded joint values with the
encoder's resolution, measured tool points with the sensor's uncertainty, all as intervals),
:func:`calibrate` returns a box that holds every value of the free parameters consistent with
every measurement, for some value of the other (nuisance) parameters in their model boxes.

The chain's kinematics is traced (:mod:`premo.design.trace`) into one expression graph whose
variables are the free parameters, the nuisance parameters and the joint values; one row of a
batch is one measurement. A joint axis that varies is a unit vector here (its prior box is
the enclosure of the normalised model box, and ``|w|^2 = 1`` is a constraint of the graph),
because the graph has no square root for the chain's normalisation. Two contractions are
iterated to a fixed point, each keeping every consistent parameter vector:

1. the forward-backward contractor of :mod:`premo.design.contractors` on every measurement
   (one constraint per measurement), the free columns intersected over the measurements;
2. a linear relaxation of all the measurements together, which a single measurement cannot
   give (one pose is explained by many parameter vectors): the mean-value form
   ``f_i(x) in f_i(c, U_i) + J_i (x - c)`` with the interval Jacobian ``J_i`` over the box,
   split into a float matrix ``A`` and its interval remainder; for any multipliers ``y``,
   ``x_j - c_j = (e_j - A^T y)^T (x - c) + y^T A (x - c)`` bounds ``x_j`` in interval
   arithmetic. The multipliers are the weighted least-squares ones (any choice is sound).

The q-relaxed set (consistent with all but at most ``q`` measurements) uses the same bounds
with the ``q`` measurements that loosen each bound most dropped, and the relaxed intersection
of the per-measurement contractions.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo import interval
from premo.design import graph
from premo.design.calibration_data import Measurements
from premo.design.calibration_lp import LinearSystem
from premo.design.contractors import contract
from premo.design.trace import GraphContext, NodeVector, NotTraceable
from premo.errors import PremoError
from premo.interval import Interval
from premo.interval.ctx import iv
from premo.kinematics.chain import Chain

Float = NDArray[np.float64]

__all__ = ["CalibrationProblem", "UnitAxisContext", "hull_relaxed", "lp_bounds"]


class UnitAxisContext(GraphContext):
    """The tracing context with varying joint axes taken as unit vectors as they are (the
    problem adds ``|w|^2 = 1`` as a constraint); constant axes are normalised as usual."""

    def normalize(self, v: NodeVector) -> NodeVector:  # type: ignore[override]
        nodes = [graph.as_node(c) for c in v.items]
        if all(n.op == "const" for n in nodes):
            return GraphContext.normalize(v)
        if not all(n.op == "var" for n in nodes):
            raise NotTraceable("a joint axis written as an expression")
        return NodeVector(nodes)


# parameters that differ from one measured pose to the next (the payload's deflection with
# the configuration, the controller's tracking error and an unknown backlash with each move):
# a shared value would exclude true parameter vectors, so they are nuisance per measurement
PER_POSE = (".compliance", ".tracking", ".backlash")


@dataclass(frozen=True)
class _Layout:
    free: tuple[int, ...]
    nuisance: tuple[int, ...]
    axes: tuple[tuple[int, int, int], ...]  # chain columns of each varying axis


def _layout(chain: Chain, free: Sequence[int]) -> _Layout:
    """Free and nuisance columns; a varying axis must vary as a whole."""
    var = set(free) | {int(i) for i in np.flatnonzero(chain.toleranced)}
    axes = []
    for j in chain.model.joints:
        cols = tuple(chain.names.index(f"{j.name}.axis.{c}") for c in "xyz")
        if var & set(cols):
            if set(cols) & set(free) and not set(cols) <= set(free):
                raise PremoError(
                    f"--free: free the axis of joint {j.name!r} as a whole ({j.name}.axis), "
                    "not one component: only its direction is a parameter"
                )
            var |= set(cols)
            axes.append((cols[0], cols[1], cols[2]))
    nuisance = tuple(sorted(var - set(free)))
    return _Layout(tuple(free), nuisance, tuple(axes))


class CalibrationProblem:
    """The traced chain of a calibration: free parameters, nuisance, joint values.

    Parameters
    ----------
    chain : Chain
    free : sequence of str, optional
        Parameter names or dotted prefixes (:meth:`Chain.select`); every toleranced
        parameter of the model by default. Each must have a tolerance in the model (its
        prior range).
    """

    def __init__(self, chain: Chain, free: Sequence[str] | None = None) -> None:
        self.chain = chain
        if free is None:
            cols = [
                int(i)
                for i in np.flatnonzero(chain.toleranced)
                if not chain.names[i].endswith(PER_POSE)
            ]
        else:
            cols = []
            for pattern in free:
                hits = chain.select([pattern])
                # a prefix frees the toleranced components it names (theta.point: x, y)
                keep = [c for c in hits if chain.toleranced[c]]
                if not keep:
                    raise PremoError(
                        f"--free: {pattern} has no tolerance in the model, so no prior range; "
                        "give it one (a *_tol or a [lo, hi] pair) in the model file"
                    )
                if pattern.endswith(PER_POSE):
                    raise PremoError(
                        f"--free: {pattern} takes another value at every pose, so no single "
                        "value is consistent with all measurements; it stays a per-measurement "
                        "nuisance"
                    )
                # a prefix (a joint's name) frees its fixed parameters only
                keep = [c for c in keep if not chain.names[c].endswith(PER_POSE)]
                cols += [c for c in keep if c not in cols]
        if not cols:
            raise PremoError("--free: no free parameter (the model has no tolerance)")
        self.layout = _layout(chain, cols)
        lay = self.layout
        self.names = tuple(chain.names[c] for c in lay.free)
        self.nf, self.nn, self.nj = len(lay.free), len(lay.nuisance), chain.n_joints
        self.k = self.nf + self.nn + self.nj
        self.prior = self._prior()
        self.function = self._trace()
        self._with_rotation: graph.Function | None = None
        self.n_units = len(lay.axes)

    def _column(self, c: int) -> int:
        """The graph variable of chain column ``c``."""
        lay = self.layout
        return lay.free.index(c) if c in lay.free else self.nf + lay.nuisance.index(c)

    def _prior(self) -> Interval:
        """Box of the free and nuisance variables: the model box, varying axes normalised."""
        chain, lay = self.chain, self.layout
        cols = list(lay.free) + list(lay.nuisance)
        lo, hi = chain.lo[cols].copy(), chain.hi[cols].copy()
        for axis in lay.axes:
            w = iv.normalize(Interval(chain.lo[list(axis)], chain.hi[list(axis)]))
            for i, c in enumerate(axis):
                v = self._column(c)
                lo[v], hi[v] = w.lo[i], w.hi[i]
        return Interval(lo, hi)

    def _trace(self, orientation: bool = False) -> graph.Function:
        """The graph: tool point (3), with ``orientation`` the tool rotation's entries (9,
        row-major), then ``|w|^2`` of each varying axis."""
        chain = self.chain
        var = graph.variables(self.k)
        items: list[Any] = []
        for i in range(chain.n_parameters):
            if i in self.layout.free or i in self.layout.nuisance:
                items.append(var[self._column(i)])
            elif chain.lo[i] == chain.hi[i]:
                items.append(graph.constant(float(chain.lo[i])))
            else:
                items.append(graph.constant(Interval(np.array(chain.lo[i]), np.array(chain.hi[i]))))
        q = NodeVector(var[self.nf + self.nn :])
        try:
            p = chain.position(UnitAxisContext(), NodeVector(items), q)
            rot = chain.pose(UnitAxisContext(), NodeVector(items), q)[0] if orientation else []
        except NotTraceable as exc:
            raise PremoError(f"calibrate: the model cannot be traced ({exc})") from None
        outs = [graph.as_node(c) for c in p]
        outs += [graph.as_node(c) for row in rot for c in row]
        for axis in self.layout.axes:
            w = [var[self._column(c)] for c in axis]
            outs.append(graph.sqr(w[0]) + graph.sqr(w[1]) + graph.sqr(w[2]))
        return graph.Function(outs, self.k)

    def fn(self, data: Measurements) -> graph.Function:
        """The graph for ``data``: with the rotation's entries when it has orientations."""
        if data.r_lo is None:
            return self.function
        if self._with_rotation is None:
            self._with_rotation = self._trace(orientation=True)
        return self._with_rotation

    # ------------------------------------------------------------------ batches
    def rows(self, box: Interval, data: Measurements) -> Interval:
        """Row boxes (M, k): the free box, the nuisance prior, each measurement's joints."""
        m = len(data)
        nuis = self.prior[self.nf :]
        lo = np.concatenate(
            [
                np.broadcast_to(box.lo, (m, self.nf)),
                np.broadcast_to(nuis.lo, (m, self.nn)),
                data.q_lo,
            ],
            axis=1,
        )
        hi = np.concatenate(
            [
                np.broadcast_to(box.hi, (m, self.nf)),
                np.broadcast_to(nuis.hi, (m, self.nn)),
                data.q_hi,
            ],
            axis=1,
        )
        return Interval(lo, hi)

    def constraints(self, data: Measurements) -> Interval:
        """Output constraints (M, 3 [+ 9] + axes): the measured point boxes, the rotation's
        entry boxes (with orientations), unit axes."""
        ones = np.ones((len(data), self.n_units))
        lo = [data.y_lo] + ([] if data.r_lo is None else [data.r_lo]) + [ones]
        hi = [data.y_hi] + ([] if data.r_hi is None else [data.r_hi]) + [ones]
        return Interval(np.concatenate(lo, axis=1), np.concatenate(hi, axis=1))

    def contract_rows(self, rows: Interval, data: Measurements) -> Interval:
        """Forward-backward contraction of each measurement's row (M, k); empty rows are
        measurements inconsistent with the box on their own."""
        return contract(self.fn(data), rows, self.constraints(data), passes=2, centered=False)

    def linear_system(self, rows: Interval, data: Measurements) -> LinearSystem:
        """The mean-value linearisation of all the measurements over the free box of
        ``rows`` (every row holds the same free box): ``A (x - c) in R``."""
        nf = self.nf
        box = Interval(rows.lo[0, :nf], rows.hi[0, :nf])
        c = interval.mid(box)
        centre_rows = Interval(rows.lo.copy(), rows.hi.copy())
        centre_rows.lo[:, :nf] = c
        centre_rows.hi[:, :nf] = c
        fn = self.fn(data)
        _, jac = fn.jacobian(rows)
        fc = fn.evaluate(centre_rows)
        jp = Interval(jac.lo[..., :nf], jac.hi[..., :nf])  # (M, m, nf)
        a = interval.mid(jp)
        d = box - Interval(c, c.copy())  # x - c, (nf,)
        # A d in Y - f(c, U) - (J - A) d: the right-hand side R, (M, m)
        rest = interval.dot(jp - Interval(a, a.copy()), d, axis=-1)
        rhs = self.constraints(data) - fc - rest
        return LinearSystem(a, rhs, c, d)

    def linear_bounds(
        self, rows: Interval, data: Measurements, q: int = 0
    ) -> tuple[Interval, Interval]:
        """Bounds (nf,) on the free parameters from all measurements together (see the
        module docstring), and the same bounds with the ``q`` least favourable measurements
        dropped per bound (the q-relaxed bounds; equal to the first when ``q == 0``)."""
        nf = self.nf
        s = self.linear_system(rows, data)
        mult = _multipliers(s.a.reshape(-1, nf), s.rhs)
        exact, relaxed = _bounds(s.a, s.rhs, s.d, mult, len(data), q, s.c)
        if q == 0 and s.infeasible():
            empty = Interval(np.full(nf, np.nan), np.full(nf, np.nan))
            return empty, empty
        return exact, relaxed


def lp_bounds(system: LinearSystem) -> Interval:
    """Bounds (n,) on the free parameters from the optimal multipliers of the linear
    programmes ``min/max x_j`` over the linearised system (certified; tighter than
    :meth:`CalibrationProblem.linear_bounds`, at 2 n programmes); all NaN when proven
    infeasible."""
    n = system.c.shape[0]
    h = system.support(np.concatenate([np.eye(n), -np.eye(n)]))
    if np.isneginf(h).any():
        return Interval(np.full(n, np.nan), np.full(n, np.nan))
    centre = Interval(system.c, system.c.copy())
    up = centre + Interval(h[:n], h[:n].copy())
    down = centre - Interval(h[n:], h[n:].copy())
    return Interval(np.asarray(down.lo), np.asarray(up.hi))


def _multipliers(a: Float, rhs: Interval) -> Float:
    """Weighted least-squares multipliers ``Y`` (rows, nf): ``A^T Y`` close to the
    identity, rows weighted by the inverse width of their right-hand side."""
    r = np.asarray(rhs.hi - rhs.lo).reshape(-1)
    finite = np.isfinite(r)
    w = np.where(finite, 1.0 / np.maximum(r, 1e-300), 0.0)
    aw = a * w[:, None]
    gram = a.T @ aw
    return aw @ np.linalg.pinv(gram, rcond=1e-12, hermitian=True)


def _bounds(
    a: Float, rhs: Interval, d: Interval, mult: Float, m_rows: int, q: int, c: Float
) -> tuple[Interval, Interval]:
    """Rigorous bounds ``c + (I - A^T Y) d + Y^T R`` and their q-relaxed version."""
    nf = d.shape[0]
    a2 = a.reshape(-1, nf)
    eye = Interval(np.eye(nf), np.eye(nf))
    at = Interval(a2.T.copy(), a2.T.copy())
    ym = Interval(mult, mult.copy())
    g = eye - interval.matmul(at, ym)  # (nf, nf): row j is (e_j - A^T y_j)
    free_part = interval.matmul(g.T, Interval(d.lo[:, None], d.hi[:, None]))[:, 0]
    per = rhs.shape[-1]
    # each measurement's contribution y_i^T R_i to every bound, (M, nf)
    yb = Interval(mult.reshape(m_rows, per, nf), mult.reshape(m_rows, per, nf).copy())
    r3 = Interval(rhs.lo[..., None], rhs.hi[..., None])
    contrib = interval.sum(yb * r3, axis=1)
    centre = Interval(c, c.copy())
    exact = centre + free_part + interval.sum(contrib, axis=0)
    if q == 0:
        return exact, exact
    # without the measurement: y_i^T A_i d ranges over the box
    ad = interval.dot(Interval(a, a.copy()), d, axis=-1)  # (M, per)
    alt = interval.sum(yb * Interval(ad.lo[..., None], ad.hi[..., None]), axis=1)
    lo = _relaxed_sum(contrib, alt, q, lower=True)
    hi = _relaxed_sum(contrib, alt, q, lower=False)
    relaxed = Interval((centre + free_part + lo).lo, (centre + free_part + hi).hi)
    return exact, relaxed


def _relaxed_sum(contrib: Interval, alt: Interval, q: int, lower: bool) -> Interval:
    """Sum over measurements (axis 0) with, per column, the ``q`` measurements whose
    alternative loosens the ``lower`` (or upper) end most replaced by the alternative."""
    if lower:
        gain = np.nan_to_num(np.asarray(contrib.lo - alt.lo), nan=np.inf)
    else:
        gain = np.nan_to_num(np.asarray(alt.hi - contrib.hi), nan=np.inf)
    order = np.argsort(-gain, axis=0)
    use_alt = np.zeros(gain.shape, dtype=bool)
    np.put_along_axis(use_alt, order[:q], True, axis=0)
    use_alt &= gain > 0
    pick = Interval(np.where(use_alt, alt.lo, contrib.lo), np.where(use_alt, alt.hi, contrib.hi))
    return interval.sum(pick, axis=0)


def hull_relaxed(lo: Float, hi: Float, q: int) -> tuple[Float, Float]:
    """Per column, the hull of the points that lie in all but at most ``q`` of the intervals
    ``[lo_i, hi_i]`` (rows; an empty row, NaN, holds no point). NaN where none does."""
    m = lo.shape[0]
    need = m - q
    lo_c = np.where(np.isnan(lo), np.inf, lo)
    hi_c = np.where(np.isnan(hi), -np.inf, hi)
    # the coverage at a left end lo_j: intervals with lo_i <= lo_j <= hi_i
    cover_lo = np.sum(
        (lo_c[:, None, :] <= lo_c[None, :, :]) & (lo_c[None, :, :] <= hi_c[:, None, :]), axis=0
    )
    cover_hi = np.sum(
        (lo_c[:, None, :] <= hi_c[None, :, :]) & (hi_c[None, :, :] <= hi_c[:, None, :]), axis=0
    )
    left = np.where(cover_lo >= need, lo_c, np.inf).min(axis=0)
    right = np.where(cover_hi >= need, hi_c, -np.inf).max(axis=0)
    bad = ~(left <= right)
    return np.where(bad, np.nan, left), np.where(bad, np.nan, right)
