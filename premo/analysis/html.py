"""Notebook forms (``_repr_html_``) of a chain (its parameter table) and of pose bounds (a
table and an inline plot of the position error per configuration)."""

from __future__ import annotations

from typing import Any

import numpy as np

from premo.interval.html import fmt, interval_bars, interval_text, table


def chain_html(chain: Any) -> str:
    """The model's name, units and parameter table (as ``premo model check``)."""
    model = chain.model
    rows = [
        [
            r.name,
            r.type,
            r.field + (f" = {r.expression}" if r.expression else ""),
            fmt(r.nominal),
            fmt(r.lo),
            fmt(r.hi),
            fmt(r.tol),
            r.unit,
        ]
        for r in model.parameter_table()
    ]
    caption = (
        f"{model.name}: {model.n_joints} joints ({', '.join(model.joint_names) or 'none'}), "
        f"{len(model.fixtures)} fixtures, {chain.n_parameters} parameters, "
        f"{int(np.count_nonzero(chain.toleranced))} toleranced; units length "
        f"{model.length_unit}, angle {model.angle_unit}"
    )
    head = ["name", "type", "field", "nominal", "lo", "hi", "tol (+/-)", "unit"]
    return table(head, rows, caption)


def bounds_html(b: Any) -> str:
    """Position and orientation-error bounds per configuration, then an inline SVG of the
    position bound minus the nominal tool point (one bar per configuration and axis)."""
    p, o = b.position, b.orientation_error
    rows = []
    for i in range(b.configs.shape[0]):
        cfg = ", ".join(fmt(v) for v in b.configs[i]) or "(no joints)"
        rows.append(
            [cfg]
            + [interval_text(p.lo[i, k], p.hi[i, k]) for k in range(3)]
            + [interval_text(o.lo[i, k], o.hi[i, k]) for k in range(3)]
        )
    head = ["configuration", "x", "y", "z", "rot. about x (rad)", "about y", "about z"]
    caption = (
        f"Guaranteed bounds, method {b.method}, {b.configs.shape[0]} configuration(s), "
        f"{b.seconds * 1e3:.1f} ms (model length unit; rotation vector of R R_nominal^T)"
    )
    nominal = b.nominal[:, :3, 3]
    labels, lo, hi = [], [], []
    for i in range(b.configs.shape[0]):
        for k, axis in enumerate("xyz"):
            labels.append(f"config {i + 1} {axis}")
            lo.append(float(p.lo[i, k] - nominal[i, k]))
            hi.append(float(p.hi[i, k] - nominal[i, k]))
    svg = interval_bars(labels, lo, hi, "position bound minus nominal", "model length unit")
    return table(head, rows, caption) + svg
