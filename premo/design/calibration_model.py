"""The calibrated model file: the model as written, with the free parameters' boxes
replaced by the contracted intervals, so that ``premo analyze`` and ``premo design`` read
it as any model.

Each contracted interval is written as a ``[lo, hi]`` pair of decimals rounded outward (the
decimal of ``lo`` is below the float ``lo``, that of ``hi`` above ``hi``), so the file's
boxes hold the contracted ones; the component's ``*_tol`` is then 0. A joint value (its
offset) becomes ``value_offset`` +- ``value_tol`` around the interval's midpoint.
"""

from __future__ import annotations

import copy
import math
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from premo.design.calibration import CalibrationProblem
from premo.errors import PremoError
from premo.interval import Interval
from premo.interval.exact import DecimalFloat
from premo.yamlfile import read_yaml

__all__ = ["calibrated_model", "write_calibrated_model"]

_INDEX = {"x": 0, "y": 1, "z": 2}


def _down(x: float) -> str:
    return repr(math.nextafter(x, -math.inf))


def _up(x: float) -> str:
    return repr(math.nextafter(x, math.inf))


def _pair(lo: float, hi: float, unit: str = "") -> list[Any]:
    if not unit:
        return [float(_down(lo)), float(_up(hi))]
    return [f"{_down(lo)} {unit}", f"{_up(hi)} {unit}"]


def _vector_entry(entry: dict[str, Any], key: str, comp: int, pair: list[Any]) -> None:
    """Component ``comp`` of vector field ``key`` set to ``pair``, its tolerance to 0."""
    vec = list(entry[key])
    vec[comp] = pair
    entry[key] = vec
    tol_key = f"{key}_tol"
    if tol_key in entry:
        tol = entry[tol_key]
        tols = list(tol) if isinstance(tol, list) else [tol, tol, tol]
        tols[comp] = 0
        entry[tol_key] = tols


def _joint_value(entry: dict[str, Any], lo: float, hi: float) -> None:
    """``value_offset +- value_tol`` (rad) enclosing ``[lo, hi]`` (rad)."""
    mid = 0.5 * lo + 0.5 * hi
    off = Fraction(repr(mid))
    tol = max(Fraction(hi) - off, off - Fraction(lo))
    entry["value_offset"] = f"{mid!r} rad"
    entry["value_tol"] = f"{_up(float(tol) if tol > 0 else 0.0)} rad"


def calibrated_model(problem: CalibrationProblem, box: Interval) -> dict[str, Any]:
    """The model file's mapping with the free parameters' boxes replaced by ``box``."""
    chain = problem.chain
    source = chain.model.source
    if source == "<dict>":
        raise PremoError("-o: the model was not read from a file, so there is no file to update")
    spec = copy.deepcopy(read_yaml(source, "model file"))
    joints = {j["name"]: j for j in spec["joints"]}
    for i, name in enumerate(problem.names):
        lo, hi = float(box.lo[i]), float(box.hi[i])
        element, _, rest = name.partition(".")
        par = chain.parameters[problem.layout.free[i]]
        exprs = _has_expression(chain, problem.layout.free[i])
        if exprs:
            why = "scaled by the thermal section" if "thermal" in spec else "an expression"
            raise PremoError(f"-o: {name} is {why}; its calibrated box cannot be written back")
        if par.element == "parameters" and "thermal" in spec and element.startswith("dT"):
            _temperature(spec, element, lo, hi)
        elif par.element == "parameters":
            unit = {"length": chain.model.length_unit, "angle": "rad"}.get(par.kind, "")
            spec["parameters"][element] = _pair(lo, hi, unit) if unit else _pair(lo, hi)
        elif element == "tool":
            _vector_entry(spec["tool"], "point", _INDEX[rest[-1]], _pair(lo, hi))
        elif element in joints:
            field, _, comp = rest.partition(".")
            if field == "value":
                _joint_value(joints[element], lo, hi)
            elif field == "pitch":
                joints[element]["pitch"] = _pair(lo, hi, f"{chain.model.length_unit}/rad")
                joints[element].pop("pitch_tol", None)
            else:
                _vector_entry(joints[element], field, _INDEX[comp], _pair(lo, hi))
        else:
            raise PremoError(f"-o: {name} (a fixture play) cannot be written as a tolerance")
    return spec


def _temperature(spec: dict[str, Any], name: str, lo: float, hi: float) -> None:
    """The machine's temperature interval of the thermal section from the calibrated
    deviation ``dT`` in ``[lo, hi]`` K (a link's own temperature is not written back)."""
    from premo.kinematics.thermal import reference_kelvin

    if name != "dT":
        raise PremoError(f"-o: {name} (a link's own temperature) cannot be written back")
    ref = reference_kelvin(spec["thermal"]["reference"])
    low = ref + Fraction(_down(lo))
    high = ref + Fraction(_up(hi))
    spec["thermal"]["temperature"] = [f"{_exact_text(low)} K", f"{_exact_text(high)} K"]


def _exact_text(q: Fraction) -> str:
    """A rational with a finite decimal expansion (sums of decimals) as that decimal."""
    from decimal import Decimal, localcontext

    with localcontext() as ctx:
        ctx.prec = 100
        return format(Decimal(q.numerator) / Decimal(q.denominator), "f")


def _has_expression(chain: Any, column: int) -> bool:
    """Whether the chain column belongs to a field written as an expression."""
    name = chain.names[column]
    element, _, rest = name.partition(".")
    for j in chain.model.joints:
        if j.name == element:
            field, _, comp = rest.partition(".")
            box = getattr(j, field, None)
            if box is None or not getattr(box, "exprs", ()):
                return False
            k = _INDEX.get(comp, 0)
            return box.exprs[k] is not None
    if element == "tool" and chain.model.tool.point.exprs:
        return chain.model.tool.point.exprs[_INDEX[rest[-1]]] is not None
    return False


class _Dumper(yaml.SafeDumper):
    """Writes the numbers read from the model file as the decimals written there."""


_Dumper.add_representer(
    DecimalFloat, lambda d, x: d.represent_scalar("tag:yaml.org,2002:float", x.text)
)


def write_calibrated_model(
    problem: CalibrationProblem, box: Interval, path: str, data_source: str
) -> None:
    """Write the calibrated model file to ``path`` (see the module docstring)."""
    if not np.all(np.isfinite(box.lo)):
        raise PremoError("-o: the calibrated box is empty (inconsistent data): nothing written")
    spec = calibrated_model(problem, box)
    spec["name"] = f"{spec['name']} (calibrated)"
    head = (
        f"# calibrated by premo calibrate from {data_source}: the free parameters' boxes are\n"
        "# the intervals consistent with every measurement (rounded outward)\n"
    )
    text = head + yaml.dump(
        spec, Dumper=_Dumper, sort_keys=False, default_flow_style=None, width=100
    )
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise PremoError(f"-o: cannot write {path} ({exc.strerror})") from None
