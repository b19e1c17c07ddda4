"""README figures of the forward analysis: the ``--json`` example and the tightness table."""

from __future__ import annotations

from typing import Any

import numpy as np
from figures_common import EXAMPLES, _best, rb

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
