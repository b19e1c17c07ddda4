"""Outward rounding: the only place in premo where interval endpoints are rounded.

Every other module of :mod:`premo.interval` computes endpoints in ordinary IEEE 754
round-to-nearest arithmetic and passes them through the kernels of this module, each of
which names its direction (``_down`` gives a float <= the exact real result, ``_up`` a float
>= it). The FPU rounding mode is never changed: a library that switches it changes every
other float computation in the process.

Technique
---------
*Basic operations* (``+ - * /`` and ``sqrt``). IEEE 754 round-to-nearest is correctly
rounded, so the exact result lies within one unit in the last place (ulp) of the computed
one. Two modes are offered (:func:`set_rounding`, :func:`rounding_mode`):

``"fast"`` (default)
    Step one ulp outward unconditionally, using the predecessor/successor formula of Rump,
    Zimmermann, Boldo and Melquiond (2009), ``succ(c) ~ c + (phi*|c| + eta)`` with
    ``phi = 2**-53 * (1 + 2**-52)`` and ``eta = 2**-1074``, which returns the successor (or,
    near a power of two, the float after it) in four flops (:func:`step_down`,
    :func:`step_up`); ``np.nextafter`` gives the same bound two to three times slower on
    large arrays (``benchmarks/interval_ops.py`` measures both). For quantities known to be
    >= 0 (squares) :func:`step_down_nonneg` / :func:`step_up_nonneg` use the cheaper
    ``c (1 -+ 2**-52) -+ eta``. Because rounding to nearest is monotone, the hull of
    several nearest results is the nearest of the exact hull, so :func:`premo.interval.mul`
    and ``div`` round only the minimum and maximum of their four endpoint products (entries
    with a 0 or NaN bound are redone product by product, so ``0 * inf`` and underflow keep
    their exact treatment). Endpoints are at most two ulps wider than the tightest
    enclosure. Large arrays are processed in cache-sized blocks (:func:`blockwise`).
``"tight"``
    Use error-free transformations to decide whether the nearest result was exact and on
    which side the exact result lies: TwoSum (Knuth) for ``+ -``, the Dekker/Veltkamp
    product for ``*``, the exact residual ``a - q*b`` for ``/`` and ``x - s*s`` for
    ``sqrt``. The result is then the correctly rounded directed result (the tightest
    binary64 enclosure) wherever the transformation is exact: no overflow, and operands
    away from the subnormal range. Outside that range it falls back to the one-ulp step.

*Elementary functions* (``exp log sin cos ...``). numpy calls a vectorized libm whose error
is not specified. premo widens its results by :data:`LIBM_ULPS` ulps of the result plus
:data:`LIBM_ABS` absolutely, on arguments where the test suite has measured the error to be
well below that (``tests/interval/test_libm_accuracy.py`` re-measures it against Arb on
the machine it runs on, including hard argument-reduction cases). Trigonometric functions
of arguments larger than :data:`TRIG_MAX_ARG` in magnitude fall back to the safe enclosure
``[-1, 1]`` (or the whole line for ``tan``) in :mod:`premo.interval.elementary`.

Assumptions: binary64 numpy arithmetic in round-to-nearest-even (the IEEE default, which
premo never changes); no flush-to-zero of subnormals; the libm error bound above.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from fractions import Fraction
from typing import Literal

import numpy as np
from numpy.typing import NDArray

# the elementwise machinery the kernels of this package call through this module
from premo.interval.jit import kernel
from premo.interval.kernels import BLOCK as BLOCK
from premo.interval.kernels import (
    EFT_MAX,
    EFT_MIN,
    eft_ok,
    eft_ok_s,
    two_prod_err,
    two_prod_err_s,
    two_sum_err,
    two_sum_err_s,
)
from premo.interval.kernels import all_true as all_true
from premo.interval.kernels import any_true as any_true
from premo.interval.kernels import blockwise as blockwise

Float = NDArray[np.float64]
Mode = Literal["fast", "tight"]

INF = np.inf
MAX = np.finfo(np.float64).max
#: smallest positive subnormal
ETA = 2.0**-1074
_PHI = 2.0**-53 * (1.0 + 2.0**-52)

#: ulps of the result by which libm results are widened
LIBM_ULPS = 4.0
#: absolute widening of libm results (covers results in the subnormal range)
LIBM_ABS = 2.0**-1060
#: beyond this magnitude trigonometric arguments get the safe enclosure
TRIG_MAX_ARG = 2.0**20

_mode: Mode = "fast"


def get_rounding() -> Mode:
    """Return the current rounding mode, ``"fast"`` or ``"tight"``."""
    return _mode


def set_rounding(mode: Mode) -> None:
    """Set the rounding mode for the basic operations (both modes are rigorous).

    Parameters
    ----------
    mode : {"fast", "tight"}
        ``"fast"``: one ulp outward; ``"tight"``: tightest binary64 enclosures.
    """
    global _mode
    if mode not in ("fast", "tight"):
        raise ValueError(f"rounding mode must be 'fast' or 'tight', not {mode!r}")
    _mode = mode


@contextlib.contextmanager
def rounding_mode(mode: Mode) -> Iterator[None]:
    """Context manager running its body in the given rounding mode."""
    old = _mode
    set_rounding(mode)
    try:
        yield
    finally:
        set_rounding(old)


# ---------------------------------------------------------------------------------------
# one-ulp steps
# ---------------------------------------------------------------------------------------
def step_down(c: Float) -> Float:
    """A float <= the predecessor of ``c``, for lower bounds: Rump's ``c - (phi |c| + eta)``.

    ``-inf`` stays; ``+inf`` (an overflowed lower bound) becomes MAX; NaN stays.
    Floating-point warnings are the caller's to silence (this is the inner loop of every
    operation: it avoids ``np.errstate`` and ``np.where``).
    """
    t = np.abs(c)
    t *= _PHI
    t += ETA
    res = c - t
    # c = +inf gave inf - inf = NaN; a byte-wide test is cheaper than clipping c first
    inf = c == INF
    if any_true(inf):
        res = np.where(inf, MAX, res)
    return res


def step_up(c: Float) -> Float:
    """A float >= the successor of ``c``, for upper bounds (mirror of :func:`step_down`)."""
    t = np.abs(c)
    t *= _PHI
    t += ETA
    res = c + t
    inf = c == -INF
    if any_true(inf):
        res = np.where(inf, -MAX, res)
    return res


def sum_step_down(s: Float) -> Float:
    """:func:`step_down` for a computed sum or difference ``s``, keeping exact zeros.

    With gradual underflow the exact sum of two floats is a multiple of the smallest
    subnormal, so a nonzero exact sum never rounds to 0: ``fl(a + b) == 0`` means
    ``a + b == 0`` exactly, and that bound needs no step (unlike a product, which can
    underflow to 0).
    """
    res = step_down(s)
    zero = s == 0
    if any_true(zero):
        res = np.where(zero, 0.0, res)
    return res


def sum_step_up(s: Float) -> Float:
    """:func:`step_up` for a computed sum, keeping exact zeros (see :func:`sum_step_down`)."""
    res = step_up(s)
    zero = s == 0
    if any_true(zero):
        res = np.where(zero, 0.0, res)
    return res


_ONE_DOWN = 1.0 - 2.0**-52
_ONE_UP = 1.0 + 2.0**-52


def step_down_nonneg(c: Float) -> Float:
    """Lower bound, clipped at 0, of a quantity known to be >= 0 whose nearest float is ``c``.

    ``c (1 - 2**-52) - eta``: for normal ``c > 0`` the exact product is ``c`` minus at least
    one ulp of ``c``, so its rounding is at most the predecessor of ``c``; for subnormal
    ``c`` the product rounds to ``c`` and ``- eta`` is the (exact) step. Three passes
    instead of :func:`step_down`'s five. ``+inf`` becomes MAX; NaN stays.
    """
    return np.clip(c * _ONE_DOWN - ETA, 0.0, MAX)


def step_up_nonneg(c: Float) -> Float:
    """Upper bound for ``c >= 0``: ``c (1 + 2**-52) + eta`` (see :func:`step_down_nonneg`)."""
    return c * _ONE_UP + ETA


def next_down(c: Float) -> Float:
    """A float <= the predecessor of ``c`` (``-inf`` stays, ``+inf`` becomes MAX)."""
    c = np.asarray(c, dtype=np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        r = c - (_PHI * np.abs(c) + ETA)
        inf = c == INF
        if any_true(inf):
            r = np.where(inf, MAX, r)
    return r


def next_up(c: Float) -> Float:
    """A float >= the successor of ``c`` (``+inf`` stays, ``-inf`` becomes -MAX)."""
    c = np.asarray(c, dtype=np.float64)
    with np.errstate(invalid="ignore", over="ignore"):
        r = c + (_PHI * np.abs(c) + ETA)
        inf = c == -INF
        if any_true(inf):
            r = np.where(inf, -MAX, r)
    return r


def _directed(r: Float, err: Float, exact_known: NDArray[np.bool_], up: bool) -> Float:
    """Round ``r`` (the nearest result, exact result = r + err) in one direction.

    Where ``exact_known`` is false the sign of ``err`` is not trusted and a step is taken.
    """
    if up:
        step = (err > 0) | ~exact_known
        return np.where(step, next_up(r), r)
    step = (err < 0) | ~exact_known
    return np.where(step, next_down(r), r)


# ---------------------------------------------------------------------------------------
# directed kernels
# ---------------------------------------------------------------------------------------
def _add(a: Float, b: Float, up: bool, tight: bool) -> Float:
    with np.errstate(invalid="ignore", over="ignore"):
        s = np.add(a, b)
        if not tight:
            return sum_step_up(s) if up else sum_step_down(s)
        e = two_sum_err(a, b, s)
        # TwoSum is exact whenever s does not overflow; e is NaN or inf otherwise
        return _directed(s, e, np.isfinite(e), up)


def add_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a + b`` (elementwise, broadcasting)."""
    return _add(a, b, False, _mode == "tight")


