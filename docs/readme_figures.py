"""Regenerate (or check) the numbers README.md quotes.

Each generated block of the README (``<!-- figures:NAME -->`` ... ``<!-- /figures:NAME -->``)
has a generator here. ``python docs/readme_figures.py`` rewrites every block it has a
generator for; ``--check`` compares instead and exits with status 1 (printing a diff) where
the README and the computation disagree; names select blocks. A block whose results still
agree keeps its measured times unless ``--times`` is given.

Blocks that hold measured times are written by the same runs, but a check ignores the times
(:func:`readme_blocks.timing`); rows that cost more than a few seconds are only compared
when written (``--full`` checks them too). ``tests/test_readme_figures.py`` runs the check
of :data:`CHECKED`. Timing-only tables are written by the benchmark scripts with
``--readme`` and never checked.

    python docs/readme_figures.py [--check] [--full] [--times] [BLOCK ...]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS))
import readme_blocks as rb  # noqa: E402

ROOT = DOCS.parent
EXAMPLES = ROOT / "examples"
THESIS = ROOT / "tests" / "data" / "thesis_cases.yaml"


def _thesis() -> dict[str, Any]:
    import yaml

    with THESIS.open(encoding="utf-8") as fh:
        data: dict[str, Any] = yaml.safe_load(fh)
    return data


def _best(work: Callable[[], Any], repeat: int = 3) -> tuple[Any, float]:
    """The result of ``work`` and its best wall time of ``repeat`` runs."""
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = work()
        best = min(best, time.perf_counter() - t)
    return out, best


# ----------------------------------------------------------------------- resolution
def resolution(full: bool = False) -> str:
    """Thesis table 6.3: guaranteed joint tolerances of the Puma 560 for 100 um."""
    import premo
    from premo.design.resolution import synthesize_resolution, verify

    puma = premo.load_model(EXAMPLES / "puma560.yaml")
    res = synthesize_resolution(puma, 0.1, joints=["theta1", "theta2", "theta3"])
    reported = _thesis()["inverse"]["puma560_encoder_synthesis"]["reported_allowed_error_mrad"]
    tol, up = res.tolerance()[:, 0] * 1e3, res.sampled_tolerance()[:, 0] * 1e3
    counts, bits = res.counts_per_revolution()[:, 0], res.bits()[:, 0]
    Q = puma.configs_internal(None)
    rows, larger, refused = [], 0, []
    for k in range(len(tol)):
        thesis = np.array(reported.get(k + 1, reported["others"]), dtype=float)
        ok = bool(verify(puma, Q[k : k + 1], [0, 1, 2], thesis * 1e-3, np.ones(1), 0.1)[0])
        larger += int(np.all(tol[k] > thesis))
        if not ok:
            refused.append(k + 1)
        theta = ", ".join(f"{v:.3f}" for v in puma.model.configs[k, :3])
        rows.append(
            [
                k + 1,
                theta,
                f"{tol[k]:.4f}",
                f"{up[k]:.4f}",
                f"{counts[k]:.0f}",
                f"{bits[k]:.0f}",
                ", ".join(f"{v:.4f}" for v in thesis),
                "yes" if ok else "no",
            ]
        )
    head = [
        "no.",
        "theta (rad)",
        "premo tol (mrad)",
        "sampled bound (mrad)",
        "counts/rev",
        "bits",
        "thesis (mrad)",
        "thesis box guaranteed?",
    ]
    ratio = res.scale / res.sampled_upper
    listed = ", ".join(str(k) for k in refused[:-1]) + f" and {refused[-1]}"
    intro = rb.wrap(
        f"On the Puma 560 wrist centre (thesis table 6.3, {len(tol)} configurations, 100 um) "
        f"the guarantee is within {100 * (1 - ratio.min()):.1f} % of the sampled bound at "
        "every configuration:"
    )
    differs = rb.wrap(
        "Where premo differs from the thesis: the thesis tested tolerances on a coarse "
        "ladder (multiples of 0.005 deg = 0.0873 mrad, halved or doubled), so its values are "
        f"quantized; premo's are continuous, and at {larger} configurations its guaranteed "
        "tolerance is larger than the thesis's on every joint. At configurations "
        f"{listed} the thesis's published tolerances are *not* guaranteed: premo's interval "
        "test rejects them, and plain sampling of the joint errors finds end-effector errors "
        "above 100 um there (for example 0.1745 mrad on joint 3 at configuration 4). "
        "`tests/design/test_resolution.py` pins that finding."
    )
    return intro + "\n" + rb.table(head, "rlrrrrlr", rows) + "\n" + differs


# ----------------------------------------------------------------------- tightness
TIGHTNESS_CASES = (
    ("revolute_angle_error", "5.1"),
    ("two_link_length_error", "5.1"),
    ("uncertain_axis_tilt", "5.2, ±8 deg"),
    ("microassembly_5dof", "5.3"),
    ("screw_joint", "5.4"),
    ("fixture_stackup", "5.5"),
    ("puma560", "6.3"),
)


def _worst(ratio: np.ndarray) -> str:
    flat = np.where(np.isnan(ratio), -np.inf, ratio)
    k, axis = np.unravel_index(int(np.argmax(flat)), flat.shape)
    return f"{ratio[k, axis]:.4f} ({'xyz'[axis]})"


def _hull_ratio(b: Any, mc: Any) -> np.ndarray:
    h = mc.hull()
    hw, bw = h.hi - h.lo, b.position.hi - b.position.lo
    scale = np.maximum(1.0, np.max(np.abs(h.hi), axis=-1, keepdims=True))
    ok = hw > 1e-9 * scale
    return np.where(ok, bw / np.where(ok, hw, 1.0), np.nan)


def tightness(full: bool = False) -> str:
    """Bound width over the Monte Carlo hull width on the thesis's forward cases."""
    import premo

    rows = []
    stackup = None
    for name, section in TIGHTNESS_CASES:
        chain = premo.load_model(EXAMPLES / f"{name}.yaml")
        mc = chain.monte_carlo(None, 1500, rng=1)
        n = chain.model.configs.shape[0] or 1
        cells: list[object] = [f"`{name}` ({section})", n]
        times = []
        for method in ("natural", "auto"):
            b, seconds = _best(lambda c=chain, m=method: c.bounds(None, method=m), 3 if full else 1)
            cells.append(_worst(_hull_ratio(b, mc)))
            times.append(rb.timing(f"{1e3 * seconds / n:.1f}"))
            if name == "fixture_stackup" and method == "auto":
                stackup = b.position
        rows.append(cells + times)
    head = ["example", "configs", "natural", "auto", "natural, ms per config"]
    head.append("auto, ms per config")
    assert stackup is not None
    lo, hi = stackup.lo[0], stackup.hi[0]
    inside = lo[0] >= 2.53 and hi[0] <= 5.12 and lo[1] >= 1.79 and hi[1] <= 4.44
    return (
        rb.table(head, "lrllrr", rows)
        + "\n"
        + rb.wrap(
            f"The fixture stack-up bound `[{lo[0]:.3f}, {hi[0]:.3f}] x [{lo[1]:.3f}, "
            f"{hi[1]:.3f}]` mm lies {'inside' if inside else 'outside'} the thesis's eq. 5.5 "
            "bound `[2.53, 5.12] x [1.79, 4.44]`."
        )
    )


