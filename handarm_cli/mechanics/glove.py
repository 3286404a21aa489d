"""A glove between the handle and the hand: transmissibility and the impedance the handle sees.

Pure numerics. The glove's palm material is a Kelvin element, ``Z_g = c_g + k_g / (j w)``
(N s/m), between the handle and the hand's driving point, optionally with a glove mass m_g
(kg) moving with the palm. With the handle's velocity v_h prescribed, the palm node obeys
``j w m_g v_p = Z_g (v_h - v_p) - Z_hand v_p``, so

    v_p / v_h = Z_g / (Z_g + Z_hand + j w m_g)        (transmissibility TR = |v_p / v_h|)
    F / v_h   = Z_g (Z_hand + j w m_g) / (Z_g + Z_hand + j w m_g)   (what the handle sees)

with Z_hand the hand's DPMI (Eq. 1 of Rakheja et al. 2002). Accelerations share the ratio of
velocities, so TR = |a_palm / a_handle|.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

ComplexArray = npt.NDArray[np.complex128]
FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class GloveAxis:
    """The glove along one axis: palm material stiffness (N/m), damping (N s/m), mass (kg)."""

    axis: str
    stiffness: float
    damping: float
    mass: float = 0.0


@dataclass(frozen=True)
class Glove:
    """A glove file: id, name, axes (ordered xh, yh, zh) and provenance."""

    id: str
    name: str
    axes: tuple[GloveAxis, ...]
    notes: tuple[str, ...] = ()
    file: str = ""

    def axis(self, axis: str) -> GloveAxis:
        """The glove along ``axis``; a clear ``KeyError`` names the axes it has."""
        for a in self.axes:
            if a.axis == axis:
                return a
        raise KeyError(
            f"glove {self.id!r} has no axis {axis!r} (it has: "
            f"{', '.join(a.axis for a in self.axes)})"
        )

    @property
    def axis_names(self) -> tuple[str, ...]:
        return tuple(a.axis for a in self.axes)


def glove_impedance(frequency_hz: npt.ArrayLike, stiffness: float, damping: float) -> ComplexArray:
    """``Z_g = c_g + k_g / (j w)`` (N s/m) of the palm material at ``frequency_hz`` (Hz)."""
    w = 2 * np.pi * np.asarray(frequency_hz, dtype=float)
    return np.asarray(damping + stiffness / (1j * w), dtype=np.complex128)


def transmissibility(
    frequency_hz: npt.ArrayLike, hand_dpmi: npt.ArrayLike, glove: GloveAxis
) -> FloatArray:
    """TR = |Z_g / (Z_g + Z_hand + j w m_g)| (dimensionless), shape of ``hand_dpmi``.

    Parameters
    ----------
    frequency_hz : array_like, shape (F,)
        Frequencies (Hz), > 0.
    hand_dpmi : array_like, shape (..., F)
        The bare hand's DPMI (N s/m) at ``frequency_hz``.
    glove : GloveAxis
        The glove along the same axis.
    """
    f = np.asarray(frequency_hz, dtype=float)
    zg = glove_impedance(f, glove.stiffness, glove.damping)
    z = np.asarray(hand_dpmi, dtype=complex)
    return np.abs(zg / (zg + z + 2j * np.pi * f * glove.mass))


def gloved_hand_dpmi(
    frequency_hz: npt.ArrayLike, hand_dpmi: npt.ArrayLike, glove: GloveAxis
) -> ComplexArray:
    """The impedance (N s/m) the handle sees: glove in series with the hand and glove mass."""
    f = np.asarray(frequency_hz, dtype=float)
    zg = glove_impedance(f, glove.stiffness, glove.damping)
    zp = np.asarray(hand_dpmi, dtype=complex) + 2j * np.pi * f * glove.mass
    return zg * zp / (zg + zp)


def gloved_power_split(
    frequency_hz: npt.ArrayLike,
    hand_dpmi: npt.ArrayLike,
    glove: GloveAxis,
    handle_velocity_m_s: npt.ArrayLike,
) -> tuple[FloatArray, FloatArray]:
    """Power (W) dissipated in the hand-arm and in the glove, with the handle moving at
    ``handle_velocity_m_s`` (r.m.s. magnitude per frequency).

    The palm moves at ``v_p = v_h Z_g / (Z_g + Z_hand + j w m_g)``; the hand-arm absorbs
    ``Re(Z_hand) |v_p|^2`` and the palm material ``Re(Z_g) |v_h - v_p|^2 = c_g |v_h - v_p|^2``;
    the glove mass stores energy but dissipates none. The two add up to what enters at the
    handle, ``Re(Z_seen) |v_h|^2`` with Z_seen of :func:`gloved_hand_dpmi`.

    Returns
    -------
    hand_w, glove_w : ndarray, shape of ``hand_dpmi``
    """
    f = np.asarray(frequency_hz, dtype=float)
    zg = glove_impedance(f, glove.stiffness, glove.damping)
    z = np.asarray(hand_dpmi, dtype=complex)
    ratio = zg / (zg + z + 2j * np.pi * f * glove.mass)  # v_p / v_h
    v2 = np.abs(np.asarray(handle_velocity_m_s, dtype=float)) ** 2
    return z.real * np.abs(ratio) ** 2 * v2, zg.real * np.abs(1 - ratio) ** 2 * v2
