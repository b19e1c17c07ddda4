"""IEEE 1788 conformance: every bare-interval ITF1788 case of the operations premo provides.

The ITL files are the project's copy in ``tests/data/itf1788`` (collection fails if they are
absent). Each case is run on 0-d intervals, in both rounding modes, and again as one batch
per operation (the batch must give the same endpoints as the scalars). Interval results must
contain the expected (tightest binary64) result: soundness on every case. Numeric functions and
predicates that the standard defines exactly must agree exactly. The counts of cases run, sound
and tightest, per operation and mode, and the skips with their reasons, are printed in the
terminal summary (see ``conftest.py``).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from itl import ItlCase, ItlInterval, load_dir, to_float
from refdata import ITF1788_DIR, require

import premo.interval as iv
from premo.interval import Interval

MODES = ("fast", "tight")

# ITL name -> (premo function, result kind); every argument is an interval unless noted
INTERVAL_OPS: dict[str, Callable[..., Interval]] = {
    "pos": iv.pos,
    "neg": iv.neg,
    "add": iv.add,
    "sub": iv.sub,
    "mul": iv.mul,
    "div": iv.div,
    "recip": iv.recip,
    "sqr": iv.sqr,
    "sqrt": iv.sqrt,
    "pown": iv.pown,
    "exp": iv.exp,
    "log": iv.log,
    "sin": iv.sin,
    "cos": iv.cos,
    "tan": iv.tan,
    "asin": iv.asin,
    "acos": iv.acos,
    "atan": iv.atan,
    "atan2": iv.atan2,
    "abs": iv.abs,
    "min": iv.min,
    "max": iv.max,
    "intersection": iv.intersection,
    "convexHull": iv.convex_hull,
}
BOOL_OPS: dict[str, Callable[..., Any]] = {
    "isEmpty": iv.is_empty,
    "isEntire": iv.is_entire,
    "isSingleton": iv.is_singleton,
    "subset": iv.subset,
    "interior": iv.interior,
    "disjoint": iv.disjoint,
    "equal": iv.equal,
    # ITL isMember takes (number, interval), premo's contains (interval, number)
    "isMember": lambda p, x: iv.contains(x, p),
}
NUM_OPS: dict[str, Callable[..., Any]] = {
    "inf": iv.inf,
    "sup": iv.sup,
    "mid": iv.mid,
    "rad": iv.rad,
    "wid": iv.wid,
    "mag": iv.mag,
    "mig": iv.mig,
}
ALL_OPS = {**INTERVAL_OPS, **BOOL_OPS, **NUM_OPS}
# these must be tightest on (nearly) every case in "tight" mode
TIGHT_OPS = ("add", "sub", "mul", "div", "sqr", "sqrt")
TIGHT_MIN_FRACTION = 0.99


def _select() -> tuple[dict[str, list[ItlCase]], Counter[str]]:
    by_op: dict[str, list[ItlCase]] = {}
    skips: Counter[str] = Counter()
    for case in load_dir(require(ITF1788_DIR)):
        if case.decorated:
            skips["decorated (_xxx) case"] += 1
        elif case.op not in ALL_OPS:
            skips[f"operation not in premo: {case.op}"] += 1
        elif case.signals:
            skips["case with a signal clause"] += 1
        elif case.op not in INTERVAL_OPS and not all(
            v.is_exact for v in case.args if isinstance(v, ItlInterval)
        ):
            # e.g. isSingleton [17.1, 17.1]: its binary64 enclosure is no singleton
            skips["predicate/number of a literal that is not binary64"] += 1
        else:
            by_op.setdefault(case.op, []).append(case)
    return by_op, skips


CASES, SKIPS = _select()


def _arg(v: Any) -> Any:
    """An ITL argument as premo input: intervals as 0-d Interval, numbers as float."""
    if isinstance(v, ItlInterval):
        lo, hi = v.bounds()
        return Interval(lo, hi)
    if isinstance(v, bool):
        return v
    if isinstance(v, Fraction) and v.denominator == 1 and abs(v) < 2**31:
        return int(v)  # pown exponents
    return to_float(v)[0]


def _point(v: Any) -> float:
    return to_float(v)[0]


def _run(case: ItlCase) -> Any:
    args = [_arg(a) for a in case.args]
    if case.op == "isMember":
        args[0] = _point(case.args[0])
    return ALL_OPS[case.op](*args)


def _judge_interval(got: Interval, expected: ItlInterval) -> tuple[bool, bool]:
    """(sound, tightest) of a 0-d result against the expected tightest interval."""
    glo, ghi = float(got.lo), float(got.hi)
    elo, ehi = expected.bounds()
    g_empty, e_empty = math.isnan(glo), math.isnan(ehi)
    if math.isnan(glo) != math.isnan(ghi):
        return False, False  # malformed: half-empty
    if not g_empty and (glo > ghi or glo == math.inf or ghi == -math.inf):
        return False, False  # malformed
    if e_empty:
        return True, g_empty
    if g_empty:
        return False, False
    sound = glo <= elo and ehi <= ghi
    return sound, sound and glo == elo and ghi == ehi


def _same_float(a: float, b: float) -> bool:
    """Equal values (NaN equals NaN) with the same sign of zero."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def _judge_number(case: ItlCase, got: float) -> tuple[bool, bool]:
    expected, exact = to_float(case.results[0])
    assert exact, f"expected value is not a binary64 number: {case.where()}"
    op = case.op
    if op in ("inf", "sup"):
        ok = _same_float(got, expected)  # the standard fixes the sign of a zero bound
        return ok, ok
    if op in ("wid", "mag", "mig"):
        ok = got == expected or (math.isnan(got) and math.isnan(expected))
        return ok, ok
    x = case.args[0]
    assert isinstance(x, ItlInterval)
    lo, hi = x.bounds()
    if math.isnan(lo):
        ok = math.isnan(got)
        return ok, ok
    if op == "mid":
        # a float of x, at most one rounding from the exact midpoint of bounded x
        sound = lo <= got <= hi
        if math.isfinite(lo) and math.isfinite(hi):
            exact_mid = (Fraction(lo) + Fraction(hi)) / 2
            sound &= abs(Fraction(got) - exact_mid) <= abs(Fraction(expected) - exact_mid) + (
                Fraction(math.ulp(expected)) if expected else Fraction(2) ** -1074
            )
        else:
            sound &= got == expected  # fixed by the standard for unbounded x
        return sound, got == expected
    assert op == "rad"
    # [mid - rad, mid + rad] must contain x, and rad is never below the tightest radius
    m = float(iv.mid(Interval(lo, hi)))
    if math.isinf(got):
        return True, got == expected
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return False, False
    fm, fr = Fraction(m), Fraction(got)
    sound = fm - fr <= Fraction(lo) and Fraction(hi) <= fm + fr and got >= expected
    return sound, got == expected


