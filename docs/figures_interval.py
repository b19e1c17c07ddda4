"""README figures of the interval core: ITF1788 conformance, reverse operations and libm
errors, as the interval tests tally them at the end of a pytest run."""

from __future__ import annotations

import sys
from typing import Any

from figures_common import ROOT, rb

# ----------------------------------------------------------------------- interval core
ITF_TESTS = (
    "tests/interval/test_itf1788.py",
    "tests/interval/test_reverse_itf1788.py",
    "tests/interval/test_libm_accuracy.py",
)
_SUITE: dict[str, Any] = {}


def _suite() -> dict[str, Any]:
    """The tallies the interval tests print at the end of a pytest run, parsed: the ITF1788
    table (op -> fast and tight run/sound/tight), its skips, the reverse-operation tables
    per file and mode, and the libm errors."""
    if _SUITE:
        return _SUITE
    import re
    import subprocess

    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *ITF_TESTS],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    ops: dict[str, list[int]] = {}
    skips: dict[str, int] = {}
    rev: dict[tuple[str, str], dict[str, list[int]]] = {}
    rev_skips: dict[tuple[str, str], dict[str, int]] = {}
    libm: dict[str, float] = {}
    section, key = "", ("", "")
    for line in done.stdout.splitlines():
        head = re.match(r"ITF1788 (\S+), rounding '(\w+)':", line)
        if head:
            section, key = "rev", (head[1], head[2])
            rev[key], rev_skips[key] = {}, {}
        elif "ITF1788 conformance" in line:
            section = "main"
        elif "libm error measured" in line:
            section = "libm"
        elif section == "rev" and (m := re.match(r"\s+(\w+)\s+(\d+)\s+(\d+)\s+(\d+)$", line)):
            rev[key][m[1]] = [int(m[2]), int(m[3]), int(m[4])]
        elif section == "rev" and (m := re.match(r"\s+skipped\s+(\d+): (.*)$", line)):
            rev_skips[key][m[2]] = int(m[1])
        elif section == "main" and (m := re.match(r"(\w+)((?:\s+\d+){6})$", line)):
            ops[m[1]] = [int(v) for v in m[2].split()]
        elif section == "main" and (m := re.match(r"skipped:\s+(\d+)\s+(.*)$", line)):
            skips[m[2]] = int(m[1])
        elif section == "libm" and (m := re.match(r"(\S+)\s+(?:max )?([\d.]+) ulp", line)):
            libm[m[1]] = float(m[2])
    _SUITE.update(ops=ops, skips=skips, rev=rev, rev_skips=rev_skips, libm=libm)
    return _SUITE


def itf1788(full: bool = False) -> str:
    """The ITF1788 conformance and libm figures of the interval tests."""
    t = _suite()
    ops, skips = dict(t["ops"]), t["skips"]
    total = ops.pop("total")
    basic = ("add", "sub", "mul", "div", "sqr", "sqrt")
    exact = ", ".join(f"{op} {ops[op][5]}/{ops[op][3]}" for op in basic)
    every = all(ops[op][5] == ops[op][3] for op in (*basic, "recip"))
    missing = {k: v for k, v in skips.items() if k.startswith("operation not in premo")}
    decorated = sum(v for k, v in skips.items() if k.startswith("decorated"))
    literal = sum(v for k, v in skips.items() if "literal" in k)
    libm = t["libm"]
    # libm errors are measured on the machine that runs the tests: not checked
    plain = [k for k in libm if "*" not in k]
    worst = [max(plain, key=lambda k: libm[k]), "cos", "tan"]
    ulps = ", ".join(f"{rb.timing(f'{libm[k]:.2f}')} ulp ({k})" for k in dict.fromkeys(worst))
    cos_bad = next(v for k, v in libm.items() if k.startswith("cos(") and "*" in k)
    conformance = (
        "- *ITF1788 conformance.* All bare-interval cases of the IEEE 1788 test suite for the "
        "operations premo provides (`tests/data/itf1788`, parsed by `tests/interval/itl.py`): "
        f"{total[0]} cases in each mode, **"
        f"{'100 % sound' if total[1] == total[0] and total[4] == total[3] else 'NOT all sound'}"
        f"** in both; tightest: {total[2]} (fast), {total[5]} (tight). In tight mode "
        f"`+ - * / sqr sqrt recip` are tightest on {'every case' if every else 'most cases'} "
        f"({exact}). The libm-based functions are sound but a few ulps wide by design. "
        f"Skipped: {decorated} decorated cases, {sum(missing.values())} cases of "
        f"{len(missing)} operations premo does not have (`pow`, `fma`, reverse operations, "
        f"...), {literal} predicate cases on decimal literals that are not binary64 numbers. "
        "The per-operation table is printed at the end of every `pytest` run."
    )
    reference = (
        "- *Rigorous reference.* Hypothesis property tests against python-flint's Arb at 200 "
        "bits: for random intervals (huge and tiny magnitudes, subnormals, signed zeros, "
        "infinities, intervals straddling zero, the floats nearest `k pi/2` and their "
        "neighbours) and random points inside, the exact value lies in premo's result, for "
        "every operation, in both modes; inclusion isotonicity; batches equal the scalars bit "
        "for bit; `bisect`/`subdivide` tile their boxes."
    )
    tan_bad = [v for k, v in libm.items() if k.startswith("tan(") and "*" in k]
    tan_text = f" and `tan` {rb.timing(f'{tan_bad[0]:.2f}')}" if tan_bad else ""
    accuracy = (
        "- *libm accuracy, re-measured on the machine that runs the tests.* The `sin cos tan "
        "exp log asin acos atan atan2` that the compiled kernels call "
        "(`premo.interval.scalar_elem.libm`, the C library's) against Arb on random arguments "
        f"and on the floats nearest `k pi/2` (k up to 667 000): here at most {ulps}, against "
        "the 4-ulp margin. At the worst known reduction case `6381956970095103 * 2**797` `cos` "
        f"is {rb.timing(f'{cos_bad:.2f}')} ulp off{tan_text}, so premo returns the safe "
        "enclosure there."
    )
    return "".join(rb.wrap(p, 92, "  ") for p in (conformance, reference, accuracy))


