"""Display units for small errors: pick the unit in which a magnitude reads as 1 to 999.

Tables and figures show a tolerance of 9.1e-5 rad as 91.2 urad, and a position error of
2e-4 mm as 0.2 um. This module imports no plotting library, so the command-line tables use
it as well as the figures.
"""

from __future__ import annotations

import math

#: metres per model length unit (``unit`` is dimensionless and has none)
LENGTH_METRES: dict[str, float] = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "nm": 1e-9}

_LENGTH_STEPS: tuple[tuple[str, float], ...] = (
    ("m", 1.0),
    ("mm", 1e-3),
    ("um", 1e-6),
    ("nm", 1e-9),
    ("pm", 1e-12),
)
#: radians per display unit of the radian family
_RAD_STEPS: tuple[tuple[str, float], ...] = (
    ("rad", 1.0),
    ("mrad", 1e-3),
    ("urad", 1e-6),
    ("nrad", 1e-9),
)
#: degrees per display unit of the degree family (arc minutes and seconds are what
#: drawings of angular tolerances use)
_DEG_STEPS: tuple[tuple[str, float], ...] = (
    ("deg", 1.0),
    ("arcmin", 1.0 / 60.0),
    ("arcsec", 1.0 / 3600.0),
)
_RAD_PER = {"rad": 1.0, "mrad": 1e-3, "urad": 1e-6}

#: how plot labels spell the units that have a nicer typeset form
PRETTY = {"um": "µm", "urad": "µrad"}


def _choose(magnitude: float, steps: tuple[tuple[str, float], ...]) -> tuple[str, float]:
    """The largest step in which ``magnitude`` (in the first step's unit) is >= 1."""
    if not (math.isfinite(magnitude) and magnitude > 0.0):
        return steps[0]
    for label, size in steps:
        if magnitude / size >= 1.0 - 1e-12:
            return label, size
    return steps[-1]


def length_unit(magnitude: float, model_unit: str) -> tuple[float, str]:
    """Factor and label for showing lengths of size ``magnitude`` (in ``model_unit``).

    Parameters
    ----------
    magnitude : float
        A typical absolute value (e.g. the largest error), in the model's length unit.
    model_unit : str
        ``m``, ``mm``, ``um``, ``nm`` or ``unit`` (dimensionless).

    Returns
    -------
    factor : float
        Multiply a value in ``model_unit`` by this to get it in the display unit.
    label : str
        The display unit: ``um`` for 2e-4 mm; a power of ten of ``unit`` for dimensionless
        models (``1e-3 unit``).
    """
    metres = LENGTH_METRES.get(model_unit)
    if metres is None:
        if not (math.isfinite(magnitude) and magnitude > 0.0):
            return 1.0, model_unit
        power = 3 * math.floor(math.log10(magnitude) / 3 + 1e-9)
        power = min(power, 0)
        return (1.0, model_unit) if power == 0 else (10.0**-power, f"1e{power} {model_unit}")
    label, size = _choose(magnitude * metres, _LENGTH_STEPS)
    return metres / size, label


def angle_unit(magnitude: float, model_unit: str) -> tuple[float, str]:
    """Factor and label for showing angles of size ``magnitude`` (in ``model_unit``).

    Radian-family model units (``rad``, ``mrad``, ``urad``) display in rad, mrad, urad or
    nrad; degrees in deg, arcmin or arcsec.
    """
    if model_unit == "deg":
        label, size = _choose(magnitude, _DEG_STEPS)
        return 1.0 / size, label
    per = _RAD_PER.get(model_unit, 1.0)
    label, size = _choose(magnitude * per, _RAD_STEPS)
    return per / size, label


def pretty(label: str) -> str:
    """The label with ``um``/``urad`` written with a micro sign (for figures)."""
    for plain, nice in PRETTY.items():
        if label == plain or label.startswith(plain + "/"):
            return nice + label[len(plain) :]
    if label.startswith("1e") and " " in label:
        power, unit = label[2:].split(" ", 1)
        return f"$10^{{{power}}}$ {unit}"
    return label
