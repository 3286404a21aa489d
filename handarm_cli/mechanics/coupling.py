"""Coupled hand-tool response: a tool network with a hand's DPMI at its handle.

Pure numerics. At each excitation line (angular frequency w) the tool's dynamic stiffness
``D(w) = K + j w C - w^2 M`` gains the hand at the handle dof h: the hand resists the handle's
velocity with the force ``Z_hand(w) v_h`` (Eq. 1 of Rakheja et al. 2002: Z = F / v at the
driving point), i.e. ``D_hh += j w Z_hand(w)``. Solving ``D x = F e_exc`` gives every mass's
r.m.s. displacement phasor, ``v = j w x`` its velocity and ``a = j w v`` its acceleration. This
works for any hand model, lumped or not (the two-stage and beam models included), because only
its DPMI enters. Without a hand (``hand_dpmi=None``) it is the tool alone.

Shapes: line frequencies (L,); tool matrices (n, n) or (..., n, n) for parameter sets; hand DPMI
(L,) or (..., L) for several hands; everything broadcasts to (..., L) and (..., L, n).
All phasors are r.m.s. values; lines at distinct frequencies add in mean square.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

ComplexArray = npt.NDArray[np.complex128]
FloatArray = npt.NDArray[np.float64]


def dynamic_stiffness(
    frequency_hz: npt.ArrayLike,
    mass_matrix: npt.ArrayLike,
    damping_matrix: npt.ArrayLike,
    stiffness_matrix: npt.ArrayLike,
) -> ComplexArray:
    """``D = K + j w C - w^2 M`` (N/m) at each frequency: shape (..., L, n, n)."""
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    m = np.asarray(mass_matrix, dtype=float)[..., None, :, :]
    c = np.asarray(damping_matrix, dtype=float)[..., None, :, :]
    k = np.asarray(stiffness_matrix, dtype=float)[..., None, :, :]
    ww = w[:, None, None]
    return k + 1j * ww * c - ww**2 * m


@dataclass(frozen=True)
class CoupledResponse:
    """Velocity phasors (m/s r.m.s.) of every tool mass at each line, (..., L, n), and inputs."""

    frequency_hz: FloatArray
    velocity: ComplexArray
    handle: int
    hand_dpmi: ComplexArray | None

    @property
    def omega(self) -> FloatArray:
        return 2 * np.pi * self.frequency_hz

    @property
    def handle_velocity(self) -> ComplexArray:
        """Velocity phasor of the handle (m/s), (..., L)."""
        return self.velocity[..., self.handle]

    @property
    def acceleration(self) -> ComplexArray:
        """Acceleration phasors ``a = j w v`` (m/s^2) of every mass, (..., L, n)."""
        return 1j * self.omega[:, None] * self.velocity

    @property
    def handle_acceleration_m_s2(self) -> FloatArray:
        """r.m.s. magnitude of the handle acceleration at each line (m/s^2), (..., L)."""
        return np.abs(self.omega * self.handle_velocity)

    @property
    def absorbed_power_w(self) -> FloatArray | None:
        """Power absorbed by the hand-arm at each line, ``Re(Z_hand) |v_h|^2`` (W), or None.

        With r.m.s. phasors the mean power of the force ``Z v`` on the velocity ``v`` is
        ``Re(Z v v*) = Re(Z) |v|^2``; a passive hand (Re Z >= 0) absorbs, never supplies, power.
        """
        if self.hand_dpmi is None:
            return None
        return np.real(self.hand_dpmi) * np.abs(self.handle_velocity) ** 2


def coupled_response(
    frequency_hz: npt.ArrayLike,
    mass_matrix: npt.ArrayLike,
    damping_matrix: npt.ArrayLike,
    stiffness_matrix: npt.ArrayLike,
    handle: int,
    excitation_at: int,
    force_rms_n: npt.ArrayLike,
    hand_dpmi: npt.ArrayLike | None = None,
) -> CoupledResponse:
    """Steady-state response of a tool, with or without a hand at its handle.

    Parameters
    ----------
    frequency_hz : array_like, shape (L,)
        Excitation line frequencies (Hz), > 0.
    mass_matrix, damping_matrix, stiffness_matrix : array_like, shape (..., n, n)
        The tool's M (kg, positive definite), C (N s/m) and K (N/m).
    handle : int
        Handle dof (the hand's driving point).
    excitation_at : int
        Dof the excitation force acts on.
    force_rms_n : array_like, shape (L,)
        r.m.s. force of each line (N).
    hand_dpmi : array_like, shape (L,) or (..., L), optional
        The hand's DPMI Z = F / v (N s/m) at the line frequencies (Eq. 1); None for the tool
        alone.

    Returns
    -------
    CoupledResponse
        Velocity phasors of every mass.
    """
    f = np.asarray(frequency_hz, dtype=float)
    if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError("frequency_hz must be a 1-D array of finite frequencies > 0 Hz")
    force = np.asarray(force_rms_n, dtype=float)
    if force.shape != f.shape:
        raise ValueError("force_rms_n must have one value per line frequency")
    d = dynamic_stiffness(f, mass_matrix, damping_matrix, stiffness_matrix)
    z = None
    if hand_dpmi is not None:
        z = np.asarray(hand_dpmi, dtype=complex)
        lead = np.broadcast_shapes(d.shape[:-3], z.shape[:-1])
        d = np.broadcast_to(d, (*lead, *d.shape[-3:])).copy()
        d[..., handle, handle] += 1j * 2 * np.pi * f * z
    rhs = np.zeros((*d.shape[:-1], 1), dtype=complex)
    rhs[..., excitation_at, 0] = force
    x = np.linalg.solve(d, rhs)[..., 0]
    v = 1j * 2 * np.pi * f[:, None] * x
    return CoupledResponse(f, v, handle, None if z is None else np.broadcast_to(z, v.shape[:-1]))


def element_dissipation_w(
    frequency_hz: npt.ArrayLike, velocity: npt.ArrayLike, damping_matrix: npt.ArrayLike
) -> FloatArray:
    """Mean power dissipated in a network's dampers, ``Re(v^H C v)`` (W), (..., L).

    For a damping matrix assembled from element terms c (e_a - e_b)(e_a - e_b)^T this is the sum
    of ``c |v_a - v_b|^2`` over the dampers (r.m.s. phasors); used to check the power balance.
    """
    v = np.asarray(velocity, dtype=complex)
    c = np.asarray(damping_matrix, dtype=float)
    cv = np.einsum("...ij,...lj->...li", c, v)
    return np.real(np.einsum("...li,...li->...l", np.conj(v), cv))
