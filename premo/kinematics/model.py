"""Model files of serial manipulators with toleranced parameters.

A model file is YAML (or an equivalent mapping) describing a serial chain in the product of
exponentials (POE) form: joint screws in the space frame at the zero configuration, the tool
pose at that configuration, and optional fixture interfaces whose clearances add error
transforms. Every uncertain parameter is a closed box of reals; :func:`load_model_spec`
validates a file and returns a :class:`Model` whose numbers are in premo's internal units.
The format, the units of numbers, the semantics of every field and how numbers are enclosed
are documented in ``docs/model-format.md``.

This module is the public face of the reader; the work is done in
:mod:`premo.kinematics.specs` (the parts), :mod:`premo.kinematics.manipulator` (the
model), :mod:`premo.kinematics.values` (the numbers) and :mod:`premo.kinematics.reader`
(the parts read from a file).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from premo.errors import ModelError, PremoError
from premo.kinematics.manipulator import Model
from premo.kinematics.reader import ModelReader
from premo.kinematics.specs import (
    Box,
    Configurations,
    FixtureSpec,
    JointSpec,
    NamedParameter,
    ParameterRow,
    ToolSpec,
)
from premo.yamlfile import read_yaml

__all__ = [
    "BUNDLED_MODELS",
    "Box",
    "Configurations",
    "FixtureSpec",
    "JointSpec",
    "Model",
    "NamedParameter",
    "ParameterRow",
    "ToolSpec",
    "bundled_model_path",
    "load_model_spec",
]

#: names of the models shipped in premo/data/models (``xy_theta_stage`` is the default)
BUNDLED_MODELS: tuple[str, ...] = ("xy_theta_stage",)


def bundled_model_path(name: str = "xy_theta_stage") -> Path:
    """Path of a model file shipped with premo (see :data:`BUNDLED_MODELS`).

    The default is the thesis's XY-theta stage with its fixture stack-up (section 5.5).
    """
    if name not in BUNDLED_MODELS:
        raise PremoError(f"no bundled model {name!r}; bundled: {', '.join(BUNDLED_MODELS)}")
    return Path(str(resources.files("premo").joinpath("data", "models", f"{name}.yaml")))


def load_model_spec(source: str | os.PathLike[str] | Mapping[str, Any]) -> Model:
    """Read and validate a model file (or an equivalent mapping).

    Parameters
    ----------
    source : str, path-like or mapping
        A YAML file, or the mapping it would load to (reported as ``"<dict>"``).

    Returns
    -------
    Model
        Validated, with every quantity in internal units (``docs/model-format.md``).

    Raises
    ------
    premo.errors.ModelError
        Naming the file, the field path (``joints[1].axis``) and what was expected.
    """
    if isinstance(source, Mapping):
        return ModelReader("<dict>").model(source)
    if isinstance(source, str | os.PathLike):
        name = os.fspath(source)
        return ModelReader(name).model(read_yaml(name, "model file"))
    raise ModelError(str(type(source).__name__), "(source)", "a file path or a mapping")
