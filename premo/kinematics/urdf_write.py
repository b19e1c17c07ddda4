"""URDF out: a model's chain, nominal or at one perturbed parameter vector, as a URDF robot.

Each element of the chain (joint or fixture) is ``Tr(a) G Tr(-a)`` for an anchor point
``a`` (a revolute joint's axis point, a fixture's centre, the previous anchor for a
prismatic joint) and a motion ``G`` about the origin, so the product of exponentials is

    Tr(a_1) G_1 Tr(a_2 - a_1) G_2 ... G_m Tr(-a_m) M

and every joint frame of the URDF keeps the base frame's orientation at the zero
configuration: a joint's origin is ``Tr(a_i - a_{i-1})`` times the static part of its
motion (the joint-value deviation and offset: a rotation about the axis, or a shift along
it), its axis the unit axis in the base frame. Fixtures become fixed joints, the tool a
fixed joint to the link ``tool``. Lengths are written in metres. Helical joints have no
URDF counterpart and are refused, as are prismatic joints without limits (URDF needs them)
and models in dimensionless length units.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from premo.errors import PremoError
from premo.interval.ctx import fp
from premo.kinematics.chain import Chain

__all__ = ["PERTURBATIONS", "perturbed_parameters", "urdf_text"]

Float = npt.NDArray[np.float64]

#: how ``premo model to-urdf --perturbed`` picks a parameter vector
PERTURBATIONS = ("sample", "corner")

_TO_METRE = {"m": 1.0, "mm": 1e3, "um": 1e6, "nm": 1e9}


def _rotation(axis: Float, angle: float) -> Float:
    from scipy.spatial.transform import Rotation

    return np.asarray(Rotation.from_rotvec(axis * angle).as_matrix())


def _homogeneous(rot: Float, t: Float) -> Float:
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rot, t
    return out


class _Fields:
    """The model fields of a chain at a parameter vector (expressions evaluated)."""

    def __init__(self, chain: Chain, P: Float) -> None:
        self.index = {name: i for i, name in enumerate(chain.names)}
        self.P = P
        self.env = {p.name: float(P[self.index[p.name]]) for p in chain.model.parameters}

    def vector(self, element: str, field: str, box: Any) -> Float:
        exprs = box.exprs or (None, None, None)
        out = []
        for c, e in zip("xyz", exprs, strict=True):
            v = float(self.P[self.index[f"{element}.{field}.{c}"]])
            out.append(v if e is None else float(e.evaluate(fp, self.env)) + v)
        return np.array(out)

    def scalar(self, name: str) -> float:
        return float(self.P[self.index[name]])


def _elements(chain: Chain, f: _Fields) -> list[tuple[str, str, Float, Float, Any]]:
    """Per element, base to tool: ``(kind, name, anchor, static 4x4, joint)``."""
    model = chain.model
    at: dict[str, list[Any]] = {}
    for fx in model.fixtures:
        at.setdefault(fx.at, []).append(fx)
    out: list[tuple[str, str, Float, Float, Any]] = []
    anchor = np.zeros(3)

    def fixtures(where: str) -> None:
        nonlocal anchor
        for fx in at.get(where, []):
            phi = f.scalar(f"{fx.name}.theta")
            d = np.array([f.scalar(f"{fx.name}.d.x"), f.scalar(f"{fx.name}.d.y"), 0.0])
            anchor = np.asarray(fx.center_box.nominal, dtype=float)
            out.append(
                ("fixture", fx.name, anchor, _homogeneous(_rotation(np.eye(3)[2], phi), d), None)
            )

    fixtures("base")
    for j in model.joints:
        if j.type == "helical":
            raise PremoError(f"joint {j.name!r}: URDF has no helical joints (this one is helical)")
        w = f.vector(j.name, "axis", j.axis)
        w = w / np.linalg.norm(w)
        e = f.scalar(f"{j.name}.value")
        if j.type == "revolute":
            anchor = f.vector(j.name, "point", j.point)
            static = _homogeneous(_rotation(w, e), np.zeros(3))
        else:
            static = _homogeneous(np.eye(3), w * e)
        out.append(("joint", j.name, anchor, static, (j, w)))
        fixtures(f"after:{j.name}")
    fixtures("tool")
    return out


def _limit(j: Any, scale: float) -> Any:
    import yourdfpy

    if j.limits is None:
        if j.type == "prismatic":
            raise PremoError(
                f"joint {j.name!r}: limits: a [lower, upper] range (URDF needs one for a "
                "prismatic joint)"
            )
        return None
    lo, hi = j.limits
    if j.type == "prismatic":
        lo, hi = lo / scale, hi / scale
    return yourdfpy.Limit(effort=0.0, velocity=0.0, lower=float(lo), upper=float(hi))


def urdf_text(chain: Chain, parameters: Float | None = None, name: str | None = None) -> str:
    """The URDF (XML text) of ``chain`` at ``parameters`` (internal units; the nominal
    vector by default). Links: ``base``, ``<joint>_link`` per joint, ``<fixture>_link``
    per fixture and ``tool``.

    Raises
    ------
    premo.errors.PremoError
        For a helical joint, a prismatic joint without limits, or a model in ``unit``s.
    """
    import yourdfpy

    model = chain.model
    if model.length_unit not in _TO_METRE:
        raise PremoError(
            f"{model.source}: units.length: a unit of length (URDF is in metres; got "
            f"{model.length_unit!r})"
        )
    scale = _TO_METRE[model.length_unit]
    P = chain.nominal_parameters if parameters is None else np.asarray(parameters, dtype=float)
    f = _Fields(chain, P)
    links = [yourdfpy.Link(name="base")]
    joints = []
    parent, previous = "base", np.zeros(3)
    for kind, ename, anchor, static, extra in _elements(chain, f):
        origin = _homogeneous(np.eye(3), (anchor - previous) / scale) @ _scaled(static, scale)
        child = f"{ename}_link"
        links.append(yourdfpy.Link(name=child))
        joints.append(_joint(kind, ename, origin, extra, parent, scale))
        parent, previous = child, anchor
    tool = _homogeneous(
        np.asarray(model.tool.rotation, dtype=float), f.vector("tool", "point", model.tool.point)
    )
    tool[:3, 3] -= previous
    links.append(yourdfpy.Link(name="tool"))
    joints.append(
        yourdfpy.Joint(
            name="tool_joint",
            type="fixed",
            parent=parent,
            child="tool",
            origin=_scaled(tool, scale),
        )
    )
    robot = yourdfpy.Robot(name=name or model.name, links=links, joints=joints)
    urdf = yourdfpy.URDF(robot=robot, build_scene_graph=False, load_meshes=False)
    from lxml import etree

    text = etree.tostring(
        urdf.write_xml(), xml_declaration=True, pretty_print=True, encoding="utf-8"
    )
    return bytes(text).decode("utf-8")


def _joint(kind: str, name: str, origin: Float, extra: Any, parent: str, scale: float) -> Any:
    """The yourdfpy joint of one element: fixed for a fixture; for a joint its unit axis,
    its limits and its URDF type (a revolute joint without limits is continuous)."""
    import yourdfpy

    joint = yourdfpy.Joint(name=name, parent=parent, child=f"{name}_link", origin=origin)
    if kind == "fixture":
        joint.type = "fixed"
        return joint
    spec, w = extra
    joint.axis = w
    joint.limit = _limit(spec, scale)
    if spec.type == "prismatic":
        joint.type = "prismatic"
    else:
        joint.type = "continuous" if joint.limit is None else "revolute"
    return joint


def _scaled(g: Float, scale: float) -> Float:
    out = g.copy()
    out[:3, 3] = g[:3, 3] / scale
    return out


def perturbed_parameters(
    chain: Chain, how: str, seed: int = 0, config: Float | None = None
) -> Float:
    """One parameter vector of the box, internal units.

    ``sample``: every toleranced parameter uniform in its interval (``seed``). ``corner``:
    the vertex of the box that moves the tool point farthest to first order at ``config``
    (model units, shape (n_joints,); by default the model's first configuration, or the zero
    configuration when it lists none): each toleranced
    parameter at one end, the signs maximising the length of the summed first-order
    displacements (a local search from several directions, the best vertex taken on the
    real kinematics; the parameters untoleranced stay at their nominal values).
    """
    if how not in PERTURBATIONS:
        raise PremoError(f"--perturbed: one of {', '.join(PERTURBATIONS)} (got {how!r})")
    P = chain.nominal_parameters
    free = np.flatnonzero(chain.toleranced)
    if how == "sample":
        rng = np.random.default_rng(seed)
        P[free] = rng.uniform(chain.lo[free], chain.hi[free])
        return P
    if config is not None:
        config = np.asarray(config, dtype=float).reshape(1, -1)
    elif len(chain.model.configs):
        config = chain.model.configs[:1]
    if not len(free):
        return P
    ends = np.tile(P, (2 * len(free), 1))
    ends[2 * np.arange(len(free)), free] = chain.hi[free]
    ends[2 * np.arange(len(free)) + 1, free] = chain.lo[free]
    tips = chain.forward(config, ends)[0, :, :3, 3]
    steps = tips[0::2] - tips[1::2]  # (m, 3): each parameter from its low to its high end
    vertices = np.array([_farthest_signs(steps, u) for u in _starts(steps)])
    candidates = np.tile(P, (len(vertices), 1))
    candidates[:, free] = np.where(vertices, chain.hi[free], chain.lo[free])
    # the linearised optima compared on the real kinematics
    moved = chain.forward(config, candidates)[0, :, :3, 3] - chain.forward(config)[0, :3, 3]
    return np.asarray(candidates[int(np.argmax(np.linalg.norm(moved, axis=-1)))])


def _starts(steps: Float) -> list[Float]:
    """Directions to start the sign search from: the singular vectors and the axes, both
    ways."""
    u = np.linalg.svd(steps.T)[0]
    return [d * sign for d in (*u.T, *np.eye(3)) for sign in (1.0, -1.0)]


def _farthest_signs(steps: Float, u: Float) -> npt.NDArray[np.bool_]:
    """A local maximum over the vertices of ``|sum_j s_j steps_j|`` (first order): signs
    along ``u``, then ``u`` along the sum, until the signs settle (the sum never shrinks)."""
    signs = steps @ u >= 0
    for _ in range(50):
        total = np.where(signs[:, None], steps, -steps).sum(axis=0)
        norm = np.linalg.norm(total)
        if norm == 0:
            break
        new = steps @ (total / norm) >= 0
        if np.array_equal(new, signs):
            break
        signs = new
    return np.asarray(signs)
