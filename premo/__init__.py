"""premo: PREcision and MObility analysis for microrobot design.

Guaranteed (interval) precision analysis of serial manipulators modelled by the product
of exponentials, precision design by set inversion, and mobility analysis of laser-driven
thermal micro-agents.
"""

from __future__ import annotations

__version__ = "0.1.0"

from premo.kinematics.chain import Chain, load_model

__all__ = ["Chain", "__version__", "load_model"]
