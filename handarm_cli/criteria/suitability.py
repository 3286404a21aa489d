"""The paper's three suitability criteria for a hand-arm model (Rakheja et al. 2002, Section 3).

A model is suitable for a mechanical simulator or a coupled hand-tool analysis when it

1. describes the to-the-hand biodynamic response, DPMI magnitude *and* phase, within a reference
   band (the paper uses the ISO 10068 "range of idealized values"; Section 3.1);
2. does not deflect excessively under a steady feed force, and does not call for masses too
   small to build (Section 3.2: 1.2-4.8 g masses are considered infeasible);
3. has natural frequencies within the frequency range of the study it was identified from and
   reasonable damping ratios (Section 3.2; the paper's qualitative form of the criterion).

Every function here is pure: numbers in, immutable score objects out; the caller computes the
DPMI, static deflection and modes, and decides what to print.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from handarm_cli.criteria.bands import EnvelopeAxis
from handarm_cli.defaults import default
from handarm_cli.formatting import criteria_json_number as _json
from handarm_cli.formatting import human, human_pair, hz_range
from handarm_cli.mechanics.impedance import phase_deg

# A point lying exactly on a bound must count as inside. The bounds reach us through
# interpolation (10**interp(log10 ...) for the modulus), and a band built from models' own
# curves (reference.build_model_band) places a model exactly on its edge; both round-trips
# carry relative errors of order 1e-16..1e-15. Without a tolerance a curve sitting on a bound
# would flicker in and out of the band on round-off alone. 1e-9 is six decades above round-off
# and far below any physically meaningful departure.
BOUND_RTOL = 1e-9
# Phase bounds can be 0 deg, where a relative tolerance vanishes: floor it at this many degrees.
PHASE_ATOL_DEG = 1e-9


@dataclass(frozen=True)
class CriteriaSettings:
    """Thresholds of the three criteria; the defaults are those of :mod:`handarm_cli.defaults`.

    A config's ``criteria:`` block becomes one through
    :func:`handarm_cli.inputs.config_schemas.criteria_settings` (validated there).

    Parameters
    ----------
    in_band_fraction : float
        Criterion 1 passes when both the modulus and the phase lie in the band at at least this
        fraction of the scored centre frequencies (dimensionless, 0-1).
    max_deflection_mm : float
        Criterion 2: largest acceptable static deflection under the feed force (mm).
    min_mass_g : float
        Criterion 2: smallest acceptable translational mass (g).
    max_damping_ratio : float
        Criterion 3: modal damping ratios above this are flagged (dimensionless).
    mode_range_hz : tuple of float or None
        Criterion 3: the frequency range (Hz) natural frequencies must lie in; ``None`` uses each
        model's study frequency range (Table 1).
    """

    in_band_fraction: float = default("in_band_fraction")
    max_deflection_mm: float = default("max_deflection_mm")
    min_mass_g: float = default("min_mass_g")
    max_damping_ratio: float = default("max_damping_ratio")
    mode_range_hz: tuple[float, float] | None = None

    def to_json(self) -> dict[str, Any]:
        """The thresholds with units in the key names (results.json ``criteria_settings``)."""
        return {
            "in_band_fraction": self.in_band_fraction,
            "max_deflection_mm": self.max_deflection_mm,
            "min_mass_g": self.min_mass_g,
            "max_damping_ratio": self.max_damping_ratio,
            "mode_range_Hz": None if self.mode_range_hz is None else list(self.mode_range_hz),
        }


@dataclass(frozen=True)
class Departure:
    """A contiguous run of scored centre frequencies where the model leaves the band.

    Attributes
    ----------
    quantity : str
        ``"modulus"`` or ``"phase"``.
    side : str
        ``"above upper bound"`` or ``"below lower bound"``.
    low_hz, high_hz : float
        First and last centre frequency of the run (Hz).
    """

    quantity: str
    side: str
    low_hz: float
    high_hz: float

    def text(self) -> str:
        """E.g. ``"modulus above upper bound 330-500 Hz"``; a single point: ``"... at 500 Hz"``."""
        if self.low_hz == self.high_hz:
            return f"{self.quantity} {self.side} at {human(self.low_hz, 6)} Hz"
        return f"{self.quantity} {self.side} {hz_range(self.low_hz, self.high_hz)}"


@dataclass(frozen=True)
class ImpedanceScore:
    """Criterion 1: the DPMI against a reference band at one-third-octave centres.

    Attributes
    ----------
    passed : bool
        Both in-band fractions reach ``CriteriaSettings.in_band_fraction``.
    frequency_hz : numpy.ndarray
        The scored centre frequencies, inside the envelope's range (Hz).
    not_scored_hz : numpy.ndarray
        Centre frequencies requested but outside the envelope's range (Hz).
    modulus_in_band_fraction, phase_in_band_fraction : float
        Fraction of scored points in band (0-1); NaN when nothing is scored.
    rms_log10_modulus_error : float
        RMS over scored points of ``log10(|Z| / reference modulus)`` (decades).
    rms_phase_error_deg : float
        RMS over scored points of ``phase - reference phase`` (deg).
    departures : tuple of Departure
        Runs out of band, modulus first, each quantity in frequency order.
    reference : str
        What the errors are taken against: ``"mean"`` (tabulated mean), ``"band centre"``
        (geometric centre of the modulus band, mid-point of the phase band), or, when only one
        mean is tabulated, ``"mean modulus, band-centre phase"`` /
        ``"band-centre modulus, mean phase"``.
    """

    passed: bool
    frequency_hz: np.ndarray
    not_scored_hz: np.ndarray
    modulus_in_band_fraction: float
    phase_in_band_fraction: float
    rms_log10_modulus_error: float
    rms_phase_error_deg: float
    departures: tuple[Departure, ...]
    reference: str


def _in_band(
    value: np.ndarray, lower: np.ndarray, upper: np.ndarray, atol: float
) -> tuple[np.ndarray, np.ndarray]:
    """Masks (below, above) with the bound tolerance of :data:`BOUND_RTOL`."""
    below = value < lower - np.maximum(BOUND_RTOL * np.abs(lower), atol)
    above = value > upper + np.maximum(BOUND_RTOL * np.abs(upper), atol)
    return below, above


def _runs(mask: np.ndarray, f: np.ndarray) -> list[tuple[float, float]]:
    """(first, last) frequency of each run of consecutive True entries of ``mask``."""
    out = []
    i, n = 0, mask.size
    while i < n:
        if mask[i]:
            j = i
            while j + 1 < n and mask[j + 1]:
                j += 1
            out.append((float(f[i]), float(f[j])))
            i = j + 1
        else:
            i += 1
    return out


def impedance_criterion(
    frequency_hz: np.ndarray,
    dpmi: np.ndarray,
    envelope_axis: EnvelopeAxis,
    settings: CriteriaSettings,
) -> ImpedanceScore:
    """Score a DPMI against a reference band (criterion 1, Section 3.1).

    Parameters
    ----------
    frequency_hz : numpy.ndarray
        Strictly increasing centre frequencies to score (Hz), normally the one-third-octave
        centres of the envelope's range (:func:`handarm_cli.reference.third_octave_centres`).
    dpmi : numpy.ndarray
        Complex driving-point mechanical impedance Z at ``frequency_hz`` (N s/m), finite.
    envelope_axis : EnvelopeAxis
        The band along the same axis: modulus (N s/m) and phase (deg) bounds.
    settings : CriteriaSettings
        ``in_band_fraction`` is used.

    Returns
    -------
    ImpedanceScore
        A point is in band when ``lower <= value <= upper`` (bounds widened by a relative
        1e-9, see :data:`BOUND_RTOL`). The phase of Z is in degrees, in (-180, 180], compared
        with the tabulated phase bounds as numbers (no wrapping). Points outside the
        envelope's frequency range are not scored; with no scored point the score fails and
        its fractions and errors are NaN.

    Raises
    ------
    ValueError
        If the arrays differ in shape, are not 1-D, the frequencies are not strictly
        increasing, or the DPMI is not finite.
    """
    f = np.asarray(frequency_hz, dtype=float)
    z = np.asarray(dpmi, dtype=complex)
    if f.ndim != 1 or z.shape != f.shape:
        raise ValueError(
            f"frequency_hz and dpmi must be 1-D of the same length, got {f.shape} and {z.shape}"
        )
    if np.any(np.diff(f) <= 0):
        raise ValueError("frequency_hz must be strictly increasing")
    if not np.all(np.isfinite(z)):
        raise ValueError("dpmi must be finite at every frequency")
    band = envelope_axis.at(f)
    scored = np.isfinite(band["modulus_lower"])
    fs = f[scored]
    reference = envelope_axis.mean_name
    if fs.size == 0:
        return ImpedanceScore(
            passed=False,
            frequency_hz=fs,
            not_scored_hz=f[~scored],
            modulus_in_band_fraction=float("nan"),
            phase_in_band_fraction=float("nan"),
            rms_log10_modulus_error=float("nan"),
            rms_phase_error_deg=float("nan"),
            departures=(),
            reference=reference,
        )
    b = {k: v[scored] for k, v in band.items()}
    mod = np.abs(z[scored])
    ph = phase_deg(z[scored])
    m_below, m_above = _in_band(mod, b["modulus_lower"], b["modulus_upper"], 0.0)
    p_below, p_above = _in_band(ph, b["phase_lower"], b["phase_upper"], PHASE_ATOL_DEG)
    m_frac = float(np.count_nonzero(~(m_below | m_above)) / fs.size)
    p_frac = float(np.count_nonzero(~(p_below | p_above)) / fs.size)
    departures: list[Departure] = []
    for quantity, below, above in (("modulus", m_below, m_above), ("phase", p_below, p_above)):
        runs = [("above upper bound", r) for r in _runs(above, fs)]
        runs += [("below lower bound", r) for r in _runs(below, fs)]
        runs.sort(key=lambda sr: sr[1][0])
        departures += [Departure(quantity, side, lo, hi) for side, (lo, hi) in runs]
    with np.errstate(divide="ignore"):
        log_err = np.log10(mod) - np.log10(b["modulus_mean"])
    rms_log = float(np.sqrt(np.mean(log_err**2)))
    rms_ph = float(np.sqrt(np.mean((ph - b["phase_mean"]) ** 2)))
    return ImpedanceScore(
        passed=bool(m_frac >= settings.in_band_fraction and p_frac >= settings.in_band_fraction),
        frequency_hz=fs,
        not_scored_hz=f[~scored],
        modulus_in_band_fraction=m_frac,
        phase_in_band_fraction=p_frac,
        rms_log10_modulus_error=rms_log,
        rms_phase_error_deg=rms_ph,
        departures=tuple(departures),
        reference=reference,
    )


@dataclass(frozen=True)
class StaticScore:
    """Criterion 2: static deflection under the feed force and the smallest mass.

    Attributes
    ----------
    passed : bool
        No reason to fail.
    deflection_mm : float or None
        Static deflection (mm); ``None`` when unbounded (no static stiffness path).
    max_deflection_mm : float
        Threshold (mm).
    smallest_mass_g : float or None
        Smallest translational mass (g); ``None`` when the model has none (distributed).
    min_mass_g : float
        Threshold (g).
    reasons : tuple of str
        One sentence per failure.
    """

    passed: bool
    deflection_mm: float | None
    max_deflection_mm: float
    smallest_mass_g: float | None
    min_mass_g: float
    reasons: tuple[str, ...]


def static_criterion(
    deflection_m: float | None,
    smallest_mass_kg: float | None,
    settings: CriteriaSettings,
) -> StaticScore:
    """Score compliance and mass feasibility (criterion 2, Section 3.2).

    Parameters
    ----------
    deflection_m : float or None
        Static deflection of the driving point under the feed force (m); ``None`` or +/-inf
        when no stiffness path carries the force (the deflection is unbounded: fails).
    smallest_mass_kg : float or None
        Smallest non-zero translational mass (kg), ``AxisModel.smallest_mass_kg``; ``None``
        (a distributed model) is not checked.
    settings : CriteriaSettings
        ``max_deflection_mm`` and ``min_mass_g`` are used; values equal to a threshold pass.

    Returns
    -------
    StaticScore

    Raises
    ------
    ValueError
        If the deflection or the mass is NaN.
    """
    reasons: list[str] = []
    defl_mm: float | None = None
    if deflection_m is not None and np.isnan(deflection_m):
        raise ValueError("deflection_m is NaN")
    if smallest_mass_kg is not None and np.isnan(smallest_mass_kg):
        raise ValueError("smallest_mass_kg is NaN")
    if deflection_m is None or not np.isfinite(deflection_m):
        reasons.append("no static stiffness: deflection unbounded")
    else:
        defl_mm = float(deflection_m) * 1e3
        if abs(defl_mm) > settings.max_deflection_mm:
            v, t = human_pair(defl_mm, settings.max_deflection_mm)
            reasons.append(f"deflection {v} mm > {t} mm")
    mass_g = None if smallest_mass_kg is None else float(smallest_mass_kg) * 1e3
    if mass_g is not None and mass_g < settings.min_mass_g:
        v, t = human_pair(mass_g, settings.min_mass_g)
        reasons.append(f"smallest mass {v} g < {t} g")
    return StaticScore(
        passed=not reasons,
        deflection_mm=defl_mm,
        max_deflection_mm=settings.max_deflection_mm,
        smallest_mass_g=mass_g,
        min_mass_g=settings.min_mass_g,
        reasons=tuple(reasons),
    )


@dataclass(frozen=True)
class ModesScore:
    """Criterion 3: natural frequencies within a range, damping ratios not excessive.

    Attributes
    ----------
    passed : bool
        Nothing flagged.
    range_hz : tuple of float or None
        The range the natural frequencies were checked against (Hz); ``None``: not checked.
    below_range_hz, above_range_hz : tuple of float
        Natural frequencies below / above the range (Hz).
    high_damping : tuple of (float, float)
        ``(natural frequency in Hz, damping ratio)`` of each mode whose ratio exceeds
        ``max_damping_ratio``.
    reasons : tuple of str
        One sentence per flag: one per group of frequencies out of range, one per mode with
        high damping.
    max_damping_ratio : float
        The damping threshold used (dimensionless).
    range_from : str
        Where ``range_hz`` comes from: ``"model study"`` (the model file's
        ``study.frequency_range_Hz``, Table 1), ``"criteria.mode_range_Hz"`` (the config), or
        ``""`` when there is none.
    """

    passed: bool
    range_hz: tuple[float, float] | None
    below_range_hz: tuple[float, ...]
    above_range_hz: tuple[float, ...]
    high_damping: tuple[tuple[float, float], ...]
    reasons: tuple[str, ...]
    max_damping_ratio: float = CriteriaSettings.max_damping_ratio
    range_from: str = ""

    @property
    def frequencies_checked(self) -> bool:
        """Whether the natural frequencies were checked against a range (criterion 3 then
        checks the damping ratios only, and says so)."""
        return self.range_hz is not None

    @property
    def not_checked(self) -> str:
        """Why the natural frequencies were not checked ("" when they were)."""
        if self.frequencies_checked:
            return ""
        return (
            "natural frequencies not checked: the model file gives no study frequency range "
            "(study.frequency_range_Hz) and the config no criteria.mode_range_Hz"
        )


def modes_criterion(
    natural_frequencies_hz: tuple[float, ...] | np.ndarray,
    damping_ratios: tuple[float | None, ...] | np.ndarray,
    study_range_hz: tuple[float, float] | None,
    settings: CriteriaSettings,
) -> ModesScore:
    """Score natural frequencies and damping ratios (criterion 3, Section 3.2).

    Parameters
    ----------
    natural_frequencies_hz : sequence of float
        Undamped natural frequencies (Hz), e.g. ``ModalSummary.natural_frequencies_hz``.
    damping_ratios : sequence of float or None
        Modal damping ratios, one per frequency (dimensionless); ``None`` entries (distributed
        damping, no modal ratio) are skipped.
    study_range_hz : tuple of float or None
        The study's frequency range (Hz), ``Study.frequency_range_hz``.
    settings : CriteriaSettings
        ``mode_range_hz`` (overrides ``study_range_hz`` when set) and ``max_damping_ratio``.

    Returns
    -------
    ModesScore
        A frequency on a range limit is inside; a ratio equal to the maximum is not flagged.
        Without a range, frequencies are not checked, and the score says so
        (``frequencies_checked``, ``not_checked``).

    Raises
    ------
    ValueError
        If the two sequences differ in length.
    """
    freqs = [float(x) for x in natural_frequencies_hz]
    ratios = [None if r is None else float(r) for r in damping_ratios]
    if len(freqs) != len(ratios):
        raise ValueError(
            f"{len(freqs)} natural frequencies but {len(ratios)} damping ratios (one per mode)"
        )
    rng = settings.mode_range_hz if settings.mode_range_hz is not None else study_range_hz
    rng = None if rng is None else (float(rng[0]), float(rng[1]))
    if settings.mode_range_hz is not None:
        range_from = "criteria.mode_range_Hz"
    else:
        range_from = "" if study_range_hz is None else "model study"
    below: tuple[float, ...] = ()
    above: tuple[float, ...] = ()
    reasons: list[str] = []
    if rng is not None:
        below = tuple(x for x in freqs if x < rng[0])
        above = tuple(x for x in freqs if x > rng[1])
        for word, group in (("below", below), ("above", above)):
            if group:
                n = len(group)
                reasons.append(
                    f"{n} mode{'s' if n > 1 else ''} {word} the {hz_range(*rng)} range: "
                    f"{', '.join(human(x) for x in group)} Hz"
                )
    high = tuple(
        (x, r)
        for x, r in zip(freqs, ratios, strict=True)
        if r is not None and r > settings.max_damping_ratio
    )
    for x, r in high:
        v, t = human_pair(r, settings.max_damping_ratio)
        reasons.append(f"damping ratio {v} > {t} (mode at {human(x)} Hz)")
    return ModesScore(
        passed=not reasons,
        range_hz=rng,
        below_range_hz=below,
        above_range_hz=above,
        high_damping=high,
        reasons=tuple(reasons),
        max_damping_ratio=settings.max_damping_ratio,
        range_from=range_from,
    )


@dataclass(frozen=True)
class Criteria:
    """The three criteria for one model along one axis.

    Attributes
    ----------
    impedance : ImpedanceScore or None
        ``None`` when the envelope has no table for this axis.
    static : StaticScore
    modes : ModesScore
    """

    impedance: ImpedanceScore | None
    static: StaticScore
    modes: ModesScore
    # scored centres outside the frequency range the model was identified on (extrapolation)
    outside_study_range_hz: tuple[float, ...] = ()

    @property
    def suitable(self) -> bool:
        """All three criteria pass (no impedance score: not suitable)."""
        return bool(
            self.impedance is not None
            and self.impedance.passed
            and self.static.passed
            and self.modes.passed
        )

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (floats to 10 significant digits, NaN -> None; units in key names)."""
        imp = self.impedance
        imp_json: dict[str, Any] | None = None
        if imp is not None:
            imp_json = {
                "passed": bool(imp.passed),
                "modulus_in_band_fraction": _json(imp.modulus_in_band_fraction),
                "phase_in_band_fraction": _json(imp.phase_in_band_fraction),
                "rms_log10_modulus_error": _json(imp.rms_log10_modulus_error),
                "rms_phase_error_deg": _json(imp.rms_phase_error_deg),
                "reference": imp.reference,
                "scored_Hz": [_json(x) for x in imp.frequency_hz],
                "not_scored_Hz": [_json(x) for x in imp.not_scored_hz],
                "departures": [d.text() for d in imp.departures],
                "outside_study_range_Hz": [_json(x) for x in self.outside_study_range_hz],
            }
        s, m = self.static, self.modes
        return {
            "suitable": self.suitable,
            "impedance": imp_json,
            "static": {
                "passed": bool(s.passed),
                "deflection_mm": _json(s.deflection_mm),
                "max_deflection_mm": _json(s.max_deflection_mm),
                "smallest_mass_g": _json(s.smallest_mass_g),
                "min_mass_g": _json(s.min_mass_g),
                "reasons": list(s.reasons),
            },
            "modes": {
                "passed": bool(m.passed),
                "range_Hz": None if m.range_hz is None else [_json(x) for x in m.range_hz],
                "range_from": m.range_from or None,
                "frequencies_checked": m.frequencies_checked,
                "not_checked": m.not_checked or None,
                "below_range_Hz": [_json(x) for x in m.below_range_hz],
                "above_range_Hz": [_json(x) for x in m.above_range_hz],
                "high_damping": [
                    {"frequency_Hz": _json(f), "damping_ratio": _json(z)} for f, z in m.high_damping
                ],
                "max_damping_ratio": _json(m.max_damping_ratio),
                "reasons": list(m.reasons),
            },
        }
