"""README figures of precision design: the Puma 560 resolution table, the PPR allocation,
the two-link pavings (benchmarks/design.py) and what they say."""

from __future__ import annotations

from typing import Any

import numpy as np
from figures_common import EXAMPLES, ROOT, _sci, _thesis, rb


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