# ----------------------------------------------------------------------- analyze --json
def _num(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, list):
        return "[" + ", ".join(_num(x) for x in v) + "]"
    x = float(v)
    return str(int(x)) if x == int(x) and abs(x) < 1e15 else f"{x:.6g}"


def analyze_json(full: bool = False) -> str:
    """``premo analyze --mc 2000 --json`` on the bundled model, numbers shortened."""
    import contextlib
    import io
    import json

    from premo.cli.main import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["analyze", "--mc", "2000", "--json"]) == 0
    data = json.loads(out.getvalue())
    (r,) = data["results"]
    b, mc = r["bounds"], r["monte_carlo"]
    tf = b["transform"]
    pad = " " * 26
    return (
        "```json\n"
        f'{{"model": "{data["model"]}",\n'
        f' "units": {json.dumps(data["units"])},\n'
        f' "results": [{{"config": {r["config"]}, "method": "{r["method"]}",\n'
        f'   "nominal": {{"transform": {_num(r["nominal"]["transform"])}}},\n'
        '   "bounds": {\n'
        f'     "transform": {{"lo": [{_num(tf["lo"][0])}, {_num(tf["lo"][1])},\n'
        f"{pad}{_num(tf['lo'][2])}, {_num(tf['lo'][3])}],\n"
        f'                   "hi": [{_num(tf["hi"][0])}, {_num(tf["hi"][1])},\n'
        f"{pad}{_num(tf['hi'][2])}, {_num(tf['hi'][3])}]}},\n"
        f'     "position": {{"lo": {_num(b["position"]["lo"])}, '
        f'"hi": {_num(b["position"]["hi"])}}},\n'
        f'     "orientation_error": {{"lo": {_num(b["orientation_error"]["lo"])},\n'
        f'                           "hi": {_num(b["orientation_error"]["hi"])}, '
        '"unit": "rad"},\n'
        f'     "volume": {_num(b["volume"])}}},\n'
        f'   "monte_carlo": {{"samples": {mc["samples"]}, "outside": {mc["outside"]},\n'
        f'                   "hull": {{"lo": {_num(mc["hull"]["lo"])}, '
        f'"hi": {_num(mc["hull"]["hi"])}}},\n'
        f'                   "overestimation": {_num(mc["overestimation"])}}}}}]}}\n'
        "```\n"
    )


