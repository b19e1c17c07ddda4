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
    :func:`step_up`), branch-free. For quantities known
    to be >= 0 (squares) :func:`step_down_nonneg` / :func:`step_up_nonneg` use the cheaper
    ``c (1 -+ 2**-52) -+ eta``. Because rounding to nearest is monotone, the hull of
    several nearest results is the nearest of the exact hull, so :func:`premo.interval.mul`
    and ``div`` round only the minimum and maximum of their four endpoint products (entries
    with a 0 or NaN bound are redone product by product, so ``0 * inf`` and underflow keep
    their exact treatment). Endpoints are at most two ulps wider than the tightest
    enclosure.
``"tight"``
    Use error-free transformations to decide whether the nearest result was exact and on
    which side the exact result lies: TwoSum (Knuth) for ``+ -``, the Dekker/Veltkamp
    product for ``*``, the exact residual ``a - q*b`` for ``/`` and ``x - s*s`` for
    ``sqrt``. The result is then the correctly rounded directed result (the tightest
    binary64 enclosure) wherever the transformation is exact: no overflow, and operands
    away from the subnormal range. Outside that range it falls back to the one-ulp step.

*Elementary functions* (``exp log sin cos ...``). The compiled kernels call the C
library's libm (:func:`premo.interval.scalar_elem.libm`), whose error is not specified.
premo widens its results by :data:`LIBM_ULPS` ulps of the result plus :data:`LIBM_ABS`
absolutely, on arguments where the test suite has measured the error to be
well below that (``tests/interval/test_libm_accuracy.py`` re-measures it against Arb on
the machine it runs on, including hard argument-reduction cases). Trigonometric functions
of arguments larger than :data:`TRIG_MAX_ARG` in magnitude fall back to the safe enclosure
``[-1, 1]`` (or the whole line for ``tan``) in :mod:`premo.interval.elementary`.

