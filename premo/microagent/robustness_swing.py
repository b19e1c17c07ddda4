"""Guaranteed bounds on the beams' periodic temperature swings over a tolerance box.

The swing is the on-pulse rise ``theta(t_on) - theta(0)`` of a beam section in the periodic
steady state. It depends on the network only: the factors of a tolerance file that enter it
(air gaps, widths, ``h_scale``, gold, absorptance, irradiance) span a box, the rest (friction,
adhesion) do not matter. Over the box, with ``A = -C^-1 G`` and ``b = C^-1 p`` as interval
matrices assembled by the same code as the float network
(:func:`premo.microagent.assembly.network_parts`):

- the area of each section cancels from ``A``'s substrate terms and from ``b``
  (:meth:`~premo.microagent.assembly.NetworkParts.rates`);
- ``Phi_on, d_on`` enclose ``exp(A t_on)`` and ``int_0^t_on exp(A s) b ds``: the interval
  matrix exponential of the augmented matrix ``[[A, b], [0, 0]] t_on``;
  ``Phi_off`` encloses ``exp(A t_off)``;
- the state at switch-off ``y = Phi_off... `` is the fixed point of ``y -> Phi_on Phi_off y +
  d_on``. A box ``Y`` with ``F(Y) ⊆ Y`` for the interval map ``F`` contains the fixed point of
  every member (Brouwer; the point maps are contractions, so the fixed point is unique);
  ``Y`` starts from the hull of float solutions, widened until it maps into itself;
- the swing ``(I - Phi_off) y`` is then enclosed by interval arithmetic.

The enclosure widens in proportion to each factor's range (the dependency between ``y`` and
``Phi_off``, and within the interval matrix exponential): the box is split along the factors
that widen it most, and the hull of the sub-boxes' bounds taken.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

import premo.interval as interval
from premo.interval.linalg import matmul
from premo.microagent.agentmodel import AgentModel
from premo.microagent.assembly import NetworkInputs, network_parts
from premo.microagent.robustness_file import Factor

FloatArray = NDArray[np.float64]
#: the factors that enter the network (and so the swings)
NETWORK = ("air_gap", "width", "h_scale", "gold_fraction", "absorptance", "irradiance")

__all__ = ["NETWORK", "SwingBounds", "swing_bounds"]


@dataclass(frozen=True)
class SwingBounds:
    """Guaranteed ``[low, high]`` of the left and right beam swing (K) at each frequency."""

    frequencies: tuple[float, ...]
    low: FloatArray  # (K, 2)
    high: FloatArray  # (K, 2)
    factors: tuple[str, ...]
    boxes: int

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON types, K."""
        return {
            "frequencies": list(self.frequencies),
            "low": self.low.tolist(),
            "high": self.high.tolist(),
            "factors": list(self.factors),
            "sub_boxes": self.boxes,
            "unit": "K",
        }


def _inputs(model: AgentModel, factors: list[Factor], lo: FloatArray, hi: FloatArray) -> Any:
    """The network inputs as intervals: each factor's sub-range, the rest at nominal."""
    base = NetworkInputs.of(model)
    arrays: dict[str, Any] = {
        k: np.asarray(getattr(base, k), dtype=float).copy()
        for k in ("length", "width", "air_gap", "h_scale", "gold_fraction")
    }
    los = {k: v.copy() for k, v in arrays.items()}
    his = {k: v.copy() for k, v in arrays.items()}
    scal = {"absorptance": [base.absorptance] * 2, "irradiance": [base.irradiance] * 2}
    for f, a, b in zip(factors, lo, hi, strict=True):
        if f.parameter in scal:
            scal[f.parameter] = [a, b]
        else:
            j = model.index(f.target)
            los[f.parameter][j], his[f.parameter][j] = a, b
    ivs = {k: interval.interval(los[k], his[k]) for k in arrays}
    return replace(
        base,
        **ivs,
        absorptance=interval.interval(*scal["absorptance"]),
        irradiance=interval.interval(*scal["irradiance"]),
    )


