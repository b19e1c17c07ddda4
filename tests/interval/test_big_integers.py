"""Integers a float cannot hold are enclosed, not rounded to the nearest float: numbers become
exact point intervals only where a float holds them, and are otherwise enclosed by the two
floats around them (every entry point: the raw constructor, ``as_interval``, ``interval``,
the 0-d operations' lean path and the array path)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from premo import interval as piv
from premo.interval import Interval
from premo.interval import rounding as r

integers = st.one_of(
    st.integers(-(2**60), 2**60),
    st.integers(2**53 - 5, 2**53 + 5),
    st.integers(-(2**1030), 2**1030),
    st.sampled_from([2**53 + 1, -(2**53) - 1, 2**63 + 1, 2**64 + 3, 10**400, -(10**400)]),
)


def _holds(x: Interval, v: int) -> bool:
    lo, hi = float(np.ravel(x.lo)[0]), float(np.ravel(x.hi)[0])
    return (lo == -np.inf or Fraction(lo) <= v) and (hi == np.inf or v <= Fraction(hi))


@settings(max_examples=300, deadline=None)
@given(integers)
def test_every_way_in_encloses_the_integer(v: int) -> None:
    made = [Interval(v, v), piv.as_interval(v), piv.interval(v), piv.interval([v, 1])]
    if -(2**63) <= v < 2**63:
        made += [piv.as_interval(np.int64(v)), piv.as_interval(np.array([v, 2], dtype=np.int64))]
    made += [piv.as_interval([0.5, v])[1:]]
    for x in made:
        assert _holds(x, v)
    exact = -(2**53) <= v <= 2**53
    if exact:  # a float holds it: the point interval itself
        assert all(float(np.ravel(x.lo)[0]) == float(np.ravel(x.hi)[0]) == v for x in made[:4])


@settings(max_examples=200, deadline=None)
@given(integers, st.sampled_from(["fast", "tight"]))
def test_operations_with_an_integer_operand_enclose_the_exact_result(v: int, mode: str) -> None:
    zero, one = Interval(0.0, 0.0), Interval(1.0, 1.0)
    with r.rounding_mode(mode):  # type: ignore[arg-type]
        assert _holds(piv.add(zero, v), v)
        assert _holds(piv.mul(one, v), v)
        assert _holds(piv.add(Interval(np.zeros(3), np.zeros(3)), v), v)
