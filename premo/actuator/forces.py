"""Actuator outputs at a node: free deflection, blocked force, stiffness, heating and cooling
forces (the balancing-force method of thesis fig. 7.11), deflection versus temperature.

Along a unit direction ``d`` at a node, with ``C = d^T K^-1 d`` the compliance there and
``delta = d . u(T)`` the free deflection at the temperatures ``T``:

- stiffness ``k = 1 / C``;
- blocked force ``k delta``: what a rigid stop at the undeflected position feels;
- heating force: the balancing force that cancels the deflection at ``T``;
- cooling force: the force that produces the same deflection ``delta`` at zero rise.

In the linear frame the three forces are equal. With ``second_order=True`` every state is
solved with the geometric stiffness of its own axial forces (the heating state is hot and
blocked, its beams in compression and softer; the cooling state is cold and only loaded), so
heating and cooling forces differ, as the thesis found in SUGAR.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from premo.actuator.heat import HeatResult
from premo.actuator.mesh import FloatArray
from premo.actuator.netlist import Netlist
from premo.actuator.statics import FrameModel
from premo.errors import ModelError, PremoError

__all__ = ["ForceResult", "default_direction", "deflection_curve", "forces", "scaled_model"]


@dataclass(frozen=True)
class ForceResult:
    """Forces at a node along a direction, SI units (see the module text).

    Attributes
    ----------
    node : str
    direction : tuple of float
        The unit direction.
    free_deflection : float
        m.
    blocked_force, heating_force, cooling_force : float
        N, positive along the free deflection's sense when ``free_deflection > 0``.
    stiffness : float
        N/m, at zero rise.
    buckling_factor : float or None
        Of the free, heated state.
    warnings : tuple of str
    second_order : bool
    """

    node: str
    direction: tuple[float, float]
    free_deflection: float
    blocked_force: float
    heating_force: float
    cooling_force: float
    stiffness: float
    buckling_factor: float | None
    warnings: tuple[str, ...]
    second_order: bool


def _model(netlist: Netlist | FrameModel) -> FrameModel:
    return netlist if isinstance(netlist, FrameModel) else FrameModel(netlist)


def _check_node(model: FrameModel, node: str, option: str) -> None:
    net = model.netlist
    if node not in net.nodes:
        known = ", ".join(list(net.nodes)[:12])
        raise PremoError(f"{option}: expected a node of {net.source} ({known}; got {node!r})")
    if node in net.anchors:
        raise PremoError(
            f"{option}: expected a node that is not an anchor ({node!r} is clamped in {net.source})"
        )


def default_direction(model: FrameModel, node: str) -> tuple[float, float]:
    """The direction of the node's free thermal deflection ((0, 1) when it does not move)."""
    u = model.solve_free(model.applied + model.thermal)
    i = model.mesh.node_index[node]
    ux, uy = float(u[3 * i]), float(u[3 * i + 1])
    norm = float(np.hypot(ux, uy))
    if norm == 0.0:
        return 0.0, 1.0
    return ux / norm, uy / norm


def _unit(direction: Sequence[float]) -> tuple[float, float]:
    d = np.asarray(direction, dtype=float)
    norm = float(np.linalg.norm(d)) if d.shape == (2,) else 0.0
    if not np.isfinite(norm) or norm == 0.0:
        raise PremoError(f"--direction: expected a non-zero finite pair x,y (got {direction!r})")
    return float(d[0] / norm), float(d[1] / norm)


def _linear_forces(
    node: str,
    d: Any,
    delta: float,
    stiffness: float,
    buckling_factor: float | None,
    warns: list[str],
) -> ForceResult:
    """Linear theory: blocked, heating and cooling force are all ``stiffness * delta``."""
    force = stiffness * delta
    return ForceResult(
        node, d, delta, force, force, force, stiffness, buckling_factor, tuple(warns), False
    )


