"""The chain with its analysis at hand: ``premo.load_model(...).bounds()``.

:class:`premo.kinematics.chain.Chain` knows kinematics only (kinematics does not know
analysis); :class:`AnalysedChain` adds the analysis front ends as methods, for convenience.
:func:`premo.load_model` and ``premo.Chain`` give this class.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy.typing as npt

from premo.analysis.bounds import Bounds, bounds
from premo.analysis.montecarlo import MonteCarlo, monte_carlo
from premo.kinematics.chain import Chain
from premo.kinematics.model import load_model_spec


class AnalysedChain(Chain):
    """A :class:`~premo.kinematics.chain.Chain` with :meth:`bounds` and :meth:`monte_carlo`."""

    def bounds(
        self,
        configs: npt.ArrayLike | None = None,
        method: str = "auto",
        subdivide: Mapping[str, int] | None = None,
        budget: float | None = None,
        work: int | None = None,
        *,
        target: float | None = None,
        time_budget: float | None = None,
    ) -> Bounds:
        """Guaranteed pose bounds: see :func:`premo.analysis.bounds.bounds`."""
        return bounds(
            self,
            configs,
            method=method,
            subdivide=subdivide,
            budget=budget,
            work=work,
            target=target,
            time_budget=time_budget,
        )

    def monte_carlo(
        self,
        configs: npt.ArrayLike | None = None,
        samples: int = 1000,
        rng: Any = 0,
        parameters: npt.ArrayLike | None = None,
    ) -> MonteCarlo:
        """Sampled poses: see :func:`premo.analysis.montecarlo.monte_carlo`."""
        return monte_carlo(self, configs, samples=samples, rng=rng, parameters=parameters)

    def _repr_html_(self) -> str:
        """Notebook form: the parameter table."""
        from premo.analysis.html import chain_html

        return chain_html(self)


def load_model(source: Any) -> AnalysedChain:
    """Load and validate a model file (or mapping) and build its :class:`AnalysedChain`.

    Raises
    ------
    premo.errors.ModelError
        Naming the file, the field and what was expected.
    """
    return AnalysedChain(load_model_spec(source))


__all__ = ["AnalysedChain", "load_model"]