def _judge(case: ItlCase, got: Any) -> tuple[bool, bool]:
    expected = case.results[0]
    if case.op in INTERVAL_OPS:
        assert isinstance(expected, ItlInterval)
        return _judge_interval(got, expected)
    if case.op in BOOL_OPS:
        ok = bool(np.asarray(got)) == expected
        return ok, ok
    return _judge_number(case, float(np.asarray(got)))


def _batch(cases: list[ItlCase], fn: Callable[..., Any] | None = None) -> Any:
    """All cases of one operation in one call on 1-d arrays."""
    op = cases[0].op
    cols = []
    for j in range(len(cases[0].args)):
        vals = [c.args[j] for c in cases]
        if all(isinstance(v, ItlInterval) for v in vals):
            b = [v.bounds() for v in vals]  # type: ignore[union-attr]
            cols.append(Interval([p[0] for p in b], [p[1] for p in b]))
        else:
            cols.append(np.array([_point(v) for v in vals]))
    return (fn or ALL_OPS[op])(*cols)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("op", sorted(CASES))
def test_itf1788(op: str, mode: str, itf_tally: dict[str, Any]) -> None:
    cases = CASES[op]
    if mode == MODES[0]:
        for reason, n in SKIPS.items():
            itf_tally["skips"][reason] = n
    unsound: list[str] = []
    n_sound = n_tight = 0
    results = []
    with iv.rounding_mode(mode):  # type: ignore[arg-type]
        for case in cases:
            got = _run(case)
            results.append(got)
            sound, tight = _judge(case, got)
            n_sound += sound
            n_tight += tight
            if not sound:
                unsound.append(f"{case.where()}  -> premo gives {got!r}")
        # the same cases as one batch (scalar and vector paths must agree bit for bit)
        if op == "pown":
            groups: dict[int, list[int]] = {}
            for i, c in enumerate(cases):
                groups.setdefault(int(c.args[1]), []).append(i)  # type: ignore[arg-type]
        else:
            groups = {0: list(range(len(cases)))}
        mismatch = []
        for idx in groups.values():
            sub = [cases[i] for i in idx]
            if op == "pown":
                n = int(sub[0].args[1])  # type: ignore[arg-type]
                trimmed = [ItlCase(c.file, c.testcase, c.line, op, c.args[:1], ()) for c in sub]
                batch = _batch(trimmed, lambda x, n=n: iv.pown(x, n))
            else:
                batch = _batch(sub)
            for k, i in enumerate(idx):
                one = results[i]
                if isinstance(one, Interval):
                    a = np.array([float(one.lo), float(one.hi)])
                    b = np.array([batch.lo[k], batch.hi[k]])
                else:
                    a, b = np.asarray(one, dtype=float), np.asarray(batch[k], dtype=float)
                if not np.array_equal(a, b, equal_nan=True):
                    mismatch.append(f"{cases[i].where()}: scalar {a} batch {b}")
    itf_tally["ops"][(op, mode)] = [len(cases), n_sound, n_tight]
    assert not unsound, f"{len(unsound)} unsound results:\n" + "\n".join(unsound)
    assert not mismatch, "batch and scalar results differ:\n" + "\n".join(mismatch)
    if mode == "tight" and op in TIGHT_OPS:
        assert n_tight >= TIGHT_MIN_FRACTION * len(cases), (
            f"{op} in tight mode: only {n_tight} of {len(cases)} cases tightest"
        )


def test_itf1788_cases_found() -> None:
    """The data holds the expected operations (guards against a parser that skips all)."""
    missing = [op for op in ALL_OPS if op not in CASES]
    assert not missing, f"no bare ITF1788 cases for {missing}"
    assert sum(len(c) for c in CASES.values()) > 1000