def forces(
    netlist: Netlist | FrameModel,
    node: str,
    direction: Sequence[float] | None = None,
    *,
    second_order: bool = False,
    option: str = "node",
) -> ForceResult:
    """Blocked, heating and cooling force and the stiffness at a node.

    Parameters
    ----------
    netlist : Netlist or FrameModel
    node : str
        A netlist node that is not an anchor.
    direction : pair of float, optional
        Default: the direction of the node's free deflection.
    second_order : bool
        Solve every state with its geometric stiffness (see the module text).
    option : str
        How errors name the node (``--node`` on the command line).
    """
    model = _model(netlist)
    _check_node(model, node, option)
    d = _unit(direction) if direction is not None else default_direction(model, node)
    unit = model.unit_load(node, d)
    compliance = float(unit @ model.solve_free(unit))
    stiffness = 1.0 / compliance
    free = model.static(second_order=second_order)
    delta = free.along(node, d)
    warns = list(free.warnings)
    if not second_order or (free.buckling_factor is not None and free.buckling_factor <= 1):
        return _linear_forces(node, d, delta, stiffness, free.buckling_factor, warns)
    found = _second_order_forces(model, unit, stiffness * delta, delta, free.u)
    if found is None:
        warns.append("the geometric stiffness is singular in a blocked state: linear forces")
        return _linear_forces(node, d, delta, stiffness, free.buckling_factor, warns)
    heating, cooling = found
    return ForceResult(
        node,
        d,
        delta,
        heating,
        heating,
        cooling,
        stiffness,
        free.buckling_factor,
        tuple(warns),
        True,
    )


def _second_order_forces(
    model: FrameModel, unit: FloatArray, linear: float, delta: float, u_free: FloatArray
) -> tuple[float, float] | None:
    """Heating and cooling forces with the geometric stiffness of each state's own axial
    forces: the hot state held at zero deflection, the cold state pushed to ``delta``."""
    hot = model.applied + model.thermal
    blocked = model.solve_free(hot - linear * unit)
    lu_hot = model.tangent(model.axial(blocked, thermal=True))
    pushed = model.solve_free(model.applied + linear * unit)
    lu_cold = model.tangent(model.axial(pushed, thermal=False))
    if lu_hot is None or lu_cold is None:
        return None
    free = model.free

    def along(lu: Any, f: FloatArray) -> float:
        return float(unit[free] @ lu.solve(f[free]))

    heating = along(lu_hot, hot) / along(lu_hot, unit)
    cooling = (delta - along(lu_cold, model.applied)) / along(lu_cold, unit)
    return heating, cooling


def scaled_model(model: FrameModel, max_rise: float) -> FrameModel:
    """The same frame with its temperature field scaled so that its hottest element is
    ``max_rise`` (K); the thesis sweeps the hot-beam temperature this way."""
    rises = model.heat.element_rises
    peak = float(np.max(np.abs(rises))) if rises.size else 0.0
    if peak == 0.0:
        raise ModelError(
            model.netlist.source,
            "beams",
            "a temperature field to scale (no beam has a temperature rise and no heat source "
            "heats one)",
        )
    s = max_rise / peak
    # the heat model is linear: the absorbed and Joule powers scale with the rises
    heat = HeatResult(
        model.heat.point_rises * s, rises * s, model.heat.absorbed * s, model.heat.joule * s
    )
    return FrameModel(model.netlist, heat)


def deflection_curve(
    netlist: Netlist | FrameModel,
    node: str,
    rises: ArrayLike,
    direction: Sequence[float] | None = None,
    *,
    second_order: bool = False,
) -> FloatArray:
    """Free deflection of a node (m) along a direction at each hottest-element rise (K)."""
    model = _model(netlist)
    _check_node(model, node, "node")
    d = _unit(direction) if direction is not None else default_direction(model, node)
    out = [
        scaled_model(model, float(r)).static(second_order=second_order).along(node, d)
        for r in np.atleast_1d(np.asarray(rises, dtype=float))
    ]
    return np.asarray(out)
