"""Screening a glove in the manner of ISO 10819:2013, from a model's transmissibility.

ISO 10819:2013 measures the vibration transmissibility of a glove at the palm of subjects'
hands and calls a glove anti-vibration when its mean transmissibility is below 0.90 over the
mid-frequency range (one-third-octave bands 25-200 Hz, TR_M) and below 0.60 over the high range
(200-1250 Hz, TR_H). Here TR comes from a hand-arm MODEL with the glove between handle and hand
(:mod:`handarm_cli.mechanics.glove`): a model-based estimate, not the standard's measurement,
and each hand model gives its own answer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from handarm_cli.formatting import hz_range

#: ISO 10819:2013: the M range's one-third-octave band centres (nominal), 25-200 Hz inclusive.
M_RANGE_HZ = (25.0, 200.0)
#: ISO 10819:2013: the H range's band centres, 200-1250 Hz inclusive.
H_RANGE_HZ = (200.0, 1250.0)
#: ISO 10819:2013 acceptance: TR_M < 0.90 and TR_H < 0.60.
TR_M_LIMIT = 0.90
TR_H_LIMIT = 0.60
#: The bands of both ranges together (nominal centres, Hz).
SCREENING_BANDS_HZ = (M_RANGE_HZ[0], H_RANGE_HZ[1])

#: The two ranges as text, for messages and reports.
RANGES_TEXT = f"{hz_range(*M_RANGE_HZ)} and {hz_range(*H_RANGE_HZ)}"

#: What this screening is and is not (stated with every TR).
SCREENING_CAVEAT = (
    f"model-based estimate in the manner of ISO 10819:2013 (TR_M < {TR_M_LIMIT:.2f} over "
    f"{M_RANGE_HZ[0]:g}-{M_RANGE_HZ[1]:g} Hz, TR_H < {TR_H_LIMIT:.2f} over "
    f"{H_RANGE_HZ[0]:g}-{H_RANGE_HZ[1]:g} Hz, arithmetic means of one-third-octave values): the "
    "transmissibility comes from a hand-arm model with the glove as a Kelvin element between "
    "handle and hand, not from the standard's measurement at the palm of human subjects"
)


@dataclass(frozen=True)
class GloveScreening:
    """TR over the bands and the two means with their verdicts."""

    frequency_hz: npt.NDArray[np.float64]
    transmissibility: npt.NDArray[np.float64]
    tr_m: float
    tr_h: float

    @property
    def meets_tr_m(self) -> bool:
        return bool(meets_tr_m(self.tr_m))

    @property
    def meets_tr_h(self) -> bool:
        return bool(meets_tr_h(self.tr_h))


def meets_tr_m(tr_m: float | None) -> bool | None:
    """Whether TR_M meets ISO 10819:2013's limit; None when TR_M is undetermined."""
    return None if tr_m is None else bool(tr_m < TR_M_LIMIT)


def meets_tr_h(tr_h: float | None) -> bool | None:
    """Whether TR_H meets ISO 10819:2013's limit; None when TR_H is undetermined."""
    return None if tr_h is None else bool(tr_h < TR_H_LIMIT)


def screen(frequency_hz: npt.ArrayLike, transmissibility: npt.ArrayLike) -> GloveScreening:
    """TR_M and TR_H: arithmetic means of TR over the bands of each range (inclusive).

    ``frequency_hz`` are nominal one-third-octave centres covering 25-1250 Hz
    (:func:`handarm_cli.criteria.bands.third_octave_centres`).
    """
    f = np.asarray(frequency_hz, dtype=float)
    tr = np.asarray(transmissibility, dtype=float)
    m = (f >= M_RANGE_HZ[0]) & (f <= M_RANGE_HZ[1])
    h = (f >= H_RANGE_HZ[0]) & (f <= H_RANGE_HZ[1])
    if not np.any(m) or not np.any(h):
        raise ValueError(f"the frequencies must cover both ranges ({RANGES_TEXT})")
    return GloveScreening(f, tr, float(np.mean(tr[m])), float(np.mean(tr[h])))
