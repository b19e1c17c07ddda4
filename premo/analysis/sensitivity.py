"""Which error source dominates the pose bound (thesis section 5.3, fig. 5.13).

For every uncertain source (a group of parameters such as a joint's axis, its axis point,
its joint-value error, the tool point or a fixture's play; or single parameters) two
measures are computed at each configuration:

- the *split reduction*: the relative shrinkage of the position bound's size when that
  source alone is split into ``k`` parts per parameter and the sub-box results (natural
  extension, thesis method 1, as in the thesis) are hulled. A source whose splitting pays
  much is one whose dependency effects inflate the bound; the thesis reports 36 % for the
  5-DOF stage's joint angle split in 3.
- the *first-order contribution* ``sum_j |J_j| w_j`` over the source's parameters and the
  three position axes, with ``J_j`` the interval Jacobian of the position over the whole
  box (forward-mode duals, the same code as the mean-value form) and ``w_j`` the parameter
  width: the share of the bound that the source causes, to first order.

The *size* of a position box is its volume over the axes on which the unsplit bound has
positive width (the area for a planar case, the length for a line), so that planar models
get a meaningful measure where their volume is zero.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from premo.analysis.bounds import subdivided_box
from premo.analysis.forms import Outputs, evaluate
from premo.errors import PremoError
from premo.interval import Interval, dual, sets
from premo.interval import arithmetic as ar
from premo.interval.ctx import Context, iv
from premo.kinematics.chain import Chain
from premo.kinematics.model import Configurations

#: most sub-boxes one source may be split into (k ** parameters of the source)
MAX_SUBBOXES = 4096
#: bound widths below this fraction of the position magnitude count as flat
NOISE = 1e-9


@dataclass(frozen=True)
class Source:
    """One error source and its sensitivity measures.

    Attributes
    ----------
    name : str
        Group name (``"theta.axis"``, ``"tool.point"``, ``"base plate / table.d"``) or a
        parameter name.
    parameters : tuple of str
        The uncertain parameters it holds.
    size : ndarray, shape (N,)
        Position-bound size with this source split (model length unit to the power of the
        number of measured axes).
    reduction : ndarray, shape (N,)
        ``1 - size / unsplit size``, in [0, 1]; NaN where the unsplit size is zero.
    first_order : ndarray, shape (N, 3)
        ``sum_j |J_j| w_j`` per position axis, model length unit.
    """

    name: str
    parameters: tuple[str, ...]
    size: npt.NDArray[np.float64]
    reduction: npt.NDArray[np.float64]
    first_order: npt.NDArray[np.float64]

    @property
    def mean_reduction(self) -> float:
        """Split reduction averaged over the configurations (NaNs ignored; 0 if all NaN)."""
        r = self.reduction[np.isfinite(self.reduction)]
        return float(r.mean()) if r.size else 0.0

    @property
    def mean_first_order(self) -> float:
        """First-order contribution summed over axes, averaged over configurations."""
        return float(self.first_order.sum(axis=-1).mean())


@dataclass(frozen=True)
class Sensitivity:
    """Sensitivity of the position bound to each error source.

    Attributes
    ----------
    k : int
        Parts per parameter of the split.
    configs : ndarray, shape (N, n_joints)
        Model units.
    axes : tuple of int
        Position axes (0, 1, 2 for x, y, z) that the size measures.
    base_size : ndarray, shape (N,)
        Size of the unsplit natural bound.
    sources : tuple of Source
        Ranked by dominance: largest mean first-order contribution first (the share of the
        bound the source causes); by split reduction when ``first_order`` is off.
    """

    k: int
    configs: npt.NDArray[np.float64]
    axes: tuple[int, ...]
    base_size: npt.NDArray[np.float64]
    sources: tuple[Source, ...]

    @property
    def size_label(self) -> str:
        """``"volume"``, ``"area (x, y)"`` or ``"length (x)"`` for the measured axes."""
        names = ", ".join("xyz"[a] for a in self.axes)
        kind = {3: "volume", 2: "area", 1: "length"}.get(len(self.axes), "size")
        return kind if len(self.axes) == 3 else f"{kind} ({names})"

    def dominant(self) -> Source:
        """The top-ranked source."""
        if not self.sources:
            raise PremoError("the model has no uncertain parameter")
        return self.sources[0]


def source_groups(chain: Chain, by: str = "group") -> dict[str, list[int]]:
    """Uncertain parameters grouped into sources, in chain order.

    Parameters
    ----------
    chain : Chain
    by : {"group", "parameter"}
        ``"group"``: one source per element and field (a joint's axis, point, pitch or
        value; the tool point; a fixture's translation ``d`` or rotation ``theta``; each
        shared parameter of the ``parameters:`` section, by its name).
        ``"parameter"``: one source per scalar parameter.

    Returns
    -------
    dict
        Source name to parameter indices (only parameters with a nonzero width).
    """
    if by not in ("group", "parameter"):
        raise PremoError(f"unknown sensitivity grouping {by!r}; choose 'group' or 'parameter'")
    groups: dict[str, list[int]] = {}
    for i, p in enumerate(chain.parameters):
        if not chain.toleranced[i]:
            continue  # a fixed number: its thin enclosure is no source of error
        if by == "parameter" or not p.name.startswith(f"{p.element}."):
            key = p.name  # a shared parameter of the parameters: section is its own source
        else:
            field = p.name[len(p.element) + 1 :].split(".")[0]
            key = f"{p.element}.{field}"
        groups.setdefault(key, []).append(i)
    return groups


def _size(position: Interval, axes: Sequence[int]) -> npt.NDArray[np.float64]:
    w = sets.wid(position)[..., list(axes)]
    if not len(axes):
        return np.zeros(w.shape[:-1])
    # a box too large for a float volume (joint values near 1e200) has volume inf
    with np.errstate(over="ignore"):
        return np.prod(w, axis=-1)


def sensitivity(
    chain: Chain,
    configs: npt.ArrayLike | None = None,
    k: int = 3,
    by: str = "group",
    first_order: bool = True,
) -> Sensitivity:
    """Rank the error sources of ``chain`` at ``configs`` (see the module docstring).

    Parameters
    ----------
    chain : Chain
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's own configurations by default.
    k : int
        Parts each parameter of a source is split into (the thesis uses 3 and 9).
    by : {"group", "parameter"}
        See :func:`source_groups`.
    first_order : bool
        Also compute ``|J_j| w_j`` (one dual-number evaluation of the chain).

    Raises
    ------
    premo.errors.PremoError
        If ``k < 1``, or a source would need more than :data:`MAX_SUBBOXES` sub-boxes.
    """
    if int(k) < 1:
        raise PremoError(f"sensitivity split needs k >= 1 parts, got {k}")
    k = int(k)
    Q = chain.configurations(configs)
    box = chain.parameter_box()
    base = evaluate(chain, box.reshape(1, -1), Q, "natural")
    base_pos = _position(base)
    widths = sets.wid(base_pos)
    # widths at rounding-noise level (a planar chain's z, ~1e-320) would make the volume
    # a ratio of noise: such axes are left out of the size
    scale = np.maximum(1.0, ar.mag(base_pos).max(axis=-1, keepdims=True))
    axes = tuple(int(a) for a in np.flatnonzero(np.any(widths > NOISE * scale, axis=0)))
    base_size = _size(base_pos, axes)
    groups = source_groups(chain, by)
    for name, idx in groups.items():
        if k ** len(idx) > MAX_SUBBOXES:
            raise PremoError(
                f"splitting source {name!r} ({len(idx)} parameters) into {k} parts each "
                f"needs {k ** len(idx)} sub-boxes; at most {MAX_SUBBOXES} are allowed"
            )
    jac_mag = _position_jacobian_magnitude(chain, Q, box) if first_order and groups else None
    sources = [
        _source(chain, Q, name, idx, k, (base_pos, base_size, axes), jac_mag)
        for name, idx in groups.items()
    ]
    if first_order:
        sources.sort(key=lambda s: (-s.mean_first_order, -s.mean_reduction))
    else:
        sources.sort(key=lambda s: -s.mean_reduction)
    return Sensitivity(k, Q.model, axes, base_size, tuple(sources))


def _source(
    chain: Chain,
    Q: Configurations,
    name: str,
    idx: list[int],
    k: int,
    base: tuple[Interval, npt.NDArray[np.float64], tuple[int, ...]],
    jac_mag: npt.NDArray[np.float64] | None,
) -> Source:
    """The measures of one source: its parameters ``idx`` split in ``k`` parts each
    against the unsplit ``base`` (position box, its size, the measured axes), and its
    first-order contribution from the Jacobian magnitudes (NaN without them)."""
    base_pos, base_size, axes = base
    boxes = subdivided_box(chain.parameter_box(), dict.fromkeys(idx, k))
    pos = sets.intersection(_position(evaluate(chain, boxes, Q, "natural")), base_pos)
    size = _size(pos, axes)
    with np.errstate(divide="ignore", invalid="ignore"):
        red = np.where(base_size > 0, 1.0 - size / np.where(base_size > 0, base_size, 1), np.nan)
    if jac_mag is None:
        fo = np.full((len(Q), 3), np.nan)
    else:
        fo = np.sum(jac_mag[:, :, idx] * (chain.hi - chain.lo)[idx], axis=-1)
    return Source(name, tuple(chain.names[i] for i in idx), size, np.clip(red, 0.0, 1.0), fo)


def _position(outs: Outputs) -> Interval:
    """Position box (N, 3) from the outputs of :func:`~premo.analysis.forms.evaluate`,
    (N, K) each: the point propagation intersected with the transform's translation."""
    t = iv.stack(outs.translation, axis=-1)
    p = iv.stack(outs.position, axis=-1)
    pos = sets.intersection(t, p)  # (N, K, 3)
    return sets.hull(pos, axis=1)


def _position_jacobian_magnitude(
    chain: Chain, Q: Configurations, box: Interval
) -> npt.NDArray[np.float64]:
    """``max |dp_i / dP_j|`` over the box, shape (N, 3, n_parameters) (0 for exact ones)."""
    qb = Interval(Q.lo, Q.hi)[:, None, :]

    def position(ctx: Context, P: Interval) -> list[object]:
        return chain.position(ctx, P, qb)

    free = chain.free_columns(box)
    out = np.zeros((len(Q), 3, chain.n_parameters))
    if not free:
        return out
    jac = dual.jacobian(position, box.reshape(1, -1), free, (len(Q), 1))
    for axis, dx in enumerate(jac):
        # the point propagation's Jacobian
        if dx is None:
            continue
        mag = ar.mag(dx)  # (m, N, 1)
        out[:, axis, free] = np.moveaxis(mag[..., 0], 0, -1)
    return out


__all__ = ["MAX_SUBBOXES", "Sensitivity", "Source", "sensitivity", "source_groups"]