# ----------------------------------------------------------------------- tolerances
def _sci(x: float, digits: int = 2) -> str:
    """``7.2e-5`` (not ``7.2e-05``) with ``digits`` significant digits."""
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def tolerances(full: bool = False) -> str:
    """The PPR stage of thesis 6.3.2: the thesis's box, its growth, premo's allocation."""
    import premo
    from premo.design.guarantee import within
    from premo.design.tolerances import allocate_tolerances
    from premo.interval import Interval

    ppr = premo.load_model(EXAMPLES / "ppr_stage.yaml")
    thesis = np.array([30e-6, 70e-6, 6.5e-3])
    lo, hi = ppr.lo.copy(), ppr.hi.copy()
    idx = ppr.select(["dvx", "dvy", "dq"])
    lo[idx], hi[idx] = ppr.nominal_parameters[idx] - thesis, ppr.nominal_parameters[idx] + thesis
    Q = ppr.configs_internal(None)
    ok = bool(within(ppr, Interval(lo[None], hi[None]), Q, 0.030)[0])
    shaped = allocate_tolerances(
        ppr,
        0.030,
        ["dvx", "dvy", "dq"],
        weights=dict(zip(("dvx", "dvy", "dq"), thesis, strict=True)),
    )
    grow = float(shaped.tolerances[0] / thesis[0])
    equal = allocate_tolerances(ppr, 0.030, ["dvx", "dvy", "dq"])
    dvx, dvy, dq = equal.tolerances
    return rb.wrap(
        "On the PPR stage of thesis 6.3.2 (initial point (10, 0, 0) mm, joints (200 mm, "
        "400 mm, 45 deg), 30 um) the thesis's box dvx = +/-30e-6, dvy = +/-70e-6, "
        'dq = +/-6.5 um (its "(60, 140, 13) um", the misalignments being direction '
        f"components) is {'guaranteed' if ok else 'not guaranteed'}, and the same shape can "
        f"grow by a factor {grow:.2f} before the guarantee fails; with equal costs premo "
        f"allocates dvx = +/-{_sci(dvx)}, dvy = +/-{_sci(dvy)}, dq = +/-{dq * 1e3:.2g} um. "
        f"Sampling first breaks the target {100 * (equal.sampled_violation_scale - 1):.1f} % "
        "beyond premo's box."
    )


# ----------------------------------------------------------------------- pavings
def _design_bench() -> Any:
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_design", ROOT / "benchmarks" / "design.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_RUNS: dict[tuple[str, str], dict[str, Any]] = {}


#: timed repeats of a fast paving: 3 when a block is written, 1 for a check (times unused)
REPEAT = {"value": 3}


def _paving(eps_name: str, mode: str) -> dict[str, Any]:
    """One row of the two-link benchmark, run once per process."""
    if (eps_name, mode) not in _RUNS:
        slow = eps_name == "pi/36000" and mode != "plain"
        repeat = 1 if slow else REPEAT["value"]
        _RUNS[eps_name, mode] = _design_bench().run_premo(eps_name, mode, repeat=repeat)
    return _RUNS[eps_name, mode]


def _slow(eps_name: str, mode: str) -> bool:
    return eps_name == "pi/36000" and mode != "plain"


def paving_table(full: bool = False) -> str:
    """The two-link case of thesis table 6.1 (benchmarks/design.py): counts and areas are
    checked, times are not; the slow rows at pi/36000 only with ``full``."""
    bench = _design_bench()
    rows = []
    for eps_name in bench.EPS:
        for mode in ("plain", "centered", "contract"):
            if _slow(eps_name, mode) and not full:
                rows.append({"eps": eps_name, "mode": mode, "skipped": True})
            else:
                rows.append(_paving(eps_name, mode))
    codac, note = bench.run_codac(list(bench.EPS))
    return str(bench.table(rows, codac, note, mark=rb.timing))


def _sides(row: dict[str, Any]) -> tuple[float, float]:
    a, b = row["largest_inner_box"]
    return float(a), float(b)


