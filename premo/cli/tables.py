"""Tables of the command line that must stay readable in an 80-column terminal.

Every column folds its text instead of cutting it to "…"; wide results are folded into
one row per (configuration, joint) rather than one column per joint.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from rich import box
from rich.markup import escape
from rich.table import Table

from premo.viz.scale import angle_unit, length_unit


def _display(values: np.ndarray, angular: bool, model: Any) -> tuple[float, str]:
    """Display factor and unit for one joint's tolerances (model units)."""
    finite = values[np.isfinite(values) & (values > 0)]
    size = float(np.median(finite)) if finite.size else 0.0
    if angular:
        return angle_unit(size, model.angle_unit)
    return length_unit(size, model.length_unit)


def _config_text(result: Any, k: int) -> str:
    cfg = result.configs
    if hasattr(cfg, "lo"):
        return ", ".join(
            f"{a:.4g}" if a == b else f"[{a:.4g}, {b:.4g}]"
            for a, b in zip(cfg.lo[k], cfg.hi[k], strict=True)
        )
    return ", ".join(f"{v:.4g}" for v in np.asarray(cfg)[k])


def _number(value: float, digits: str = ".4g") -> str:
    if np.isinf(value):
        return "any"
    if np.isnan(value):
        return "-"
    return format(value, digits)


def _ratio_notes(result: Any) -> list[str]:
    """Guaranteed / sampled per configuration, or why there is none."""
    feasible = np.asarray(getattr(result, "feasible", np.ones(len(result.scale), dtype=bool)))
    scale = np.asarray(result.scale, dtype=float)
    upper = np.asarray(result.sampled_upper, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = scale / upper
    return [
        "infeasible" if not ok else (f"{r:.4f}" if np.isfinite(r) and r > 0 else "-")
        for ok, r in zip(feasible, ratio, strict=True)
    ]


def _config_note(model: Any) -> str:
    units = [model.angle_unit if j.is_angular else model.length_unit for j in model.joints]
    shown = units[0] if len(set(units)) == 1 else ", ".join(units)
    return f"joint values ({', '.join(model.joint_names)}) in {shown}"


def resolution_table(model: Any, accuracy: float, result: Any) -> Table:
    """The ``design resolution`` table: per configuration and joint the guaranteed
    tolerance and its sampled upper bound (in a readable unit such as urad), the encoder
    counts per revolution and bits, and per configuration the ratio guaranteed / sampled.

    Unconstrained joints read "any" (no encoder needed); infeasible configurations "-".
    """
    tol = result.tolerance()
    up = result.sampled_tolerance()
    counts = result.counts_per_revolution()
    bits = result.bits()
    angular = np.asarray(result.angular, dtype=bool)
    shown = [_display(tol[:, i], bool(angular[i]), model) for i in range(tol.shape[1])]
    # a joint without a finite tolerance (unconstrained everywhere) reads "any": no unit
    sized = [np.isfinite(tol[:, i]).any() for i in range(tol.shape[1])]
    units = {u for (_, u), ok in zip(shown, sized, strict=True) if ok} or {shown[0][1]}
    head = f"\n[{units.pop()}]" if len(units) == 1 else ""
    table = Table(
        title=escape(
            f"{model.name}: joint tolerances guaranteed for +/- {accuracy:g} "
            f"{model.length_unit} on each axis"
        ),
        caption=escape(f"config: {_config_note(model)}; ")
        + "tol: guaranteed +/- error of the joint value; sampled: where sampling first "
        "breaks the accuracy; counts/rev and bits: encoder for a resolution of 2 x tol; "
        "guar./sampled: 1 = the guarantee is exact",
        box=box.SIMPLE_HEAD,
        padding=(0, 1),
    )
    for name in ("no.", "config", "joint", f"tol{head}", f"sampled{head}"):
        right = name.startswith(("no.", "tol", "sampled"))
        table.add_column(escape(name), justify="right" if right else "left", overflow="fold")
    if not head:
        table.add_column("unit", overflow="fold")
    for name in ("counts\n/rev", "bits", "guar./\nsampled"):
        table.add_column(name, justify="right", overflow="fold")
    notes = _ratio_notes(result)
    for k in range(len(tol)):
        for i, joint in enumerate(result.joints):
            first = i == 0
            cells = [
                str(k + 1) if first else "",
                escape(_config_text(result, k)) if first else "",
                joint,
                _number(tol[k, i] * shown[i][0]),
                _number(up[k, i] * shown[i][0]),
            ]
            if not head:
                cells.append(shown[i][1])
            cells += [_number(counts[k, i], ".0f"), _number(bits[k, i], ".0f")]
            cells.append(notes[k] if first else "")
            table.add_row(*cells, end_section=i == len(result.joints) - 1)
    return table
