"""The one parser of ``--config`` values, shared by every command that takes them.

A value is read like a configuration in a model file: a number in the model's unit for the
joint, or a quantity string (``-10``, ``pi/4``, ``"90 deg"``, ``"2 mm"``), exactly, so the
bounds enclose the configuration the user typed and the reports echo it as typed
(``7.3``, not ``7.300000000000001``).
"""

from __future__ import annotations

from typing import Any

from premo.errors import ModelError, PremoError

__all__ = ["parse_configs"]


def _split(text: str, model: Any, option: str) -> list[str]:
    # "" is the one configuration of a model without joints
    parts = [p.strip() for p in text.split(",")] if text.strip() else []
    if len(parts) != model.n_joints and model.n_joints == 0:
        raise PremoError(
            f"{option} {text!r}: model {model.name!r} has no joints; its one configuration "
            f"is {option} '' (or leave {option} out)"
        )
    if len(parts) != model.n_joints:
        raise PremoError(
            f"{option} {text!r}: model {model.name!r} needs {model.n_joints} comma-separated "
            f"joint values ({', '.join(model.joint_names)}), got {len(parts)}"
        )
    for k, (part, joint) in enumerate(zip(parts, model.joints, strict=True)):
        if not part:
            raise PremoError(
                f"{option} {text!r}: position {k + 1} (joint {joint.name!r}) is empty; "
                f"expected a value"
            )
    return parts


def parse_configs(chain: Any, texts: list[str] | None, option: str = "--config") -> Any:
    """``--config`` strings to :class:`premo.kinematics.model.Configurations` (``None``
    when none is given); each error names the option, the text and the joint."""
    if not texts:
        return None
    model = chain.model
    rows = [_split(text, model, option) for text in texts]
    for text, row in zip(texts, rows, strict=True):
        try:
            chain.configurations([row] if row else [[]], option=option)
        except ModelError as exc:
            k = int(exc.field.rsplit("[", 1)[-1].rstrip("]")) if row else 0
            raise PremoError(
                f"{option} {text!r}: joint {model.joint_names[k]!r}: {exc.expected}"
            ) from None
    if model.n_joints == 0:
        return chain.configurations([[] for _ in rows], option=option)
    return chain.configurations(rows, option=option)
