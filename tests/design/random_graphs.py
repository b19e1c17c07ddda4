"""Random expression graphs, boxes and constraints with known solutions, for the contractor
tests (shared by the test module and the script that recorded the reference results)."""

from __future__ import annotations

import numpy as np

from premo.design import Function, constant, cos, sin, sqr, variables
from premo.design.graph import Node
from premo.interval import Interval

OPS = ("add", "sub", "mul", "neg", "sin", "cos", "sqr")


def random_function(rng: np.random.Generator, k: int, size: int, m: int) -> Function:
    """A graph of ``size`` random operations over ``k`` variables, ``m`` outputs.

    Leaves are the variables, exact constants and interval constants; operands are drawn
    among all nodes made so far (shared subexpressions), so the graph is a DAG.
    """
    pool: list[Node] = list(variables(k))
    for _ in range(size):
        op = OPS[int(rng.integers(len(OPS)))]
        a = pool[int(rng.integers(len(pool)))]
        if op in ("add", "sub", "mul"):
            r = rng.random()
            if r < 0.2:
                b: Node = constant(float(np.round(rng.uniform(-2, 2), 3)))
            elif r < 0.3:
                c = float(rng.uniform(-2, 2))
                b = constant(Interval(c, c + 0.01))
            else:
                b = pool[int(rng.integers(len(pool)))]
            if rng.random() < 0.5:
                a, b = b, a
            node = a + b if op == "add" else a - b if op == "sub" else a * b
        elif op == "neg":
            node = -a
        else:
            node = {"sin": sin, "cos": cos, "sqr": sqr}[op](a)
        pool.append(node)
    outs = [n for n in pool[k:] if n.op not in ("var", "const")] or pool[:1]
    picks = rng.choice(len(outs), size=min(m, len(outs)), replace=False)
    return Function([outs[int(i)] for i in picks], k)


def random_case(
    rng: np.random.Generator, k: int, size: int, m: int, batch: int
) -> tuple[Function, Interval, Interval]:
    """A function, boxes (batch, k) and constraints (m,) that some points of some boxes meet
    (the constraints are a neighbourhood of the image of a random point)."""
    f = random_function(rng, k, size, m)
    centre = rng.uniform(-2, 2, k)
    half = rng.uniform(0.01, 1.0, (batch, k))
    shift = rng.uniform(-3, 3, (batch, k)) * half
    boxes = Interval(centre + shift - half, centre + shift + half)
    y = f.evaluate_points(centre[None])[0]
    w = rng.uniform(0.0, 0.2, y.shape[0]) * (1 + np.abs(y))
    return f, boxes, Interval(y - w, y + w)
