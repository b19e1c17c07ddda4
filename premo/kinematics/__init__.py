"""Kinematic models of serial manipulators: model files, joints and chains."""

from __future__ import annotations

from premo.kinematics.model import Model, load_model_spec

__all__ = ["Model", "load_model_spec"]