def itf1788_reverse(full: bool = False) -> str:
    """The reverse operations against the ITF1788 files."""
    t = _suite()
    rev, rev_skips = t["rev"], t["rev_skips"]

    def score(op: str, mode: str) -> tuple[int, int, int]:
        got = [rev[k][op] for k in rev if k[1] == mode and op in rev[k]]
        return tuple(int(sum(g[i] for g in got)) for i in range(3))  # type: ignore[return-value]

    runs = [score(op, "tight") for op in sorted({o for k in rev for o in rev[k]})]
    cases, sound = sum(r[0] for r in runs), sum(r[1] for r in runs)

    def tight(op: str) -> str:
        run, _, best = score(op, "tight")
        return f"{best}/{run}"

    absolute = score("absRev", "tight")[2] + score("absRevBin", "tight")[2]
    absolute_run = score("absRev", "tight")[0] + score("absRevBin", "tight")[0]
    fast = {op: score(op, "fast")[2] for op in ("sqrRev", "sqrRevBin", "mulRev", "mulRevToPair")}
    decorated = sum(
        v
        for k, d in rev_skips.items()
        if k[1] == "fast"
        for r, v in d.items()
        if r.startswith("decorated")
    )
    missing = {}
    for k, d in rev_skips.items():
        if k[1] != "fast":
            continue
        for reason, v in d.items():
            if reason.startswith("operation"):
                name = reason.split()[1].replace("Bin", "")
                missing[name] = missing.get(name, 0) + v
    text = (
        "`premo.interval.reverse`: `sqr_rev abs_rev sin_rev cos_rev mul_rev mul_rev_to_pair` "
        "(and `add_rev sub_rev1 sub_rev2 neg_rev`), vectorized, sound. Against the ITF1788 "
        "files (`libieeep1788_tests_rev.itl`, `_mul_rev.itl`, `abs_rev.itl`; bare cases; fast "
        f"/ tight rounding mode): {'every' if sound == cases else 'NOT every'} case sound "
        f"({sound} of {cases}). Tightest results: sqrRev {tight('sqrRev')} and sqrRevBin "
        f"{tight('sqrRevBin')} (tight mode; {fast['sqrRev']} and {fast['sqrRevBin']} in fast "
        f"mode), absRev/absRevBin {absolute}/{absolute_run}, mulRev {tight('mulRev')} and "
        f"mulRevToPair {tight('mulRevToPair')} (tight; {fast['mulRev']} and "
        f"{fast['mulRevToPair']} fast), mulRevTen {tight('mulRevTen')}; sinRev "
        f"{tight('sinRev')}, cosRev {tight('cosRev')}, sinRevBin {tight('sinRevBin')} and "
        f"cosRevBin {tight('cosRevBin')} (the libm results are widened by a few ulps by "
        f"design). Skipped: {decorated} decorated cases, and {', '.join(sorted(missing))} "
        f"({sum(missing.values())} cases), which premo does not provide."
    )
    return rb.wrap(text)
