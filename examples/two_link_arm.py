"""The planar two-link arm of thesis section 6.1, built by hand as an inverse problem.

``x = l1 cos t1 + l2 cos(t1 + t2)``, ``y = l1 sin t1 + l2 sin(t1 + t2)``; angles in rad,
lengths in any unit. Run it to pave the thesis's table 6.1 problem::

    python examples/two_link_arm.py

or import :func:`planar_two_link` (the tests and benchmarks do) and hand its methods to
:func:`premo.design.pave`. The same arm from a model file is ``two_link_sivia.yaml``
(``premo design inverse``), whose graph premo traces from the chain's own code.
"""

from __future__ import annotations

import numpy as np

from premo import interval
from premo.design import Function, InverseProblem, cos, pave, sin, variables
from premo.interval import Interval


def planar_two_link(
    l1: float | Interval = 1.0, l2: float | Interval = 1.0, *, unknown_links: bool = False
) -> InverseProblem:
    """The arm as an :class:`~premo.design.InverseProblem`.

    Parameters
    ----------
    l1, l2 : float or Interval
        Link lengths (an Interval is an uncertain length: a nuisance parameter).
    unknown_links : bool
        If true, the link lengths are unknowns too (a 4-D paving over
        ``(t1, t2, l1, l2)``, as the thesis's box counts suggest it was run), and ``l1``,
        ``l2`` are ignored.
    """
    t1, t2, a1, a2 = variables(4)
    s = t1 + t2
    x = a1 * cos(t1) + a2 * cos(s)
    y = a1 * sin(t1) + a2 * sin(s)
    f = Function([x, y], 4)
    if unknown_links:
        return InverseProblem(f, 4)
    links = interval.stack([interval.as_interval(l1), interval.as_interval(l2)])
    return InverseProblem(f, 2, links)


if __name__ == "__main__":
    arm = planar_two_link(Interval(0.999, 1.001), Interval(0.999, 1.001))
    search = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
    target = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
    paving = pave(
        arm.inclusion,
        search,
        target,
        np.pi / 1800,
        mode="contract",
        contractor=arm.separate,
        centered=arm.centered,
    )
    print(f"{paving.n_inner} inner boxes, inner area {paving.inner_volume:.4e}")
