"""The data of a netlist (see :mod:`premo.actuator.netlist`), SI units."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "Beam",
    "FixedTemperature",
    "Heat",
    "JouleCurrent",
    "LaserSpot",
    "Material",
    "Netlist",
    "Parameter",
    "Source",
]


@dataclass(frozen=True)
class Material:
    """An isotropic material, SI units.

    Parameters
    ----------
    E : float
        Young's modulus, Pa.
    nu : float
        Poisson's ratio.
    density : float
        kg/m^3.
    alpha : float
        Coefficient of thermal expansion, 1/K.
    k : float
        Thermal conductivity, W/m/K.
    resistivity : float or None
        Electrical resistivity, ohm m (needed only for a Joule current).
    """

    E: float
    nu: float
    density: float
    alpha: float
    k: float
    resistivity: float | None = None


@dataclass(frozen=True)
class Beam:
    """A straight prismatic beam between two nodes.

    Parameters
    ----------
    start, end : str
        Node names.
    width : float
        In-plane width, m (the bending depth).
    thickness : float
        Out-of-plane thickness, m.
    elements : int
        Number of frame elements along the beam.
    temperature_rise : float or None
        Uniform rise above the substrate, K; None takes it from the heat model.
    name : str
        An optional label (results report mean rises per name).
    """

    start: str
    end: str
    width: float
    thickness: float
    elements: int
    temperature_rise: float | None
    name: str = ""


@dataclass(frozen=True)
class LaserSpot:
    """A Gaussian laser spot: ``I(r) = 2 P / (pi w^2) exp(-2 r^2 / w^2)``.

    The light a beam intercepts is absorbed as in the mobility model: the share
    ``(1 - reflectivity) (1 - exp(-absorption * thickness))`` heats it.

    Parameters
    ----------
    at : tuple of float
        Spot centre (x, y), m.
    power : float
        Incident power P, W.
    radius : float
        1/e^2 radius w, m.
    reflectivity : float
        Reflected share of the light.
    absorption : float
        Absorption coefficient, 1/m.
    """

    at: tuple[float, float]
    power: float
    radius: float
    reflectivity: float = 0.3
    absorption: float = 1e5


@dataclass(frozen=True)
class JouleCurrent:
    """A current driven between two anchors through the beams (electro-thermal heating).

    Parameters
    ----------
    current : float
        Total current, A.
    between : tuple of str
        The two anchors it enters and leaves by.
    """

    current: float
    between: tuple[str, str]


@dataclass(frozen=True)
class FixedTemperature:
    """A node held at a temperature rise, K."""

    node: str
    rise: float


Source = LaserSpot | JouleCurrent | FixedTemperature


@dataclass(frozen=True)
class Heat:
    """The heat input and the loss to the substrate of a netlist.

    Parameters
    ----------
    gap : float
        Air gap between the structure and the substrate, m.
    air_conductivity : float
        W/m/K.
    sources : tuple of Source
        Laser spots, currents and fixed temperatures; anchors are at the substrate
        temperature (rise 0) unless a fixed temperature says otherwise.
    """

    gap: float
    air_conductivity: float = 0.026
    sources: tuple[Source, ...] = ()


@dataclass(frozen=True)
class Parameter:
    """A named parameter of a netlist.

    Parameters
    ----------
    value : float
        Its value as expressions see it: lengths in the file's length unit, forces in its
        force unit, angles in rad, everything else in SI.
    unit : str
        The unit it was written in ("" for a bare number).
    scale : float
        ``value`` of one written unit (sweeps read bare numbers in the written unit).
    kind : str
        Its dimension, a key of :data:`premo.actuator.units.DIMENSIONS`.
    """

    value: float
    unit: str = ""
    scale: float = 1.0
    kind: str = "number"


@dataclass(frozen=True)
class Netlist:
    """A beam network, SI units; see :func:`load_netlist`.

    ``heat``, ``parameters``, ``units`` and ``document`` default to empty: a netlist built
    in Python needs only the structure.
    """

    name: str
    source: str
    material: Material
    nodes: dict[str, tuple[float, float]]
    anchors: tuple[str, ...]
    beams: tuple[Beam, ...]
    loads: tuple[tuple[str, tuple[float, float]], ...] = ()
    springs: tuple[tuple[str, tuple[float, float]], ...] = ()
    heat: Heat | None = None
    parameters: Mapping[str, Parameter] = field(default_factory=dict)
    units: Mapping[str, str] = field(
        default_factory=lambda: {"length": "m", "force": "N", "angle": "rad"}
    )
    #: the file's parsed document, kept so that parameters can be changed (sweeps)
    document: Mapping[str, Any] | None = field(default=None, compare=False, repr=False)
    #: rebuilds the netlist from ``document`` with some parameters changed (set by the
    #: reader, which this module does not import)
    rebuild: Callable[[Mapping[str, float | str]], Netlist] | None = field(
        default=None, compare=False, repr=False
    )

    def with_parameters(self, values: Mapping[str, float | str]) -> Netlist:
        """The same netlist with some parameters changed and every expression re-evaluated.

        Parameters
        ----------
        values : mapping
            Parameter name to a bare number (in the unit the parameter was written in) or
            a quantity string.

        Raises
        ------
        premo.errors.ModelError
            An unknown parameter, a value of the wrong dimension, or a netlist that the new
            values make invalid (a zero width, ...).
        """
        if self.rebuild is None:
            from premo.errors import ModelError

            raise ModelError(self.source, "parameters", "a netlist read from a file or mapping")
        return self.rebuild(values)

    def with_rises(self, rises: Mapping[int, float] | float) -> Netlist:
        """The same netlist with beam temperature rises replaced (K): one value for every
        beam, or beam index to rise."""
        if isinstance(rises, Mapping):
            beams = tuple(
                dataclasses.replace(b, temperature_rise=float(rises[i])) if i in rises else b
                for i, b in enumerate(self.beams)
            )
        else:
            beams = tuple(dataclasses.replace(b, temperature_rise=float(rises)) for b in self.beams)
        return dataclasses.replace(self, beams=beams)
