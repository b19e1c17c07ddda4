"""Robustness of a steering design: crossover and peak under tolerances and model readings.

``premo agent robustness`` draws the factors of a tolerance file
(:mod:`premo.microagent.robustness_file`), evaluates every sample under every combination of
the readings it lists, and reports per combination the probability that the angular velocity
changes sign (a crossover exists) in the search range, the distributions of the crossover and
the peak frequencies, the turn rate at the operating frequencies (its sign margin), the beam
temperature swings, and a one-at-a-time sensitivity ranking of the crossover.

Each sample is evaluated through the periodic steady state in closed form
(:mod:`premo.microagent.periodic`), the quasi-static walker's own steady state without its
time series. Samples are independent: :func:`robustness` takes a ``runner`` that maps the
evaluation over chunks of samples, in this process by default, or on Dask (the command
line's ``--workers``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.errors import PremoError
from premo.microagent import periodic
from premo.microagent.agent import Agent, crossover_frequency, sweep
from premo.microagent.agentmodel import AgentModel, Readings
from premo.microagent.robustness_file import Factor, Tolerances, model_with

FloatArray = NDArray[np.float64]
#: the frequency range searched for the crossover and the peak, Hz
SEARCH = (200.0, 5000.0)
#: grid points per decade that bracket the sign change and the peak
PER_DECADE = 25

#: ``runner(function, chunks)``: the results of ``function(chunk)`` for each chunk, in order
Runner = Callable[[Callable[[Any], Any], Sequence[Any]], list[Any]]

__all__ = [
    "SEARCH",
    "CrossoverSensitivity",
    "Evaluation",
    "Robustness",
    "Summary",
    "evaluate",
    "robustness",
    "steady_point",
]


def _grid() -> FloatArray:
    lo, hi = SEARCH
    return np.geomspace(lo, hi, math.ceil(PER_DECADE * math.log10(hi / lo)) + 1)


def _sides(agent: Agent, freqs: FloatArray) -> FloatArray:
    """Side velocities (F, 2): the closed form, or the walker where it does not apply."""
    duty = agent.model.drive.duty
    try:
        return periodic.side_velocities(
            agent.network, agent.walkers, agent.beam_indices, freqs, duty
        )
    except periodic.NotUnimodalError:
        return sweep(agent, "frequency", freqs).side_velocities


def steady_point(agent: Agent, frequency: float) -> tuple[float, float]:
    """Forward (m/s) and angular (rad/s) periodic-steady-state velocity at one frequency."""
    s = _sides(agent, np.array([frequency]))[0]
    return 0.5 * (s[0] + s[1]), (s[1] - s[0]) / agent.model.track


def _curves(agent: Agent, freqs: FloatArray) -> tuple[FloatArray, FloatArray]:
    sides = _sides(agent, freqs)
    return 0.5 * sides.sum(axis=1), (sides[:, 1] - sides[:, 0]) / agent.model.track


#: points of each vectorised refinement round, and the rounds (each narrows 16-fold)
_REFINE, _ROUNDS = 17, 3


def _crossover(agent: Agent, freqs: FloatArray, omega: FloatArray) -> float:
    """The first sign change of ``omega`` on ``freqs``, narrowed on finer grids (each round
    one vectorised evaluation) and read off linearly within the last step."""
    change = np.nonzero(omega[:-1] * omega[1:] < 0)[0]
    if change.size == 0:
        return math.nan
    lo, hi = float(freqs[change[0]]), float(freqs[change[0] + 1])
    for _ in range(_ROUNDS):
        grid = np.linspace(lo, hi, _REFINE)
        w = _curves(agent, grid)[1]
        found = np.nonzero(w[:-1] * w[1:] <= 0)[0]
        if found.size == 0:  # rounding moved a root of |omega| ~ 1e-20 off the bracket
            return 0.5 * (lo + hi)
        k = int(found[0])
        lo, hi, w_lo, w_hi = grid[k], grid[k + 1], w[k], w[k + 1]
    return float(lo - w_lo * (hi - lo) / (w_hi - w_lo)) if w_hi != w_lo else 0.5 * (lo + hi)


def _peak(agent: Agent, freqs: FloatArray, fwd: FloatArray) -> float:
    """The interior maximum of ``fwd`` on ``freqs``, narrowed on finer grids and read off the
    parabola through the best three points."""
    i = int(np.argmax(fwd))
    if i in (0, freqs.size - 1) or fwd[i] <= 0:
        return math.nan
    lo, hi = math.log(freqs[i - 1]), math.log(freqs[i + 1])
    for _ in range(_ROUNDS):
        grid = np.linspace(lo, hi, _REFINE)
        v = _curves(agent, np.exp(grid))[0]
        k = min(max(int(np.argmax(v)), 1), _REFINE - 2)
        lo, hi = grid[k - 1], grid[k + 1]
    a, b, c = v[k - 1], v[k], v[k + 1]
    step = grid[1] - grid[0]
    denom = a - 2 * b + c
    shift = 0.5 * step * (a - c) / denom if denom < 0 else 0.0
    return float(math.exp(grid[k] + shift))


def _swings(agent: Agent, freqs: Sequence[float]) -> FloatArray:
    """On-pulse rise ``theta(t_on) - theta(0)`` (K) of the two beams in periodic steady state,
    shape (len(freqs), 2)."""
    net, duty = agent.network, agent.model.drive.duty
    beams = list(agent.beam_indices)
    out = np.empty((len(freqs), 2))
    for k, f in enumerate(freqs):
        start = net.periodic_starts(1.0 / f, duty)[0]
        out[k] = (net.propagate(start, duty / f, 1.0) - start)[beams]
    return out


@dataclass
class Evaluation:
    """What one chunk of samples gives under one reading combination (S samples)."""

    crossover: FloatArray  # (S,), Hz, NaN where the sign does not change
    peak: FloatArray  # (S,), Hz, NaN without an interior peak
    omega: FloatArray  # (S, K), rad/s at the operating frequencies
    forward: FloatArray  # (S, K), m/s at the operating frequencies
    swings: FloatArray  # (S, K, 2), K


def evaluate(
    model: AgentModel,
    factors: tuple[Factor, ...],
    values: FloatArray,
    readings: Readings,
    operating: tuple[float, ...],
) -> Evaluation:
    """Evaluate the samples ``values`` (S, factors) of ``model`` under ``readings``."""
    grid = _grid()
    s, k = values.shape[0], len(operating)
    out = Evaluation(
        np.full(s, math.nan),
        np.full(s, math.nan),
        np.empty((s, k)),
        np.empty((s, k)),
        np.empty((s, k, 2)),
    )
    ops = np.asarray(operating, dtype=float)
    for i in range(s):
        agent = Agent(replace(model_with(model, factors, values[i]), readings=readings))
        sides = _sides(agent, np.concatenate([grid, ops]))
        fwd = 0.5 * sides.sum(axis=1)
        omega = (sides[:, 1] - sides[:, 0]) / agent.model.track
        n = grid.size
        out.crossover[i] = _crossover(agent, grid, omega[:n])
        out.peak[i] = _peak(agent, grid, fwd[:n])
        out.omega[i], out.forward[i] = omega[n:], fwd[n:]
        out.swings[i] = _swings(agent, operating)
    return out


def _evaluate_chunk(job: tuple[Any, ...]) -> Evaluation:
    with warnings.catch_warnings():
        # one sample's Biot or temperature warning is the nominal agent's, said once by it
        warnings.simplefilter("ignore")
        return evaluate(*job)


def _quantiles(x: FloatArray) -> dict[str, float] | None:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return None
    q5, q50, q95 = np.quantile(x, [0.05, 0.5, 0.95])
    return {"median": float(q50), "p05": float(q5), "p95": float(q95)}


@dataclass
class Summary:
    """The report of one reading combination."""

    readings: Readings
    samples: int
    crossover_probability: float
    crossover: dict[str, float] | None
    peak: dict[str, float] | None
    sign_kept: FloatArray  # (K,): share of samples turning as the nominal agent does
    sign_margin: FloatArray  # (K,), rad/s: 5 % quantile of nominal sign x omega
    swing_range: FloatArray  # (K, 2, 2): sampled (min, max) per frequency and beam, K
    evaluation: Evaluation = field(repr=False)


@dataclass
class CrossoverSensitivity:
    """The crossover with one factor at each end of its range, the others nominal."""

    factor: str
    low: float  # Hz (NaN: no crossover there)
    high: float

    @property
    def effect(self) -> float:
        """Half the change of the crossover across the range, Hz (inf when it vanishes)."""
        if not (math.isfinite(self.low) and math.isfinite(self.high)):
            return math.inf
        return 0.5 * (self.high - self.low)


@dataclass
class Robustness:
    """A robustness run: the nominal figures, one summary per reading combination, the
    sensitivity ranking, and (optionally) guaranteed swing bounds."""

    agent: str
    tolerances: Tolerances
    samples: int
    seed: int
    operating: tuple[float, ...]
    nominal_crossover: float
    nominal_omega: FloatArray  # (K,)
    summaries: list[Summary]
    sensitivity: list[CrossoverSensitivity]
    swing_bounds: list[Any] = field(default_factory=list)  # per combination, see robustness_swing


def _summary(readings: Readings, ev: Evaluation, nominal_omega: FloatArray) -> Summary:
    sign = np.sign(nominal_omega)
    turned = ev.omega * sign
    return Summary(
        readings=readings,
        samples=ev.crossover.size,
        crossover_probability=float(np.mean(np.isfinite(ev.crossover))),
        crossover=_quantiles(ev.crossover),
        peak=_quantiles(ev.peak),
        sign_kept=np.mean(turned > 0, axis=0),
        sign_margin=np.quantile(turned, 0.05, axis=0),
        swing_range=np.stack([ev.swings.min(axis=0), ev.swings.max(axis=0)], axis=-1),
        evaluation=ev,
    )


def _merge(parts: list[Evaluation]) -> Evaluation:
    return Evaluation(
        *(np.concatenate([getattr(p, n) for p in parts]) for n in Evaluation.__dataclass_fields__)
    )


def _in_process(func: Callable[[Any], Any], chunks: Sequence[Any]) -> list[Any]:
    return [func(c) for c in chunks]


def robustness(
    agent: Agent,
    tolerances: Tolerances,
    samples: int = 1000,
    seed: int = 0,
    runner: Runner | None = None,
    chunk: int = 100,
) -> Robustness:
    """Sample the tolerance box and evaluate every reading combination.

    Parameters
    ----------
    agent : Agent
        The nominal agent.
    tolerances : Tolerances
    samples : int
        Draws of the factors (the same draws for every reading combination).
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    runner : callable, optional
        Maps the evaluation over chunks (default: in this process, in order).
    chunk : int
        Samples per chunk.

    Raises
    ------
    PremoError
        When the nominal agent has no crossover and no operating frequencies are given.
    """
    if samples < 1:
        raise PremoError(f"samples: expected at least 1, got {samples}")
    model = agent.model
    if any(r.rotation != "kinematic" for r in tolerances.readings):
        raise PremoError(
            f"{model.source}: model.rotation: robustness samples the kinematic rotation only "
            "(under eq7.21 no agent turns: the drive torque stays below the friction moment)"
        )
    operating = tolerances.operating_frequencies
    try:
        fc = crossover_frequency(agent, *SEARCH)
    except PremoError:
        fc = math.nan
    if not operating:
        if not math.isfinite(fc):
            raise PremoError(
                f"{tolerances.source}: operating_frequencies: the nominal agent has no "
                "crossover to place them around; give them in the file"
            )
        operating = (0.8 * fc, 1.25 * fc)
    nominal_omega = np.array(
        [agent.with_drive(frequency=f).steady_velocity()[1] for f in operating]
    )
    values = tolerances.draw(samples, seed)
    run = runner or _in_process
    summaries = []
    for readings in tolerances.readings:
        jobs = [
            (model, tolerances.factors, values[i : i + chunk], readings, operating)
            for i in range(0, samples, chunk)
        ]
        ev = _merge(run(_evaluate_chunk, jobs))
        summaries.append(_summary(readings, ev, nominal_omega))
    return Robustness(
        agent=model.name,
        tolerances=tolerances,
        samples=samples,
        seed=seed,
        operating=operating,
        nominal_crossover=fc,
        nominal_omega=nominal_omega,
        summaries=summaries,
        sensitivity=sensitivity(model, tolerances, tolerances.readings[0], run),
    )


def sensitivity(
    model: AgentModel, tolerances: Tolerances, readings: Readings, runner: Runner | None = None
) -> list[CrossoverSensitivity]:
    """One-at-a-time crossover at each end of every draw's range (factors drawn together move
    together), largest effect first."""
    factors = tolerances.factors
    nominal = np.array([f.nominal for f in factors])
    groups: dict[int, list[int]] = {}
    for k, f in enumerate(factors):
        groups.setdefault(f.draw, []).append(k)
    rows = []
    for members in groups.values():
        for end in ("low", "high"):
            v = nominal.copy()
            v[members] = [getattr(factors[k], end) for k in members]
            rows.append(v)
    job = (model, factors, np.array(rows), readings, (SEARCH[0],))
    ev = (runner or _in_process)(_evaluate_chunk, [job])[0]
    out = [
        CrossoverSensitivity(
            "+".join(factors[k].name for k in members),
            float(ev.crossover[2 * i]),
            float(ev.crossover[2 * i + 1]),
        )
        for i, members in enumerate(groups.values())
    ]
    return sorted(out, key=lambda s: -abs(s.effect))