def _table_times() -> dict[tuple[str, str], tuple[float, float, str]]:
    """Seconds and us per box of each premo row of the README's paving table, so that the
    notes quote the times the table shows (one run wrote both)."""
    body = rb.blocks(rb.README.read_text(encoding="utf-8")).get("paving", "")
    out = {}
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 7 and cells[1].startswith("premo "):
            try:
                out[cells[0], cells[1][6:]] = (float(cells[6]), float(cells[7]), cells[10])
            except ValueError:
                continue
    return out


def _timed(eps_name: str, mode: str) -> dict[str, Any]:
    """A paving row with the times of the README's table where it has them."""
    row = dict(_paving(eps_name, mode)) if not _slow(eps_name, mode) else {}
    times = _table_times().get((eps_name, mode))
    if times is not None:
        row["seconds"], row["us_per_box"], row["vs_codac"] = times
    return row


def _t(spec: str, value: float) -> str:
    """A measured time (or ratio of times) formatted with ``spec``, marked as such."""
    return rb.timing(format(value, spec))


def _slow_contract(full: bool) -> tuple[str, str, str]:
    """Nodes, inner area and us per node of the contract paving at pi/36000 (``full``
    only: it takes seconds; otherwise marked as free)."""
    if not full:
        return rb.timing("-"), rb.timing("-"), rb.timing("-")
    slow = _paving("pi/36000", "contract")
    us = rb.timing(f"{_timed('pi/36000', 'contract').get('us_per_box', slow['us_per_box']):.0f}")
    return f"{slow['boxes'] / 1e3:.0f}k", _sci(slow["inner_area"], 4), us


def _paving_bullets(full: bool) -> list[str]:
    codac = _design_bench().CODAC_PUBLISHED
    plain, contract = _timed("pi/1800", "plain"), _paving("pi/1800", "contract")
    centered, fine = _timed("pi/1800", "centered"), _timed("pi/36000", "plain")
    finer = _paving("pi/3600", "contract")
    sivia, sep = codac[("pi/1800", "sivia")], codac[("pi/1800", "SepInverse")]
    big = codac[("pi/36000", "sivia")]
    codac_us = 1e6 * big["seconds"] / big["nodes"]
    slow_nodes, slow_area, slow_us = _slow_contract(full)
    same = "exactly the plain result" if centered["boxes"] == plain["boxes"] else "its own result"
    deg = 180 / np.pi / 4
    (pa, pb), (ca, cb) = _sides(plain), _sides(contract)
    ratio = codac_us / fine["us_per_box"]
    per_node = str(fine.get("vs_codac", f"{ratio:.1f}x")).split()[0]
    return [
        "* **plain** reproduces codac's `sivia` (an independent implementation of the same "
        f"algorithm): {plain['boxes']} vs {sivia['nodes']} nodes, inner area "
        f"{_sci(plain['inner_area'], 4)} vs {_sci(sivia['inner_area'], 4)} at eps = pi/1800. "
        f"At the 480k-node scale (eps = pi/36000: {fine['boxes']:,} boxes in "
        f"{_t('.2f', fine['seconds'])} s) premo needs "
        f"{_t('.2f', fine['us_per_box'])} us per box against codac's {codac_us:.2f} us: "
        f"**{rb.timing(per_node)} per node** (issue target 20x).",
        f"* **contract** reaches {_sci(contract['inner_area'], 4)} inner area in "
        f"**{contract['boxes']} nodes** at eps = pi/1800, against codac `SepInverse`'s "
        f"{_sci(sep['inner_area'], 4)} in {sep['nodes']}: "
        f"{'fewer' if contract['boxes'] < sep['nodes'] else 'more'} boxes, "
        f"{100 * contract['inner_area'] / sep['inner_area']:.1f} % of its inner area (the "
        "issue's target was at least that area with fewer boxes). At eps = pi/3600 it has "
        f"{_sci(finer['inner_area'], 4)} in {finer['boxes']} nodes; at pi/36000 it needs "
        f"{slow_nodes} nodes instead of plain's {fine['boxes'] / 1e3:.0f}k for an inner area "
        f"of {slow_area} (plain: {_sci(fine['inner_area'], 4)}). A contracted node costs "
        f"{slow_us} us at scale (codac's SepInverse: "
        f"{1e6 * sep['seconds'] / sep['nodes']:.0f} us at its small scale); for fine eps the "
        "plain mode is still the fastest way to a given area.",
        f"* **centered** gives {same} here: on the boxes that matter the two-link map is "
        "monotone in every variable with both terms moving the same way, so the natural "
        "form is already exact to first order and the mean-value form can only tie (it does "
        "help where terms cancel: `x (1 - x)` is tested). It costs "
        f"{_t('.0f', centered['seconds'] / plain['seconds'])}x plain at pi/1800.",
        "* **Largest inner box and resolution (eq. 6.7).** The thesis measured (A, B) = "
        "(pi/900, pi/450) = (0.0035, 0.0070) rad at eps = pi/1800, i.e. delta* = side/4 = "
        f"(0.05, 0.1) deg. premo's plain paving holds a {pa:.5f} x {pb:.5f} rad box "
        f"(delta* = {pa * deg:.3f}, {pb * deg:.3f} deg), the contract paving a {ca:.5f} x "
        f"{cb:.5f} rad box ({ca * deg:.3f}, {cb * deg:.3f} deg): the paving is tighter and "
        "the inscribed box is searched over the inner union rather than read off a figure.",
    ]


