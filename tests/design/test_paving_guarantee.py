"""The two-link pavings' guarantee checked independently of premo's interval code: every
inner box is proven inner by mpmath's interval arithmetic (the closed form, natural
extension, on sub-boxes where needed), and every sampled solution lies in an inner or a
boundary box (for every mode and the resolutions of the benchmark that run quickly)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mpmath import iv
from two_link_arm import planar_two_link

import premo
from premo.design import Paving, pave
from premo.design.inverse import solve_inverse
from premo.interval import Interval

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
X0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
TARGET = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
LINK = (0.999, 1.001)


def _proven_inner(lo: np.ndarray, hi: np.ndarray, link: tuple[float, float]) -> bool:
    """Whether mpmath's intervals prove ``f(box, every link length) in TARGET``, bisecting
    the box (depth 16 at most) where the natural extension of the whole box is too wide."""
    iv.prec = 80
    ln = iv.mpf(list(link))
    stack = [(lo.astype(float), hi.astype(float), 0)]
    while stack:
        a, b, depth = stack.pop()
        t1, t2 = iv.mpf([a[0], b[0]]), iv.mpf([a[1], b[1]])
        x = ln * iv.cos(t1) + ln * iv.cos(t1 + t2)
        y = ln * iv.sin(t1) + ln * iv.sin(t1 + t2)
        if x.a >= 1.39 and x.b <= 1.41 and y.a >= 1.19 and y.b <= 1.21:
            continue
        if depth >= 16:
            return False
        j = int(np.argmax(b - a))
        cut = 0.5 * (a[j] + b[j])
        left_hi, right_lo = b.copy(), a.copy()
        left_hi[j] = right_lo[j] = cut
        stack += [(a, left_hi, depth + 1), (right_lo, b, depth + 1)]
    return True


def _solutions(n: int, link: tuple[float, float], seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = rng.uniform(X0.lo, X0.hi, (n, 2))
    ls = rng.uniform(*link, (n, 2))
    x = ls[:, 0] * np.cos(t[:, 0]) + ls[:, 1] * np.cos(t.sum(axis=1))
    y = ls[:, 0] * np.sin(t[:, 0]) + ls[:, 1] * np.sin(t.sum(axis=1))
    return t[(np.abs(x - 1.4) <= 0.01) & (np.abs(y - 1.2) <= 0.01)]


def _check(pv: Paving, link: tuple[float, float]) -> None:
    assert pv.n_inner > 0
    bad = [k for k in range(pv.n_inner) if not _proven_inner(pv.inner.lo[k], pv.inner.hi[k], link)]
    assert not bad, f"{len(bad)} inner boxes not proven, first {pv.inner[bad[0]]}"
    sol = _solutions(300_000, link, seed=pv.n_inner)
    assert len(sol) > 20
    _, covered = pv.contains_points(sol)
    assert covered.all()


@pytest.mark.parametrize("eps", [np.pi / 1800, np.pi / 3600])
@pytest.mark.parametrize("mode", ["plain", "centered", "contract"])
def test_the_hand_written_paving_is_guaranteed(mode: str, eps: float) -> None:
    arm = planar_two_link(Interval(*LINK), Interval(*LINK))
    pv = pave(
        arm.inclusion,
        X0,
        TARGET,
        eps,
        mode=mode,  # type: ignore[arg-type]
        contractor=arm.separate,
        centered=arm.centered,
    )
    _check(pv, LINK)


@pytest.mark.parametrize("mode", ["plain", "centered", "contract"])
def test_the_traced_paving_is_guaranteed(mode: str) -> None:
    chain = premo.load_model(EXAMPLES / "two_link_sivia.yaml")
    i = chain.names.index("l1")
    link = (float(chain.lo[i]), float(chain.hi[i]))  # 1 +/- 0.001, rounded outward
    unknowns = {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)}
    target = {"x": (1.39, 1.41), "y": (1.19, 1.21)}
    pv = solve_inverse(chain, unknowns, target, np.pi / 1800, mode=mode)
    _check(pv, link)
