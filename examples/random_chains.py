"""A fixed, seeded generator of random serial micro-manipulators, for tightness benchmarks.

Each chain has 2 to 7 joints of every type (revolute, prismatic, helical) with random axes
and axis points on an arm of about 200 mm, axis tolerances uniform between 1e-5 and 1e-2
per component, axis point tolerances up to 0.06 mm, joint value tolerances up to 0.01 deg
(0.2 um for prismatic joints) and three random configurations. The same seed gives the same
model on every machine (NumPy's PCG64 with the seed), so a benchmark's table over
``chains(200)`` is reproducible.

:func:`issue_chain` is a five-joint chain (revolute, revolute, prismatic, revolute,
revolute) like issue 14's: the one of this generator on which the former ``auto`` was
loosest in y (1.22x the near-true hull; see :data:`ISSUE_SEED`).

Use::

    from random_chains import chains, random_chain   # examples/ on the path
    chain, configs = random_chain(7)                 # an AnalysedChain and (3, n) configs
    for chain, configs in chains(200): ...

or ``python examples/random_chains.py 7`` to print a model as YAML.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

import premo

#: joint types drawn
KINDS = ("revolute", "prismatic", "helical")
#: seed of :func:`chains` by default
SEED = 20261216
#: configurations per chain
N_CONFIGS = 3


def _direction(rng: np.random.Generator) -> list[float]:
    """A unit direction rounded to 6 digits (a model file's numbers are short decimals);
    half of the time a coordinate axis, as in most stages."""
    if rng.random() < 0.5:
        v = np.zeros(3)
        v[rng.integers(3)] = rng.choice([-1.0, 1.0])
    else:
        v = rng.normal(size=3)
        v /= np.linalg.norm(v)
    return [round(float(x), 6) for x in v]


def _joint(rng: np.random.Generator, name: str, kind: str, at: np.ndarray) -> dict[str, Any]:
    """One joint of type ``kind`` whose axis passes through ``at`` (mm)."""
    axis_tol = [float(f"{rng.uniform(1e-5, 1e-2):.2g}") for _ in range(3)]
    j: dict[str, Any] = {"name": name, "type": kind, "axis": _direction(rng), "axis_tol": axis_tol}
    if kind == "prismatic":
        j["value_tol"] = float(f"{rng.uniform(0, 2e-4):.2g}")  # mm
        return j
    j["point"] = [round(float(x), 3) for x in at]
    j["point_tol"] = [float(f"{rng.uniform(0, 0.06):.2g}") for _ in range(3)]
    j["value_tol"] = f"{rng.uniform(0, 0.01):.2g} deg"
    if kind == "helical":
        j["pitch"] = round(float(rng.uniform(-2, 2)), 3)  # mm/rad
        j["pitch_tol"] = float(f"{rng.uniform(0, 1e-3):.2g}")
    return j


def _configs(rng: np.random.Generator, kinds: Sequence[str]) -> list[list[float]]:
    """Configurations: angles in [-180, 180] deg, prismatic strokes in [-50, 50] mm."""
    out = []
    for _ in range(N_CONFIGS):
        row = [
            round(float(rng.uniform(-50, 50) if k == "prismatic" else rng.uniform(-180, 180)), 3)
            for k in kinds
        ]
        out.append(row)
    return out


def random_model(
    seed: int, n_joints: int | None = None, kinds: Sequence[str] | None = None
) -> dict[str, Any]:
    """The model mapping (premo's model format, mm and deg) of one random chain.

    Parameters
    ----------
    seed : int
        The chain's seed.
    n_joints : int, optional
        2 to 7 (drawn by default); ignored when ``kinds`` is given.
    kinds : sequence of str, optional
        The joint types, base to tool (drawn by default).
    """
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 8)) if n_joints is None else int(n_joints)
    if kinds is None:
        kinds = [str(k) for k in rng.choice(KINDS, size=n)]
    # the axis points walk away from the base: the arm is about 200 mm from base to tool
    step = 200.0 / len(kinds)
    at = np.zeros(3)
    joints = []
    for i, kind in enumerate(kinds):
        joints.append(_joint(rng, f"j{i + 1}", kind, at))
        at = at + step * np.asarray(_direction(rng))
    tool = at + step * np.asarray(_direction(rng))
    return {
        "name": f"random chain {seed} ({'-'.join(k[0].upper() for k in kinds)})",
        "units": {"length": "mm", "angle": "deg"},
        "joints": joints,
        "tool": {
            "point": [round(float(x), 3) for x in tool],
            "point_tol": [float(f"{rng.uniform(0, 0.06):.2g}") for _ in range(3)],
        },
        "configs": _configs(rng, kinds),
    }


def random_chain(
    seed: int, n_joints: int | None = None, kinds: Sequence[str] | None = None
) -> tuple[premo.Chain, np.ndarray]:
    """One random chain (:func:`random_model`) and its configurations (3, n_joints), deg/mm."""
    model = random_model(seed, n_joints, kinds)
    return premo.load_model(model), np.array(model["configs"], dtype=float)


def chains(count: int = 200, seed: int = SEED) -> Iterator[tuple[premo.Chain, np.ndarray]]:
    """``count`` random chains (:func:`random_chain` with seeds ``seed``, ``seed + 1``...)."""
    for i in range(count):
        yield random_chain(seed + i)


#: the seed of :func:`issue_chain`: of the R-R-P-R-R chains of seeds 0-400, the one on
#: which the former ``auto`` (commit d681b21) was loosest in y against the near-true hull
#: (1.22x at its first configuration; 1.34x was the worst in any coordinate, seed 243).
#: This generator's tolerances do not reproduce the issue's 4.2x: no single axis enters
#: that nonlinearly here, and splitting any one joint's axis 8 ways leaves the mean-value
#: form at 1.3-1.4x: the looseness is spread over many parameters
ISSUE_SEED = 102


def issue_model() -> dict[str, Any]:
    """The model of :func:`issue_chain`."""
    kinds = ("revolute", "revolute", "prismatic", "revolute", "revolute")
    return random_model(ISSUE_SEED, kinds=kinds)


def issue_chain() -> tuple[premo.Chain, np.ndarray]:
    """Issue 14's five-joint chain (R, R, P, R, R) and its configurations."""
    model = issue_model()
    return premo.load_model(model), np.array(model["configs"], dtype=float)


if __name__ == "__main__":
    import yaml

    arg = sys.argv[1] if len(sys.argv) > 1 else "issue"
    print(yaml.safe_dump(issue_model() if arg == "issue" else random_model(int(arg))))