def paving_notes(full: bool = False) -> str:
    """What the two-link table says, and why the thesis's box counts differ."""
    coarse = pave_counts()
    four = _design_bench().four_d_counts()
    why = (
        "**Why the thesis's 7018 / 57590 boxes do not reproduce, and what they are.** A paving "
        "of (theta1, theta2) with the link lengths as nuisance intervals takes "
        f"{coarse[0]} and {coarse[1]} boxes at eps = pi/1800 and pi/3600: "
        f"x{coarse[1] / coarse[0]:.2f} when eps halves, because the boundary of a 2-D set is "
        "a curve and the number of eps-boxes along it grows like 1/eps. The thesis's count "
        f"grows x{57590 / 7018:.1f}. Paving (theta1, theta2, l1, l2) together, with the same "
        f"eps on every unknown, takes {four[0]} and {four[1]} boxes: x{four[1] / four[0]:.1f}, "
        "a 3-D boundary in 4-D growing like 1/eps^3, and counts of the thesis's order "
        f"({four[0] / 7018:.2g}x and {four[1] / 57590:.2g}x). The thesis's SIVIA evidently "
        "bisected the link lengths too (the exact counts depend on its bisection rule and "
        "inclusion function, which it does not state). "
        "`tests/design/test_paving.py::test_four_d_paving_grows_like_the_thesis_counts` "
        "pins this."
    )
    bullets = "".join(rb.wrap(b, indent="  ") for b in _paving_bullets(full))
    return bullets + "\n" + rb.wrap(why)


