"""Lumped RC thermal network under a pulsed laser (thesis eqs. 7.5-7.12).

Each control volume ``i`` carries a temperature rise ``theta_i = T_i - T_inf`` above the
substrate. Eqs. (7.10)-(7.11) for all volumes together read

    C dtheta/dt = -G theta + p u(t),

with ``C`` the diagonal of heat capacities (J/K), ``G`` the symmetric conductance matrix
(W/K: neighbour conduction off the diagonal, substrate conduction added on it), ``p`` the
laser power absorbed by each volume when the laser is on (W), and ``u(t)`` in {0, 1} the pulse
train. The system is linear with a piecewise-constant input, so every laser phase is solved
exactly. With ``S = C^-1/2 G C^-1/2 = Q diag(lam) Q^T`` (symmetric, positive definite when
every volume has a path to the substrate) the modal coordinates ``z = Q^T C^1/2 theta``
decouple:

    z(t) = z_eq + exp(-lam t) (z(0) - z_eq),      z_eq = u Q^T C^-1/2 p / lam.

The periodic steady state is the fixed point of the one-period affine map
``theta -> Phi theta + c`` (``(I - Phi) theta_0 = c``), solved directly; in modal coordinates
``Phi`` is diagonal, which is what makes frequency sweeps cheap.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ThermalNetwork:
    """A linear RC network with one laser input.

    Parameters
    ----------
    capacities : ndarray, shape (n,)
        Heat capacity ``rho c V`` of each control volume, J/K (eq. 7.9), > 0.
    conductances : ndarray, shape (n, n)
        Symmetric conductance matrix ``G`` in W/K: ``G[i, j] = -1/R_ij`` between neighbours,
        ``G[i, i] = 1/R_i + sum_j 1/R_ij`` (eqs. 7.9, 7.11). Must be positive definite.
    powers : ndarray, shape (n,)
        Absorbed laser power ``q_L = Q_L V`` of each volume with the laser on, W.
    names : tuple of str, optional
        A name per volume.
    """

    capacities: FloatArray
    conductances: FloatArray
    powers: FloatArray
    names: tuple[str, ...] = ()
    _lam: FloatArray = field(init=False, repr=False)
    _modes: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        c = np.asarray(self.capacities, dtype=float)
        g = np.asarray(self.conductances, dtype=float)
        p = np.asarray(self.powers, dtype=float)
        n = c.shape[0]
        if c.ndim != 1 or g.shape != (n, n) or p.shape != (n,):
            raise ValueError("capacities (n,), conductances (n, n) and powers (n,) required")
        if np.any(c <= 0):
            raise ValueError("heat capacities must be positive")
        if not np.allclose(g, g.T, rtol=1e-12, atol=0.0):
            raise ValueError("the conductance matrix must be symmetric")
        s = g / np.sqrt(np.outer(c, c))
        lam, q = np.linalg.eigh(s)
        if lam[0] <= 0:
            raise ValueError(
                "the conductance matrix must be positive definite: every control "
                "volume needs a path to the substrate"
            )
        object.__setattr__(self, "capacities", c)
        object.__setattr__(self, "conductances", g)
        object.__setattr__(self, "powers", p)
        object.__setattr__(self, "_lam", lam)
        object.__setattr__(self, "_modes", q)
        if not self.names:
            object.__setattr__(self, "names", tuple(f"node{i}" for i in range(n)))

    @property
    def size(self) -> int:
        """Number of control volumes ``n``."""
        return int(self.capacities.shape[0])

    @property
    def rates(self) -> FloatArray:
        """Modal decay rates ``lam``, shape (n,), 1/s, ascending (``1/lam`` are time constants)."""
        return self._lam.copy()

    @property
    def modes(self) -> FloatArray:
        """Eigenvectors ``Q`` of ``C^-1/2 G C^-1/2``, shape (n, n), columns by :attr:`rates`."""
        return self._modes.copy()

    @property
    def time_constants(self) -> FloatArray:
        """Modal time constants, shape (n,), s, descending."""
        return 1.0 / self._lam

    def steady_state(self, u: float = 1.0) -> FloatArray:
        """Steady temperature rise ``G^-1 p u`` under a constant input, shape (n,), K."""
        return np.asarray(np.linalg.solve(self.conductances, self.powers * u), dtype=float)

    # modal coordinates ---------------------------------------------------------------
    def modal_from_rise(self, thetas: ArrayLike) -> FloatArray:
        """Modal coordinates ``Q^T C^1/2 theta``; ``thetas`` shape (..., n)."""
        return (np.asarray(thetas, dtype=float) * np.sqrt(self.capacities)) @ self._modes

    def rise_from_modal(self, zs: ArrayLike) -> FloatArray:
        """Temperature rises from modal coordinates; ``zs`` shape (..., n)."""
        return (np.asarray(zs, dtype=float) @ self._modes.T) / np.sqrt(self.capacities)

    def modal_equilibrium(self, u: float = 1.0) -> FloatArray:
        """Modal coordinates of the steady state under input ``u``, shape (n,)."""
        return u * (self._modes.T @ (self.powers / np.sqrt(self.capacities))) / self._lam

    def node_phase(self, theta0: ArrayLike, u: float, node: int) -> tuple[float, FloatArray]:
        """One node's exact response within a phase as a sum of exponentials.

        Returns ``(base, amplitudes)`` such that the node's rise at time ``t`` into the phase
        is ``base + sum_k amplitudes[k] exp(-rates[k] t)`` (K); ``amplitudes`` shape (n,).
        """
        row = self._modes[node] / np.sqrt(self.capacities[node])
        zeq = self.modal_equilibrium(u)
        return float(row @ zeq), row * (self.modal_from_rise(theta0) - zeq)

    # exact phase solution --------------------------------------------------------------
    def propagate(self, theta0: ArrayLike, times: ArrayLike, u: float) -> FloatArray:
        """Exact temperature rise after ``times`` under constant input ``u``.

        Parameters
        ----------
        theta0 : array_like, shape (n,)
            Rise at the start of the phase, K.
        times : array_like, shape (m,) or scalar
            Elapsed times within the phase, s, >= 0.
        u : float
            Laser input during the phase (1 on, 0 off).

        Returns
        -------
        ndarray, shape (m, n) (or (n,) for a scalar time)
        """
        t = np.asarray(times, dtype=float)
        z0 = self.modal_from_rise(theta0)
        zeq = self.modal_equilibrium(u)
        decay = np.exp(-np.multiply.outer(t, self._lam))
        return self.rise_from_modal(zeq + decay * (z0 - zeq))

    def propagate_rate(self, theta0: ArrayLike, times: ArrayLike, u: float) -> FloatArray:
        """Time derivative (K/s) of :meth:`propagate`, same shapes."""
        t = np.asarray(times, dtype=float)
        z0 = self.modal_from_rise(theta0)
        zeq = self.modal_equilibrium(u)
        decay = np.exp(-np.multiply.outer(t, self._lam))
        return self.rise_from_modal(-self._lam * decay * (z0 - zeq))

    def phase_integral(self, theta0: ArrayLike, duration: float, u: float) -> FloatArray:
        """Exact integral of the rise over a phase, ``int_0^duration theta dt``, (n,), K s."""
        z0 = self.modal_from_rise(theta0)
        zeq = self.modal_equilibrium(u)
        weight = -np.expm1(-self._lam * duration) / self._lam
        return self.rise_from_modal(zeq * duration + weight * (z0 - zeq))

    # one-period map and periodic steady state --------------------------------------------
    def one_period_map(self, period: float, duty: float) -> tuple[FloatArray, FloatArray]:
        """The affine map ``theta(t0 + period) = Phi theta(t0) + c`` over one pulse period.

        ``t0`` is the instant the laser switches on; it stays on for ``duty * period``. Built
        with :func:`scipy.linalg.expm` of ``A = -C^-1 G`` (independent of the modal route).

        Returns
        -------
        Phi : ndarray, shape (n, n)
        c : ndarray, shape (n,), K
        """
        t_on, t_off = _phase_durations(period, duty)
        a = -self.conductances / self.capacities[:, None]
        phi_on = scipy.linalg.expm(a * t_on)
        phi_off = scipy.linalg.expm(a * t_off)
        eq_on = self.steady_state(1.0)
        eye = np.eye(self.size)
        return phi_off @ phi_on, phi_off @ (eye - phi_on) @ eq_on

    def periodic_start(self, period: float, duty: float) -> FloatArray:
        """Rise at laser switch-on in periodic steady state: solve ``(I - Phi) theta_0 = c``."""
        phi, c = self.one_period_map(period, duty)
        return np.asarray(np.linalg.solve(np.eye(self.size) - phi, c), dtype=float)

    def periodic_starts(self, periods: ArrayLike, duties: ArrayLike) -> FloatArray:
        """Vectorised :meth:`periodic_start` through the diagonal modal map.

        Parameters
        ----------
        periods, duties : array_like, broadcastable to shape (m,)

        Returns
        -------
        ndarray, shape (m, n): rise at switch-on, K.
        """
        per, dut = np.broadcast_arrays(
            np.atleast_1d(np.asarray(periods, dtype=float)),
            np.atleast_1d(np.asarray(duties, dtype=float)),
        )
        t_on, t_off = _phase_durations(per, dut)
        a_on = np.multiply.outer(t_on, self._lam)
        a_off = np.multiply.outer(t_off, self._lam)
        zeq = self.modal_equilibrium(1.0)
        # fixed point of z -> e_off (e_on z + (1 - e_on) z_eq): diagonal, solved per mode;
        # 1 - e_on and 1 - e_off e_on through expm1, or a period far below the time
        # constants (a GHz drive) cancels to 0 / 0
        z0 = np.exp(-a_off) * np.expm1(-a_on) * zeq / np.expm1(-(a_on + a_off))
        return self.rise_from_modal(z0)


def _phase_durations(period: ArrayLike, duty: ArrayLike) -> tuple[FloatArray, FloatArray]:
    per = np.asarray(period, dtype=float)
    dut = np.asarray(duty, dtype=float)
    if np.any(per <= 0) or np.any((dut <= 0) | (dut >= 1)):
        raise ValueError("the period must be positive and the duty cycle inside (0, 1)")
    return per * dut, per * (1.0 - dut)


def single_node(time_constant: float, steady_rise: float) -> ThermalNetwork:
    """A one-volume network with time constant ``tau`` (s) and steady rise (K) (eq. 7.12)."""
    if time_constant <= 0:
        raise ValueError("the time constant must be positive")
    return ThermalNetwork(
        capacities=np.array([1.0]),
        conductances=np.array([[1.0 / time_constant]]),
        powers=np.array([steady_rise / time_constant]),
        names=("node",),
    )


def lin_chiao_shape_factor(thickness: float, width: float, air_gap: float) -> float:
    """Shape factor ``S = H/W (2 dz/H + 1) + 1`` of conduction to the substrate (eq. 7.7)."""
    return thickness / width * (2.0 * air_gap / thickness + 1.0) + 1.0