def add_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a + b``."""
    return _add(a, b, True, _mode == "tight")


def sub_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a - b``."""
    return _add(a, np.negative(b), False, _mode == "tight")


def sub_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a - b``."""
    return _add(a, np.negative(b), True, _mode == "tight")


def sub_up_tightest(a: Float, b: Float) -> Float:
    """``a - b`` rounded up to the nearest float above, in either mode.

    For the numeric functions (``wid``, ``rad``) whose value IEEE 1788 fixes exactly.
    """
    return _add(a, np.negative(b), True, True)


def _mul(a: Float, b: Float, up: bool) -> Float:
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        p = np.multiply(a, b)
        # the product of a zero with anything finite or infinite is an exact zero in
        # interval arithmetic (IEEE 1788 takes 0 * inf = 0 for endpoint products)
        zero = (a == 0) | (b == 0)
        if any_true(zero):
            p = np.where(zero, 0.0, p)
        if _mode == "fast":
            r = next_up(p) if up else next_down(p)
        else:
            e = two_prod_err(a, b, p)
            ok = eft_ok(p, a, b) & np.isfinite(e)
            r = _directed(p, e, ok, up)
        # infinite operands give exact infinities, and zeros are exact
        exact = zero | np.isinf(p) & (np.isinf(a) | np.isinf(b))
        if any_true(exact):
            r = np.where(exact, p, r)
        return _underflow_to_zero(r, p == 0, zero, (a < 0) != (b < 0), up)


def _underflow_to_zero(
    r: Float, p_zero: NDArray[np.bool_], exact: NDArray[np.bool_], neg: NDArray[np.bool_], up: bool
) -> Float:
    """Where a nonzero exact result underflowed to zero, 0 bounds it on one side.

    The sign of the exact result is known (``neg``), so an upper bound of a negative
    result (or a lower bound of a positive one) is 0, not the smallest subnormal.
    """
    if not any_true(p_zero):
        return r
    fix = p_zero & ~exact & (neg if up else ~neg)
    return np.where(fix, 0.0, r)


def mul_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a * b``; ``0 * inf`` is taken as 0."""
    return _mul(a, b, up=False)