*Implementation*. The steps are compiled scalar functions (``*_scalar``) that every
compiled kernel of premo calls; the array functions (:func:`add_down`, ...) loop them over
the broadcast operands (so arrays give their entries' bits) and warn of nothing.

Assumptions: binary64 arithmetic in round-to-nearest-even (the IEEE default, which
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

from premo.interval.jit import kernel
from premo.interval.kernels import EFT_MAX, EFT_MIN, eft_ok_s, two_prod_err_s, two_sum_err_s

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
# array functions: the compiled scalar steps below, looped over broadcast operands
# ---------------------------------------------------------------------------------------
_STEP, _SUM_STEP, _NONNEG, _SQRT, _LIBM = 0, 1, 2, 3, 4
_ADD, _SUB, _MUL, _DIV = 0, 1, 2, 3


def _apply(loop: object, op: int, arrays: tuple[object, ...], *flags: bool) -> Float:
    """``loop(op, *flat operands, flat out, *flags)``; a 0-d result as a numpy scalar."""
    arrs = [np.asarray(a, dtype=np.float64) for a in arrays]
    shape = arrs[0].shape
    if any(a.shape != shape for a in arrs[1:]):
        shape = np.broadcast_shapes(*(a.shape for a in arrs))
    flat = [np.ravel(a if a.shape == shape else np.broadcast_to(a, shape)) for a in arrs]
    out = np.empty(shape)
    loop(op, *flat, out.reshape(-1), *flags)  # type: ignore[operator]
    return out if out.ndim else out[()]


def step_down(c: Float) -> Float:
    """A float <= the predecessor of ``c``, for lower bounds: Rump's ``c - (phi |c| + eta)``.

    ``-inf`` stays; ``+inf`` (an overflowed lower bound) becomes MAX; NaN stays.
    """
    return _apply(_unary_loop, _STEP, (c,), False, False)


def step_up(c: Float) -> Float:
    """A float >= the successor of ``c``, for upper bounds (mirror of :func:`step_down`)."""
    return _apply(_unary_loop, _STEP, (c,), True, False)


def sum_step_down(s: Float) -> Float:
    """:func:`step_down` for a computed sum or difference ``s``, keeping exact zeros.

    With gradual underflow a nonzero exact sum of two floats never rounds to 0, so
    ``fl(a + b) == 0`` is exact and needs no step (a product can underflow to 0).
    """
    return _apply(_unary_loop, _SUM_STEP, (s,), False, False)


def sum_step_up(s: Float) -> Float:
    """:func:`step_up` for a computed sum, keeping exact zeros (see :func:`sum_step_down`)."""
    return _apply(_unary_loop, _SUM_STEP, (s,), True, False)


_ONE_DOWN = 1.0 - 2.0**-52
_ONE_UP = 1.0 + 2.0**-52


def step_down_nonneg(c: Float) -> Float:
    """Lower bound, clipped at 0, of a quantity known to be >= 0 whose nearest float is ``c``.

    ``c (1 - 2**-52) - eta``: for normal ``c > 0`` the exact product is ``c`` minus at least
    one ulp of ``c``, so its rounding is at most the predecessor of ``c``; for subnormal
    ``c`` the product rounds to ``c`` and ``- eta`` is the (exact) step. ``+inf`` becomes
    MAX; NaN stays.
    """
    return _apply(_unary_loop, _NONNEG, (c,), False, False)


def step_up_nonneg(c: Float) -> Float:
    """Upper bound for ``c >= 0``: ``c (1 + 2**-52) + eta`` (see :func:`step_down_nonneg`)."""
    return _apply(_unary_loop, _NONNEG, (c,), True, False)


#: the same steps under the names of ``np.nextafter``'s bound
next_down, next_up = step_down, step_up


def add_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a + b`` (elementwise, broadcasting)."""
    return _apply(_binary_loop, _ADD, (a, b), False, _mode == "tight")


def add_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a + b``."""
    return _apply(_binary_loop, _ADD, (a, b), True, _mode == "tight")


def sub_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a - b``."""
    return _apply(_binary_loop, _SUB, (a, b), False, _mode == "tight")


def sub_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a - b``."""
    return _apply(_binary_loop, _SUB, (a, b), True, _mode == "tight")


def sub_up_tightest(a: Float, b: Float) -> Float:
    """``a - b`` rounded up to the nearest float above, in either mode.

    For the numeric functions (``wid``, ``rad``) whose value IEEE 1788 fixes exactly.
    """
    return _apply(_binary_loop, _SUB, (a, b), True, True)


def mul_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a * b``; ``0 * inf`` is taken as 0."""
    return _apply(_binary_loop, _MUL, (a, b), False, _mode == "tight")


def mul_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a * b``; ``0 * inf`` is taken as 0."""
    return _apply(_binary_loop, _MUL, (a, b), True, _mode == "tight")


def div_down(a: Float, b: Float) -> Float:
    """Lower bound of ``a / b`` for ``b != 0`` (callers handle division by zero)."""
    return _apply(_binary_loop, _DIV, (a, b), False, _mode == "tight")


def div_up(a: Float, b: Float) -> Float:
    """Upper bound of ``a / b`` for ``b != 0``."""
    return _apply(_binary_loop, _DIV, (a, b), True, _mode == "tight")


def sqrt_down(x: Float) -> Float:
    """Lower bound of ``sqrt(x)`` for ``x >= 0``."""
    return _apply(_unary_loop, _SQRT, (x,), False, _mode == "tight")


def sqrt_up(x: Float) -> Float:
    """Upper bound of ``sqrt(x)`` for ``x >= 0``."""
    return _apply(_unary_loop, _SQRT, (x,), True, _mode == "tight")


_LIBM_REL = LIBM_ULPS * 2.0**-52


def libm_down(y: Float) -> Float:
    """Lower bound of the exact value of a libm result ``y`` (see module docstring)."""
    return _apply(_unary_loop, _LIBM, (y,), False, False)


def libm_up(y: Float) -> Float:
    """Upper bound of the exact value of a libm result ``y``."""
    return _apply(_unary_loop, _LIBM, (y,), True, False)


def libm_bounds(y: Float) -> tuple[Float, Float]:
    """``(libm_down(y), libm_up(y))`` in one pass.

    ``+inf`` as a lower bound becomes MAX, ``-inf`` as an upper bound ``-MAX`` (an overflowed
    libm value is a huge finite number); NaN stays.
    """
    a = np.ravel(np.asarray(y, dtype=np.float64))
    lo = np.empty(a.shape)
    hi = np.empty(a.shape)
    _libm_loop(a, lo, hi)
    shape = np.shape(y)
    if not shape:
        return lo[0], hi[0]
    return lo.reshape(shape), hi.reshape(shape)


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
    res = c - (abs(c) * _PHI + ETA)  # NaN for NaN, and for +inf (then MAX)
    return MAX if c == INF else res


@kernel
def step_up_scalar(c: float) -> float:
    """:func:`step_up` of one float; ``-inf`` -> -MAX, NaN stays."""
    res = c + (abs(c) * _PHI + ETA)
    return -MAX if c == -INF else res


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
    v = 0.0 if v < 0.0 else v  # comparisons with NaN are false: NaN stays
    return MAX if v > MAX else v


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
    """:func:`libm_bounds` of one Python float."""
    return libm_down_scalar(y), libm_up_scalar(y)


# the loops of the array functions
@kernel
def _unary_loop(op: int, x: Float, out: Float, up: bool, tight: bool) -> None:
    for i in range(out.size):
        c = x[i]
        if op == _STEP:
            out[i] = step_up_scalar(c) if up else step_down_scalar(c)
        elif op == _SUM_STEP:
            out[i] = sum_step_up_scalar(c) if up else sum_step_down_scalar(c)
        elif op == _NONNEG:
            out[i] = step_up_nonneg_scalar(c) if up else step_down_nonneg_scalar(c)
        elif op == _SQRT:
            out[i] = sqrt_scalar(c, up, tight)
        else:
            out[i] = libm_up_scalar(c) if up else libm_down_scalar(c)


@kernel
def _binary_loop(op: int, a: Float, b: Float, out: Float, up: bool, tight: bool) -> None:
    for i in range(out.size):
        x, y = a[i], b[i]
        if op == _ADD:
            out[i] = add_scalar(x, y, up, tight)
        elif op == _SUB:
            out[i] = add_scalar(x, -y, up, tight)
        elif op == _MUL:
            out[i] = mul_scalar(x, y, up, tight)
        else:
            out[i] = div_scalar(x, y, up, tight)


@kernel
def _libm_loop(y: Float, lo: Float, hi: Float) -> None:
    for i in range(y.size):
        lo[i] = libm_down_scalar(y[i])
        hi[i] = libm_up_scalar(y[i])