def _periodic_swing(model: AgentModel, x: Any, frequency: float, beams: list[int]) -> Any:
    """Interval enclosure of the two beams' swings (2,) for one sub-box."""
    a, b = network_parts(model, x, minimum=interval.min).rates()
    n = len(model.sections)
    duty = model.drive.duty
    # the times in interval arithmetic: a rounded quotient is not the period's true share
    f = interval.as_interval(np.float64(frequency))
    d = interval.as_interval(np.float64(duty))
    t_on, t_off = d / f, (interval.as_interval(np.float64(1.0)) - d) / f
    aug = interval.concatenate(
        [interval.concatenate([a, b[:, None]], axis=1), interval.as_interval(np.zeros((1, n + 1)))],
        axis=0,
    )
    e_on = interval.expm(aug * t_on)
    phi_on, d_on = e_on[:n, :n], e_on[:n, n]
    phi_off = interval.expm(a * t_off)
    step = matmul(phi_on, phi_off)
    y = _fixed_point(step, d_on, model, frequency)
    swing = y - matmul(phi_off, y[:, None])[:, 0]
    return swing[beams]


def _fixed_point(step: Any, d: Any, model: AgentModel, frequency: float) -> Any:
    """A box that contains ``y = M y + d`` for every member ``M`` of ``step``, ``d`` of ``d``."""
    mid = (step.lo + step.hi) / 2.0
    guess = np.linalg.solve(np.eye(mid.shape[0]) - mid, (d.lo + d.hi) / 2.0)
    spread = np.abs(guess) * 0.05 + 1e-12
    for _ in range(40):
        box = interval.interval(guess - spread, guess + spread)
        image = matmul(step, box[:, None])[:, 0] + d
        if np.all(image.lo >= box.lo) and np.all(image.hi <= box.hi):
            # tighten: each image of a box that holds the fixed point holds it too
            for _ in range(20):
                image = interval.intersection(matmul(step, image[:, None])[:, 0] + d, image)
            return image
        spread = np.maximum(spread * 2.0, np.maximum(guess - image.lo, image.hi - guess) * 1.5)
    raise ArithmeticError(
        f"{model.source}: no self-mapping box for the periodic state at {frequency:g} Hz"
    )


def _box_bounds(
    model: AgentModel,
    net: list[Factor],
    edges: list[list[tuple[float, float]]],
    frequencies: tuple[float, ...],
    beams: list[int],
) -> tuple[FloatArray, FloatArray, int]:
    """Hull of the sub-boxes' enclosures: the product of each factor's ``edges``."""
    combos = list(itertools.product(*edges)) if net else [()]
    low = np.full((len(frequencies), 2), np.inf)
    high = np.full((len(frequencies), 2), -np.inf)
    for combo in combos:
        lo = np.array([c[0] for c in combo])
        hi = np.array([c[1] for c in combo])
        x = _inputs(model, net, lo, hi)
        for i, freq in enumerate(frequencies):
            s = _periodic_swing(model, x, freq, beams)
            low[i] = np.minimum(low[i], s.lo)
            high[i] = np.maximum(high[i], s.hi)
    return low, high, len(combos)


def swing_bounds(
    model: AgentModel,
    factors: tuple[Factor, ...],
    frequencies: tuple[float, ...],
    splits: int = 2,
    split_factors: int = 4,
) -> SwingBounds:
    """Guaranteed swing bounds over the box of the network factors among ``factors``.

    Parameters
    ----------
    model : AgentModel
        The nominal agent (with the readings to bound under).
    factors : tuple of Factor
        The tolerance file's factors; those not in :data:`NETWORK` are ignored.
    frequencies : tuple of float
        Pulse frequencies, Hz.
    splits : int
        Parts per factor for the ``split_factors`` factors whose own range, alone, gives the
        widest enclosure (the enclosure widens in proportion to each factor's range).
    """
    net = [f for f in factors if f.parameter in NETWORK and f.high > f.low]
    beams = [model.index(model.actuator_left), model.index(model.actuator_right)]
    whole = [[(f.low, f.high)] for f in net]
    widths = []
    for k in range(len(net)):
        alone = [[(g.nominal, g.nominal)] for g in net]
        alone[k] = whole[k]
        lo, hi, _ = _box_bounds(model, net, alone, frequencies[:1], beams)
        widths.append(float(np.max(hi - lo)))
    chosen = set(np.argsort(widths)[::-1][:split_factors].tolist())
    edges = [
        list(itertools.pairwise(np.linspace(f.low, f.high, splits + 1)))
        if k in chosen
        else whole[k]
        for k, f in enumerate(net)
    ]
    low, high, boxes = _box_bounds(model, net, edges, frequencies, beams)
    return SwingBounds(tuple(frequencies), low, high, tuple(f.name for f in net), boxes)
