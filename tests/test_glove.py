"""Glove transmissibility: closed forms, limits, an independent network solve, the screening."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import MODELS

from handarm_cli import dpmi, load_model
from handarm_cli.criteria.bands import third_octave_centres
from handarm_cli.criteria.gloves import TR_H_LIMIT, TR_M_LIMIT, screen
from handarm_cli.mechanics.glove import (
    GloveAxis,
    gloved_hand_dpmi,
    gloved_power_split,
    transmissibility,
)

F = third_octave_centres(25, 1250)


def test_single_mass_hand_closed_form():
    """Hand = one mass m on a Kelvin pair to ground; glove k_g, c_g, mass m_g.

    Palm node: (j w (m + m_g) + c + k / (j w) + Z_g) v_p = Z_g v_h, solved by hand here.
    """
    m, c, k = 0.05, 80.0, 2e4
    g = GloveAxis("zh", stiffness=3e4, damping=30.0, mass=0.01)
    w = 2 * np.pi * F
    z_hand = 1j * w * m + c + k / (1j * w)
    zg = g.damping + g.stiffness / (1j * w)
    expected = np.abs(zg / (1j * w * (m + g.mass) + c + k / (1j * w) + zg))
    np.testing.assert_allclose(transmissibility(F, z_hand, g), expected, rtol=1e-13)


def test_rigid_massless_glove_transmits_everything():
    """A massless glove of (near) infinite stiffness: TR -> 1, and the handle sees the hand.

    With k_g = 1e18 N/m the departure from the limit is |Z_hand| / |Z_g| < 1e-11 here.
    """
    z_hand = 0.05 * 2j * np.pi * F + 80 + 2e4 / (2j * np.pi * F)
    g = GloveAxis("zh", stiffness=1e18, damping=0.0, mass=0.0)
    np.testing.assert_allclose(transmissibility(F, z_hand, g), 1.0, atol=1e-11)
    np.testing.assert_allclose(gloved_hand_dpmi(F, z_hand, g), z_hand, rtol=1e-11)


def test_soft_glove_on_a_mass_isolates_above_its_corner():
    """A pure spring k_g on a pure mass m: TR = |1 / (1 - (f / f0)^2)|, f0 = sqrt(k_g / m) / 2pi."""
    m, kg = 0.1, 1e4
    g = GloveAxis("zh", stiffness=kg, damping=0.0)
    z_hand = 1j * 2 * np.pi * F * m
    f0 = np.sqrt(kg / m) / (2 * np.pi)
    np.testing.assert_allclose(
        transmissibility(F, z_hand, g), np.abs(1 / (1 - (F / f0) ** 2)), rtol=1e-12
    )


def _palm_tr_by_network(model, axis, glove, grip):
    """Independent: solve the hand network with the glove attached at its driving point.

    The prescribed handle velocity v_h drives the palm node through Z_g: an added diagonal
    j w Z_g (the element to the moving handle) and m_g at the drive dof, force Z_g v_h.
    """
    net = model.axis(axis).mechanics
    m = net.mass_matrix.copy()
    m[net.drive, net.drive] += glove.mass
    k, c = net.stiffness_matrix(grip), net.damping_matrix(grip)
    out = []
    for f in F:
        w = 2 * np.pi * f
        zg = glove.damping + glove.stiffness / (1j * w)
        d = k + 1j * w * c - w**2 * m
        d[net.drive, net.drive] += 1j * w * zg
        rhs = np.zeros(m.shape[0], dtype=complex)
        rhs[net.drive] = zg * 1.0  # v_h = 1 m/s
        x = np.linalg.solve(d, rhs)
        out.append(abs(1j * w * x[net.drive]))
    return np.array(out)


@pytest.mark.parametrize("path", MODELS, ids=[p.stem for p in MODELS])
def test_transmissibility_equals_the_network_solve(path):
    """Second method for every lumped (non-banded) model and axis: rtol 1e-10 (round-off of
    two exact solves of the same equations; gram masses on stiff springs cost a few digits)."""
    model = load_model(path)
    glove = GloveAxis("zh", stiffness=2e4, damping=35.0, mass=0.02)
    for axis, am in model.axes.items():
        if not hasattr(am.mechanics, "mass_matrix"):
            continue  # banded and beam models: no single network (their DPMI is still used)
        tr = transmissibility(F, dpmi(model, axis, F, 25.0), glove)
        np.testing.assert_allclose(tr, _palm_tr_by_network(model, axis, glove, 25.0), rtol=1e-10)


@pytest.mark.parametrize("path", MODELS, ids=[p.stem for p in MODELS])
def test_power_split_equals_the_dampers_of_the_network(path):
    """Second method for the gloved power: with the handle at 1 m/s r.m.s., the hand-arm's
    share is v^H C v over its own network (every damper's c |dv|^2) and the glove's c_g
    |v_h - v_p|^2; together they are what enters at the handle, Re(Z_seen) (rtol 1e-9: two
    exact solves; a light stiff model costs digits)."""
    model = load_model(path)
    glove = GloveAxis("zh", stiffness=2e4, damping=35.0, mass=0.02)
    for axis, am in model.axes.items():
        net = am.mechanics
        if not hasattr(net, "mass_matrix"):
            continue
        z = dpmi(model, axis, F, 25.0)
        hand_w, glove_w = gloved_power_split(F, z, glove, np.ones_like(F))
        m = net.mass_matrix.copy()
        m[net.drive, net.drive] += glove.mass
        k, c = net.stiffness_matrix(25.0), net.damping_matrix(25.0)
        for i, f in enumerate(F):
            w = 2 * np.pi * f
            zg = glove.damping + glove.stiffness / (1j * w)
            d = k + 1j * w * c - w**2 * m
            d[net.drive, net.drive] += 1j * w * zg
            rhs = np.zeros(m.shape[0], dtype=complex)
            rhs[net.drive] = zg
            v = 1j * w * np.linalg.solve(d, rhs)
            np.testing.assert_allclose(hand_w[i], np.real(v.conj() @ c @ v), rtol=1e-9)
            np.testing.assert_allclose(glove_w[i], glove.damping * abs(1 - v[net.drive]) ** 2,
                                       rtol=1e-9)  # fmt: skip
        seen = gloved_hand_dpmi(F, z, glove).real
        np.testing.assert_allclose(hand_w + glove_w, seen, rtol=1e-12)
    # a glove without damping dissipates nothing, and a rigid massless one leaves the hand
    # the bare-hand power Re(Z_hand) |v_h|^2
    z = dpmi(model, next(iter(model.axes)), F, 25.0)
    _, none = gloved_power_split(F, z, GloveAxis("zh", 2e4, 0.0, 0.0), np.ones_like(F))
    assert np.all(none == 0.0)
    # 1e14 N/m: v_p / v_h = 1 - O(w |Z_hand| / k_g), within 1e-7 here
    bare, _ = gloved_power_split(F, z, GloveAxis("zh", 1e14, 0.0, 0.0), np.ones_like(F))
    np.testing.assert_allclose(bare, z.real, rtol=1e-6)


def test_screening_means_and_limits():
    tr = np.where(F < 200, 0.8, 0.5)  # 200 Hz counts in both means
    s = screen(F, tr)
    assert s.tr_m == pytest.approx((9 * 0.8 + 0.5) / 10) and s.tr_h == pytest.approx(0.5)
    assert s.meets_tr_m and s.meets_tr_h
    # 200 Hz belongs to both ranges (inclusive): TR_M over 10 bands, TR_H over 9
    tr2 = np.where(F == 200, 1.0, 0.0)
    s2 = screen(F, tr2)
    assert s2.tr_m == pytest.approx(1 / 10) and s2.tr_h == pytest.approx(1 / 9)
    # the limits are strict: equal to the limit fails
    s3 = screen(F, np.full(F.shape, TR_M_LIMIT))
    assert not s3.meets_tr_m and not s3.meets_tr_h
    s4 = screen(F, np.full(F.shape, TR_H_LIMIT))
    assert s4.meets_tr_m and not s4.meets_tr_h
