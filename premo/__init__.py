"""premo: PREcision and MObility analysis for microrobot design.

Guaranteed (interval) precision analysis of serial manipulators modelled by the product
of exponentials, precision design by set inversion, and mobility analysis of laser-driven
thermal micro-agents.

``premo.load_model`` and ``premo.Chain`` (:class:`premo.analysis.chain.AnalysedChain`: the
kinematic chain with its bounds and Monte Carlo as methods) are loaded on first use, so that
importing one part (``premo.microagent``, say) does not import the others.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = ["Chain", "__version__", "load_model"]

if TYPE_CHECKING:
    from premo.analysis.chain import AnalysedChain as Chain
    from premo.analysis.chain import load_model


def __getattr__(name: str) -> Any:
    if name == "Chain":
        from premo.analysis.chain import AnalysedChain

        return AnalysedChain
    if name == "load_model":
        from premo.analysis.chain import load_model

        return load_model
    raise AttributeError(f"module 'premo' has no attribute {name!r}")