def mul_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a * b``; ``0 * inf`` is taken as 0."""
    return _mul(a, b, up=True)


def _div(a: Float, b: Float, up: bool) -> Float:
    with np.errstate(invalid="ignore", over="ignore", under="ignore", divide="ignore"):
        q = np.divide(a, b)
        if _mode == "fast":
            r = next_up(q) if up else next_down(q)
        else:
            ph = np.multiply(q, b)
            pe = two_prod_err(q, b, ph)
            # a - q*b is exact (a and q*b are within a factor two of each other)
            rem = (a - ph) - pe
            err = rem * np.sign(b)  # sign of the exact quotient minus q
            ok = eft_ok(ph, q, b) & np.isfinite(rem)
            ok &= (np.abs(a) >= EFT_MIN) & (np.abs(q) >= EFT_MIN)
            r = _directed(q, err, ok, up)
        exact = (a == 0) & (b != 0) | np.isinf(a) & np.isfinite(b) | np.isinf(b) & np.isfinite(a)
        if any_true(exact):
            r = np.where(exact, q, r)
        return _underflow_to_zero(r, q == 0, exact, (a < 0) != (b < 0), up)


def div_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a / b`` for ``b != 0`` (callers handle division by zero)."""
    return _div(a, b, up=False)


def div_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a / b`` for ``b != 0``."""
    return _div(a, b, up=True)


def _sqrt(x: Float, up: bool) -> Float:
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        s = np.sqrt(x)
        if _mode == "fast":
            r = next_up(s) if up else next_down(s)
        else:
            p = s * s
            e = two_prod_err(s, s, p)
            rem = (x - p) - e
            ok = (x >= EFT_MIN) & (x <= EFT_MAX) & np.isfinite(rem)
            r = _directed(s, rem, ok, up)
        exact = (x == 0) | (x == INF)
        if any_true(exact):
            r = np.where(exact, s, r)
        if not up:
            r = np.maximum(r, 0.0)
        return r


def sqrt_down(x: Float) -> Float:
    """Lower bound of ``sqrt(x)`` for ``x >= 0``."""
    return _sqrt(x, up=False)


def sqrt_up(x: Float) -> Float:
    """Upper bound of ``sqrt(x)`` for ``x >= 0``."""
    return _sqrt(x, up=True)


_LIBM_REL = LIBM_ULPS * 2.0**-52


def libm_down(y: Float) -> Float:
    """Lower bound of the exact value of a libm result ``y`` (see module docstring)."""
    with np.errstate(invalid="ignore", over="ignore"):
        return libm_bounds(y)[0]


def libm_up(y: Float) -> Float:
    """Upper bound of the exact value of a libm result ``y``."""
    with np.errstate(invalid="ignore", over="ignore"):
        return libm_bounds(y)[1]


def libm_bounds(y: Float) -> tuple[Float, Float]:
    """``(libm_down(y), libm_up(y))`` sharing one widening; warnings are the caller's.

    ``+inf`` as a lower bound becomes MAX, ``-inf`` as an upper bound ``-MAX`` (an overflowed
    libm value is a huge finite number); NaN stays.
    """
    w = np.abs(y)
    w *= _LIBM_REL
    w += LIBM_ABS
    lo = y - w
    hi = y + w
    # y = +-inf: w is inf and one of the bounds is NaN; put the right one in
    if not any_true(np.isinf(w)):
        return lo, hi
    return np.where(y == INF, MAX, lo), np.where(y == -INF, -MAX, hi)


def fraction_down(q: Fraction) -> float:
    """The largest float <= the rational ``q`` (``-inf`` below ``-MAX``, ``MAX`` above it)."""
    try:
        f = float(q)  # int/int true division: correctly rounded to nearest
    except OverflowError:
        return MAX if q > 0 else -INF
    if Fraction(f) > q:
        f = math.nextafter(f, -INF)
    return f


def fraction_up(q: Fraction) -> float:
    """The smallest float >= the rational ``q`` (``+inf`` above ``MAX``, ``-MAX`` below)."""
    try:
        f = float(q)
    except OverflowError:
        return INF if q > 0 else -MAX
    if Fraction(f) < q:
        f = math.nextafter(f, INF)
    return f


def fraction_nearest(q: Fraction) -> float:
    """The float nearest the rational ``q`` (ties to even; ``+-inf`` beyond the range)."""
    try:
        return float(q)
    except OverflowError:
        return INF if q > 0 else -INF


# constants enclosed by two floats
PI_LO = 3.141592653589793  # float nearest pi is below pi
PI_HI = float(np.nextafter(PI_LO, INF))
HALF_PI_LO = PI_LO / 2
HALF_PI_HI = PI_HI / 2


# ---------------------------------------------------------------------------------------
# compiled scalar steps: what every numba kernel of premo calls to round an endpoint
# ---------------------------------------------------------------------------------------
# Each is the elementwise twin of the array function of the same stem above, bit for bit.
# The rounding mode is an argument (``tight``), not a global: a compiled kernel freezes the
# globals it reads at compile time.
@kernel
def step_down_scalar(c: float) -> float:
    """:func:`step_down` of one float: ``c - (phi |c| + eta)``; ``+inf`` -> MAX, NaN stays."""
    if c != c:
        return c
    if c == INF:
        return MAX
    return c - (abs(c) * _PHI + ETA)


@kernel
def step_up_scalar(c: float) -> float:
    """:func:`step_up` of one float; ``-inf`` -> -MAX, NaN stays."""
    if c != c:
        return c
    if c == -INF:
        return -MAX
    return c + (abs(c) * _PHI + ETA)


@kernel
def sum_step_down_scalar(s: float) -> float:
    """:func:`sum_step_down` of one float (an exact zero sum stays 0)."""
    return 0.0 if s == 0 else step_down_scalar(s)


@kernel
def sum_step_up_scalar(s: float) -> float:
    """:func:`sum_step_up` of one float."""
    return 0.0 if s == 0 else step_up_scalar(s)


@kernel
def step_down_nonneg_scalar(c: float) -> float:
    """:func:`step_down_nonneg` of one float (clipped to [0, MAX]; NaN stays)."""
    v = c * _ONE_DOWN - ETA
    if v != v:
        return v
    return min(max(v, 0.0), MAX)


@kernel
def step_up_nonneg_scalar(c: float) -> float:
    """:func:`step_up_nonneg` of one float."""
    return c * _ONE_UP + ETA


@kernel
def directed_scalar(r: float, err: float, known: bool, up: bool) -> float:
    """``r`` (exact result ``r + err``) rounded one way; a step where ``known`` is false."""
    if up:
        return step_up_scalar(r) if (err > 0 or not known) else r
    return step_down_scalar(r) if (err < 0 or not known) else r


@kernel
def add_scalar(a: float, b: float, up: bool, tight: bool) -> float:
    """``a + b`` rounded up (``up``) or down; ``tight``: the correctly rounded result."""
    s = a + b
    if not tight:
        return sum_step_up_scalar(s) if up else sum_step_down_scalar(s)
    e = two_sum_err_s(a, b, s)
    return directed_scalar(s, e, math.isfinite(e), up)


@kernel
def _zero_fix(r: float, p: float, zero: bool, neg: bool, up: bool) -> float:
    # a nonzero exact result that underflowed to 0 is bounded by 0 on the side of its sign
    if p == 0 and not zero and (neg if up else not neg):
        return 0.0
    return r


@kernel
def mul_scalar(a: float, b: float, up: bool, tight: bool) -> float:
    """``a * b`` rounded one way; ``0 * inf`` is 0 (IEEE 1788 endpoint products)."""
    zero = a == 0 or b == 0
    p = 0.0 if zero else a * b
    if not tight:
        r = step_up_scalar(p) if up else step_down_scalar(p)
    else:
        e = two_prod_err_s(a, b, p)
        r = directed_scalar(p, e, eft_ok_s(p, a, b) and math.isfinite(e), up)
    if zero or (math.isinf(p) and (math.isinf(a) or math.isinf(b))):
        r = p
    return _zero_fix(r, p, zero, (a < 0) != (b < 0), up)


@kernel
def div_scalar(a: float, b: float, up: bool, tight: bool) -> float:
    """``a / b`` rounded one way, for ``b != 0`` (callers handle division by zero)."""
    q = a / b
    if not tight:
        r = step_up_scalar(q) if up else step_down_scalar(q)
    else:
        ph = q * b
        rem = (a - ph) - two_prod_err_s(q, b, ph)
        sign = 1.0 if b > 0 else (-1.0 if b < 0 else (0.0 if b == 0 else b))
        ok = eft_ok_s(ph, q, b) and math.isfinite(rem) and abs(a) >= EFT_MIN
        r = directed_scalar(q, rem * sign, ok and abs(q) >= EFT_MIN, up)
    exact = (
        (a == 0 and b != 0)
        or (math.isinf(a) and math.isfinite(b))
        or (math.isinf(b) and math.isfinite(a))
    )
    if exact:
        r = q
    return _zero_fix(r, q, exact, (a < 0) != (b < 0), up)


@kernel
def sqrt_scalar(x: float, up: bool, tight: bool) -> float:
    """``sqrt(x)`` rounded one way, for ``x >= 0``."""
    s = math.sqrt(x) if x >= 0 else math.nan
    if not tight:
        r = step_up_scalar(s) if up else step_down_scalar(s)
    else:
        p = s * s
        rem = (x - p) - two_prod_err_s(s, s, p)
        ok = EFT_MIN <= x <= EFT_MAX and math.isfinite(rem)
        r = directed_scalar(s, rem, ok, up)
    if x == 0 or x == INF:
        r = s
    if not up and r < 0:
        r = 0.0
    return r


@kernel
def libm_down_scalar(y: float) -> float:
    """:func:`libm_down` of one float."""
    if y == INF:
        return MAX
    return y - (abs(y) * _LIBM_REL + LIBM_ABS)


@kernel
def libm_up_scalar(y: float) -> float:
    """:func:`libm_up` of one float."""
    if y == -INF:
        return -MAX
    return y + (abs(y) * _LIBM_REL + LIBM_ABS)


def libm_bounds_scalar(y: float) -> tuple[float, float]:
    """:func:`libm_bounds` of one Python float (the two compiled steps)."""
    return libm_down_scalar(y), libm_up_scalar(y)