def pave_counts() -> tuple[int, int]:
    """Boxes of the plain (theta1, theta2) paving at eps = pi/1800 and pi/3600."""
    return _paving("pi/1800", "plain")["boxes"], _paving("pi/3600", "plain")["boxes"]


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
    accuracy = (
        "- *libm accuracy, re-measured on the machine that runs the tests.* numpy's `sin cos "
        "tan exp log arcsin arccos arctan arctan2` against Arb on random arguments and on the "
        f"floats nearest `k pi/2` (k up to 667 000): here at most {ulps}, against the 4-ulp "
        "margin. At the worst known reduction case `6381956970095103 * 2**797` numpy's `cos` "
        f"is {rb.timing(f'{cos_bad:.2f}')} ulp off, so premo returns `[-1, 1]` there."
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


# ----------------------------------------------------------------------- micro-agent
def _quiet(work: Callable[[], Any]) -> Any:
    """``work()`` with premo's temperature warnings silenced (a figure asks beyond them)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return work()


def agent_behaviour(full: bool = False) -> str:
    """Thesis section 7.5.5: what the default agent does at the thesis drive."""
    from premo.microagent.agent import Agent, crossover_frequency, peak_frequency, sweep
    from premo.microagent.agentfile import load_agent

    agent = Agent(load_agent())
    peak = _quiet(lambda: peak_frequency(agent))
    cross = _quiet(lambda: crossover_frequency(agent))
    v_peak, _ = _quiet(lambda: agent.with_drive(frequency=peak).steady_velocity())
    v_base, _ = _quiet(lambda: agent.steady_velocity())
    duties = np.linspace(0.1, 0.9, 17)
    by_duty = _quiet(lambda: sweep(agent, "duty", duties)).forward_velocity
    best = duties[int(np.argmax(by_duty))]
    rows = [
        ["forward velocity vs frequency", f"band-pass, peak **{peak:.0f} Hz**", "peak ≈ 1100 Hz"],
        ["angular velocity crossover (Brent root)", f"**{cross:.0f} Hz**", "1202 Hz"],
        ["velocity vs duty", f"peaks at {100 * best:.0f} %, falls both sides", "same"],
        ["velocity vs irradiance", "rises; warns above `max_temperature`", "same"],
        ["symmetric design", "angular velocity exactly 0", "0"],
        ["backward motion", "never (both sides ≥ 0 at all frequencies)", "never"],
        [
            "peak forward speed",
            f"**{v_peak * 1e6:.1f} µm/s** ({v_base * 1e6:.1f} µm/s at "
            f"{agent.model.drive.frequency:.0f} Hz)",
            '"of the order of mm/s"',
        ],
    ]
    tolerance = [
        "1000-1250 Hz",
        "1100-1300 Hz",
        "peak in 40-60 %",
        "monotone, warning",
        "`== 0.0`",
        "all ≥ 0",
        "5-50 µm/s",
    ]
    head = ["behaviour", "premo (default agent)", "thesis", "test tolerance"]
    body = [[*r, t] for r, t in zip(rows, tolerance, strict=True)]
    return rb.table(head, "llll", body)


def _agent_film() -> dict[str, float]:
    """The thin-film figures of eq. 7.4 with the table 7.5 constants of the default agent."""
    from premo.microagent.agentfile import load_agent

    model = load_agent()
    mat, h = model.material, model.thickness
    kept = (1.0 - mat.reflectivity) * -math.expm1(-mat.absorption * h)
    rate = model.drive.irradiance * kept / (h * mat.density * mat.specific_heat)
    beam = model.section(model.actuator_left).length
    slope = beam * mat.thermal_expansion / math.sin(model.initial_angle)
    return {
        "kept": kept,
        "rate": rate,
        "slope": slope,
        "bound": model.drive.duty * rate * slope,
        "opaque": 1.0 / -math.expm1(-mat.absorption * h),
        "irradiance": model.drive.irradiance,
    }


def _agent_state() -> dict[str, float]:
    """The default agent at its peak: speed, time constants, beam swing, lost share."""
    from premo.microagent.agent import Agent, peak_frequency
    from premo.microagent.agentfile import load_agent

    agent = Agent(load_agent())
    peak = _quiet(lambda: peak_frequency(agent))
    at = agent.with_drive(frequency=peak)
    v, _ = _quiet(at.steady_velocity)
    period, duty = 1.0 / peak, at.model.drive.duty
    start = at.network.periodic_starts(period, duty)[0]
    end = at.network.propagate(start, duty * period, 1.0)
    beams = list(at.beam_indices)
    swing = float(np.max(end[beams] - start[beams]))
    sim = _quiet(lambda: at.simulate(6 * period, start="periodic"))
    last = sim.times >= sim.times[-1] - period
    deflection = float(np.max(np.ptp(sim.deflections[last], axis=0)))
    fast = _quiet(lambda: agent.with_drive(irradiance=10 * agent.model.drive.irradiance))
    v_high, _ = _quiet(fast.steady_velocity)
    gaps = [sec.air_gap for sec in at.model.sections]
    tau = at.network.time_constants
    return {
        "peak": peak,
        "v": v,
        "tau_lo": float(np.min(tau)),
        "tau_hi": float(np.max(tau)),
        "gap_lo": min(gaps),
        "gap_hi": max(gaps),
        "swing": swing,
        "lost": 1.0 - (v / peak) / deflection,
        "v_high": v_high,
        "base": agent.model.drive.frequency,
    }


def agent_reduction(full: bool = False) -> str:
    """When the quasi-static walker agrees with the dynamic one (default agent, 1 kHz)."""
    from dataclasses import replace

    from premo.microagent.agent import Agent
    from premo.microagent.agentfile import load_agent

    model = load_agent()
    agent = Agent(model).with_drive(frequency=1000.0)
    period = agent.walkers[0].mechanical_period()

    def mismatch(a: Any) -> float:
        qs = _quiet(lambda: a.side_velocities("quasi-static", cycles=2))[0]
        dyn = _quiet(lambda: a.side_velocities("dynamic", cycles=2))[0]
        return float(qs / dyn - 1.0)

    excess = model.dimple.static_friction - model.dimple.dynamic_friction
    sticky = replace(
        model,
        dimple=replace(model.dimple, static_friction=model.dimple.dynamic_friction + 0.05),
        foot=replace(model.foot, static_friction=model.foot.dynamic_friction + 0.05),
    )
    close, far = mismatch(agent), mismatch(Agent(sticky).with_drive(frequency=1000.0))
    return rb.wrap(
        f"  The reduction holds when the slip oscillation (`2π sqrt(m/k)` ≈ {period * 1e6:.0f} "
        "µs here) is much shorter than a laser phase, and when `μs − μd` is small next to the "
        f"step. At 1 kHz with `μs − μd = {excess:.2f}` (the default) the two models agree to "
        f"about {100 * abs(close):.0f} %. With `μs − μd = 0.05` each dynamic slip overshoots "
        f"and sticks again, and the reduction comes out about {100 * far:.0f} % too "
        f"{'fast' if far > 0 else 'slow'}. Both cases are pinned in the tests.",
        92,
        "  ",
    )


#: random geometries of the search (gold-free variants of the default agent)
SEARCH_SIZE = 150


def _agent_search() -> dict[str, float]:
    """The fastest of :data:`SEARCH_SIZE` random gold-free geometries (seeded), over the
    ranges of the speed-bound property test, and the fastest with its peak in 1.1-1.2 kHz."""
    from dataclasses import replace

    from premo.microagent.agent import Agent, sweep
    from premo.microagent.agentfile import load_agent

    rng = np.random.default_rng(0)
    base = load_agent().symmetric()
    freqs = np.geomspace(200.0, 5000.0, 25)
    best, best_f, held = 0.0, 0.0, 0.0
    for _ in range(SEARCH_SIZE):
        gap, count = rng.uniform(0.3, 15.0), int(rng.integers(1, 41))
        width, frame, h_right = (
            rng.uniform(1.5e-6, 10e-6),
            rng.uniform(20e-6, 300e-6),
            rng.uniform(0.5, 1.0),
        )
        adhesion, mu = rng.uniform(0.0, 5e-6), rng.uniform(0.1, 0.6)
        sections = []
        for sec in base.sections:
            kw: dict[str, Any] = {"air_gap": sec.air_gap * gap}
            if sec.group == "beams":
                kw.update(count=count, width=width, h_scale=h_right if sec.side == "right" else 1.0)
            elif sec.group == "body":
                kw["width"] = frame
            sections.append(replace(sec, **kw))
        model = replace(
            base,
            sections=tuple(sections),
            dimple=replace(
                base.dimple, static_friction=mu + 0.01, dynamic_friction=mu, adhesion=2 * adhesion
            ),
            foot=replace(
                base.foot, static_friction=mu + 0.01, dynamic_friction=mu, adhesion=adhesion
            ),
        )
        v = _quiet(lambda m=model: sweep(Agent(m), "frequency", freqs)).forward_velocity
        k = int(np.argmax(v))
        if v[k] > best:
            best, best_f = float(v[k]), float(freqs[k])
        if 0 < k < len(freqs) - 1 and 1050.0 <= freqs[k] <= 1250.0:
            held = max(held, float(v[k]))
    return {"best": best, "best_f": best_f, "held": held}


def agent_speed(full: bool = False) -> str:
    """The thin-film speed bound and where the default agent stands (thesis 7.5.3)."""
    film, state = _agent_film(), _agent_state()
    g = film["irradiance"] * 1e-6
    first = (
        "The thesis's own photo-thermal model is the thin-film one. Eq. 7.4 sets "
        "`Q_L = (G − G_ref)(1 − e^{−αH}) / H`, the power absorbed within the film thickness "
        "`H` and averaged over it. The light that reaches the bottom face leaves the film. The "
        '"95 % within 30 µm" figure of section 7.5.3 describes a thick silicon sample. It only '
        "supports the claim that the temperature is uniform through the thickness. It does "
        "not say that the film absorbs all the non-reflected light. premo follows eq. 7.4, so "
        'it has no "opaque" option. With table 7.5 (`H` = 1.5 µm, `α` = 1e5 /m, `R` = 0.3) '
        f"the film keeps `(1−R)(1−e^{{−αH}})` ≈ {100 * film['kept']:.1f} % of the irradiance. "
        f"Silicon then heats by at most `r` ≈ {film['rate'] * 1e-3:.0f} K/ms at {g:g} W/mm²."
    )
    facts = (
        "  The speed bound follows from three facts:\n"
        "  1. The network is linear, with `−C⁻¹G` a Metzler matrix that loses heat to the\n"
        "     substrate. In a gold-free agent every section absorbs at the same rate `r`. So\n"
        "     every section's impulse response starts at `r` and never rises, and a beam swings\n"
        "     by at most `r t_on` per pulse. Gold only lowers the input. For the coated default\n"
        "     agent the bound is checked numerically.\n"
        "  2. The chevron deflection is concave in the rise, with a slope of at most\n"
        f"     `L α_e / sin θ0` ≈ {film['slope'] * 1e6:.3f} µm/K.\n"
        "  3. A stick-slip step is never longer than the deflection swing.\n"
    )
    bound = (
        f"Together these give `v ≤ D r L α_e / sin θ0` ≈ **{film['bound'] * 1e3:.2f} mm/s** at "
        "50 % duty, at any frequency. The bound holds for every beam count, width, air gap, "
        "mass, friction and adhesion, because none of them appears in it. Only table 7.5 "
        "constants do. Reaching the bound would also need zero substrate loss. In the "
        "periodic steady state, a single RC node swings by at most half of `r t_on`. "
        "`tests/microagent/test_speed_bound.py` checks the bound in two ways: on the default "
        "agent, from the thesis's table 7.5 values, and as a hypothesis property over random "
        "gold-free geometries."
    )
    if full:
        found = _agent_search()
        best, best_f = f"{found['best'] * 1e3:.2f}", f"{found['best_f']:.0f}"
        held = f"{found['held'] * 1e3:.2f}"
    else:  # the search takes a minute: checked only when written
        best, best_f, held = rb.timing("-"), rb.timing("-"), rb.timing("-")
    default = (
        f"A random search over {SEARCH_SIZE} gold-free geometries (seeded, over the ranges of "
        f"the property test) reached {best} mm/s at best, at {best_f} Hz. With the peak held "
        f"near 1.1-1.2 kHz, the best was {held} mm/s. "
        f"The default agent walks at {state['v'] * 1e6:.1f} µm/s. Its short thermal time "
        f"constants ({state['tau_lo'] * 1e3:.2f}-{state['tau_hi'] * 1e3:.2f} ms, from the "
        f"{state['gap_lo'] * 1e6:.3g}-{state['gap_hi'] * 1e6:.3g} µm air gaps) set the "
        f"{state['peak'] * 1e-3:.1f} kHz peak. They also keep the beam swing near "
        f"{state['swing']:.1f} K, and friction and adhesion take about "
        f"{100 * state['lost']:.0f} % of the deflection swing."
    )
    close = (
        'So with eq. 7.4 and table 7.5, no geometry reaches the thesis\'s "mm/s" near 1 kHz. '
        f"The velocity rises with irradiance ({state['v_high'] * 1e3:.2f} mm/s at {10 * g:g} "
        f"W/mm² and {state['base']:.0f} Hz for the default agent), so mm/s would need more "
        "than 10× the thesis irradiance, or constants other than those of table 7.5. An "
        "absorption model that took all "
        f"non-reflected light as heat would raise `r` by {film['opaque']:.1f}×. That departs "
        "from eq. 7.4, and premo does not offer it."
    )
    head = rb.wrap("- **Speed.** " + first, 92, "  ")
    parts = [head, facts, rb.wrap("  " + bound, 92, "  "), rb.wrap("  " + default, 92, "  ")]
    parts.append(rb.wrap("  " + close, 92, "  "))
    return "\n".join(parts)


GENERATORS: dict[str, Callable[[bool], str]] = {
    "itf1788": itf1788,
    "itf1788-reverse": itf1788_reverse,
    "analyze-json": analyze_json,
    "tightness": tightness,
    "resolution": resolution,
    "tolerances": tolerances,
    "paving": paving_table,
    "paving-notes": paving_notes,
    "agent-behaviour": agent_behaviour,
    "agent-speed": agent_speed,
    "agent-reduction": agent_reduction,
}

#: the blocks ``tests/test_readme_figures.py`` checks (all of them: times are masked)
CHECKED = tuple(GENERATORS)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("blocks", nargs="*", metavar="BLOCK", help=f"of {', '.join(GENERATORS)}")
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    ap.add_argument("--full", action="store_true", help="check the slow rows too")
    ap.add_argument(
        "--times",
        action="store_true",
        help="write blocks whose results still agree too (their measured times change)",
    )
    args = ap.parse_args(argv)
    unknown = sorted(set(args.blocks) - set(GENERATORS))
    if unknown:
        ap.error(f"unknown blocks {', '.join(unknown)}; known: {', '.join(GENERATORS)}")
    names = args.blocks or list(GENERATORS)
    REPEAT["value"] = 3 if not args.check else 1
    current = rb.blocks(rb.README.read_text(encoding="utf-8"))
    generated = {}
    status = 0
    for name in names:
        if name not in current:
            print(f"README.md has no block {name}", file=sys.stderr)
            status = 1
            continue
        text = GENERATORS[name](args.full or not args.check)
        same = rb.matches(current[name], text)
        if args.check and not same:
            print(rb.diff(current[name], text, name), end="")
            status = 1
        elif not args.check and (args.times or not same):
            generated[name] = text
    if not args.check:
        rb.write(generated)
        print(f"README.md: rewrote {', '.join(generated) or 'nothing'}", file=sys.stderr)
    return status


if __name__ == "__main__":
    raise SystemExit(main())
