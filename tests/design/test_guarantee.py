"""The design guarantee's error: relative to the centre in the parameters that vary, the
fixed numbers (held as their thin enclosures) at one common value."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import premo
from premo.design.guarantee import position_error
from premo.interval import Interval
from premo.interval.ctx import fp

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_fixed_numbers_alone_are_no_error() -> None:
    puma = premo.load_model(EXAMPLES / "puma560.yaml")
    thin = (puma.hi > puma.lo) & ~puma.toleranced
    assert thin.any()  # decimals such as 431.8 mm, held as their binary64 enclosures
    Q = puma.configurations(None)
    n = len(Q)
    lo = np.where(thin, puma.lo, puma.nominal_parameters)
    hi = np.where(thin, puma.hi, puma.nominal_parameters)
    err = position_error(puma, Interval(np.tile(lo, (n, 1)), np.tile(hi, (n, 1))), Q)
    np.testing.assert_array_equal(err.lo, 0.0)
    np.testing.assert_array_equal(err.hi, 0.0)


def test_the_error_of_the_tolerances_encloses_sampled_errors() -> None:
    puma = premo.load_model(EXAMPLES / "puma560.yaml")
    Q = puma.configurations(None)
    n = len(Q)
    box = puma.parameter_box()
    err = position_error(puma, Interval(np.tile(box.lo, (n, 1)), np.tile(box.hi, (n, 1))), Q)
    rng = np.random.default_rng(5)
    c = puma.nominal_parameters
    P = c + (rng.random((400, puma.n_parameters)) - 0.5) * (puma.hi - puma.lo)
    P[:, ~puma.toleranced] = c[~puma.toleranced]
    p = np.stack(np.broadcast_arrays(*puma.position(fp, P[None], Q.internal[:, None])), -1)
    p0 = np.stack(np.broadcast_arrays(*puma.position(fp, c, Q.internal)), -1)
    dev = p - p0[:, None]
    slack = 1e-9 * (1 + np.abs(p0[:, None]))
    assert np.all((dev >= err.lo[:, None] - slack) & (dev <= err.hi[:, None] + slack))
