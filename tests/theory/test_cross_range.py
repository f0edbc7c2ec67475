"""Deflection and cross range (rvcomp.theory.cross_range): Eqs. 27-31 and Table 1.

ρ_1 is checked against ξ = ω²/p_r² with ω² from rvcomp.models.aerodynamics,
h_1 against a root of an exponential atmosphere found by brentq, Eq. 27
against the geometry of a straight path, and Table 1 against the paper's
columns where nothing was fitted to them.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rvcomp import theory
from rvcomp.models.aerodynamics import pitch_frequency_squared
from rvcomp.units import FOOT, KILOFOOT

H20 = 20 * KILOFOOT
RHO0 = 3.9e-6  # a reference density at h_0 [kg/m³], about US 1976's at 300 kft

#: Table 1 as printed: K, h_1 [kft], CR/θ_0 [ft/rad].
PAPER_TABLE1 = ((0.5, 264.0, 56.9), (1.0, 255.0, 110.0), (2.0, 245.0, 212.0),
                (4.0, 234.0, 403.0), (8.0, 221.0, 763.0))


def _eq29_x1(k):
    """x_1 of Eq. 29 by brentq (independent of rvcomp.theory.precession)."""
    return brentq(lambda x: math.log((x + 1) / 2) - x + math.pi / (2 * k) + 1, 1.0, 100.0,
                  xtol=1e-14, rtol=1e-15)


def _density_at_quarter_cycle(case, eq28):
    """ρ_1 where ξ = x_1² − 1 (Eq. 29), from ω² of Eq. 5 (corrected) or as printed."""
    v, e = case.vehicle, case.entry
    pr = 0.5 * v.roll_inertia / v.transverse_inertia * e.roll_rate
    k = 2 * H20 * pr / (e.speed * math.sin(e.flight_path_angle))
    xi1 = _eq29_x1(k)**2 - 1
    if eq28 == "corrected":
        omega2_per_density = pitch_frequency_squared(1.0, e.speed, v.normal_force_slope,
                                                     v.reference_area, v.static_margin,
                                                     v.transverse_inertia)
        return xi1 * pr**2 / omega2_per_density
    # Eq. 28 exactly as printed: ρ_1 = p_r² I (x_1² − 1) / (C_Nα u² S x_st).
    return (pr**2 * v.transverse_inertia * xi1
            / (v.normal_force_slope * e.speed**2 * v.reference_area * v.static_margin))


@pytest.mark.parametrize("eq28", ["corrected", "printed"])
def test_deflection_density_is_xi_at_the_quarter_cycle(paper_case, eq28):
    v, e = paper_case.vehicle, paper_case.entry
    expected = _density_at_quarter_cycle(paper_case, eq28)
    k = theory.case_k_parameter(paper_case, H20)
    args = (k, H20, e.flight_path_angle, v.transverse_inertia, v.normal_force_slope,
            v.reference_area, v.static_margin)
    assert theory.deflection_density_k(*args, eq28=eq28) == pytest.approx(expected, rel=1e-12)
    if eq28 == "corrected":
        pr = theory.case_reduced_roll_rate(paper_case)
        assert theory.deflection_density(pr, v.transverse_inertia, theory.quarter_cycle_x(k),
                                         v.normal_force_slope, e.speed, v.reference_area,
                                         v.static_margin) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("eq28", ["corrected", "printed"])
def test_deflection_altitude_is_where_an_exponential_atmosphere_has_rho1(paper_case, eq28):
    # h_1 of Eq. 30 against brentq on ρ(h) = ρ_0 exp(−(h − h_0)/H) = ρ_1 (Eq. 12), for
    # the corrected and the printed Eq. 28 (which differ by H ln 2, 13.9 kft).
    h0 = paper_case.entry.altitude
    rho1 = _density_at_quarter_cycle(paper_case, eq28)
    by_brentq = brentq(lambda h: RHO0 * math.exp(-(h - h0) / H20) - rho1, 0.0, h0 + 100e3,
                       xtol=1e-9, rtol=1e-15)
    h1 = theory.case_deflection_altitude(paper_case, reference_density=RHO0,
                                         scale_height=H20, eq28=eq28)
    assert h1 == pytest.approx(by_brentq, rel=1e-12)


def test_reference_density_inverts_eq30(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    args = (e.altitude, H20, e.flight_path_angle, v.transverse_inertia, v.normal_force_slope,
            v.reference_area, v.static_margin)
    k = np.array([0.5, 2.0, 8.0])
    h1 = theory.deflection_altitude(k, RHO0, *args)
    np.testing.assert_allclose(theory.reference_density_from_deflection_altitude(k, h1, *args),
                               RHO0, rtol=1e-12)


def _straight_path_impact(h1, gamma, speed, up, right):
    """Ground impact (downrange, crossrange) [m] of a straight line from altitude h1.

    The velocity u û plus the change ``up`` along e₂ and ``right`` along e₃ (frames page:
    û = (cos γ, 0, sin γ), e₂ = (sin γ, 0, −cos γ), e₃ = (0, 1, 0) in the ground frame,
    z down), measured from the point below the start.
    """
    u_hat = np.array([math.cos(gamma), 0.0, math.sin(gamma)])
    e2 = np.array([math.sin(gamma), 0.0, -math.cos(gamma)])
    e3 = np.array([0.0, 1.0, 0.0])
    velocity = speed * u_hat + up * e2 + right * e3
    time = h1 / velocity[2]
    return velocity[0] * time, velocity[1] * time


def test_cross_range_is_the_straight_path_geometry_with_its_sign():
    h1, gamma, speed = 70e3, math.radians(30.0), 7000.0
    reference, _ = _straight_path_impact(h1, gamma, speed, 0.0, 0.0)
    # v̄ > 0 is a velocity change to the right (e₃): Re CR is the crossrange, + right,
    # exactly for a horizontal change.
    v_bar = -0.8
    downrange, crossrange = _straight_path_impact(h1, gamma, speed, 0.0, v_bar)
    cr = theory.cross_range(v_bar, h1, speed, gamma)
    assert cr < 0 and crossrange == pytest.approx(cr, rel=1e-14)
    assert downrange == pytest.approx(reference, rel=1e-14)
    # w̄ is minus the change along e₂ (up): the impact moves long by −Im CR / sin γ, to
    # first order in w̄/u = 1e-4 (measured gap 1.7e-4 relative, bounded at 3e-4).
    w_bar = 0.7
    downrange, crossrange = _straight_path_impact(h1, gamma, speed, -w_bar, 0.0)
    cr = theory.cross_range(1j * w_bar, h1, speed, gamma)
    assert crossrange == 0.0
    assert downrange - reference == pytest.approx(-cr.imag / math.sin(gamma), rel=3e-4)


def test_paper_case_misses_to_the_left(paper_case):
    # V̄− < 0 for p > 0 (Eq. 23): the deflection is to the left (frames page).
    e = paper_case.entry
    cr = theory.cross_range(theory.case_dispersion_velocity_eq23(paper_case), 70e3, e.speed,
                            e.flight_path_angle)
    assert e.roll_rate > 0 and cr < 0


def test_eq31_is_eq27_with_eqs_21_and_23(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    k = theory.case_k_parameter(paper_case, H20)
    h1 = 75e3
    cr27 = theory.cross_range(theory.case_dispersion_velocity_eq23(paper_case), h1, e.speed,
                              e.flight_path_angle)
    cr31 = theory.cross_range_per_unit_angle(k, h1, H20, v.transverse_inertia, v.mass,
                                             v.static_margin) * e.angle_of_attack
    assert -cr27 == pytest.approx(cr31, rel=1e-12)


def test_table1_cross_range_column_from_its_altitude_column(paper_case):
    # Not fitted: Eq. 31 with the paper's own h_1 column (H = 20 kft) gives its CR/θ_0
    # column. Measured within 0.41 % (K = 2); the printed h_1 (±0.5 kft of 221-264 kft,
    # 0.23 %) and CR/θ_0 (three figures, ≤ 0.24 %) allow 0.47 %.
    v = paper_case.vehicle
    k, h1, cr = (np.array(column) for column in zip(*PAPER_TABLE1, strict=True))
    ours = theory.cross_range_per_unit_angle(k, h1 * KILOFOOT, H20, v.transverse_inertia,
                                             v.mass, v.static_margin) / FOOT
    np.testing.assert_allclose(ours, cr, rtol=0.0047)


@pytest.mark.parametrize("eq28", ["corrected", "printed"])
def test_table1_altitude_steps(paper_case, eq28):
    # Not fitted: h_1(K_i) − h_1(K_j) = −H ln(ρ_1i/ρ_1j) depends on neither ρ_0 nor the
    # factor of Eq. 28. The paper's steps, 9, 10, 11, 13 kft, are differences of numbers
    # rounded to 1 kft (±1 kft); ours, 8.30, 9.97, 11.35, 12.36 kft (measured gap 0.70 kft).
    rows = theory.case_table1(paper_case, reference_density=RHO0, scale_height=H20, eq28=eq28)
    ours = np.diff([r["h1_m"] for r in rows]) / KILOFOOT
    paper = np.diff([h1 for _, h1, _ in PAPER_TABLE1])
    np.testing.assert_allclose(ours, paper, atol=1.0)
    assert [r["K"] for r in rows] == [0.5, 1.0, 2.0, 4.0, 8.0]
    assert set(rows[0]) == {"K", "x1", "rho1_kg_m3", "h1_m", "cr_per_theta0_m_per_rad"}


@pytest.mark.parametrize("call", [
    lambda: theory.deflection_density_k(1.0, H20, 0.5, 1.0, 1.0, 1.0, 1.0, eq28="maybe"),
    lambda: theory.deflection_density_k(0.0, H20, 0.5, 1.0, 1.0, 1.0, 1.0),
    lambda: theory.table1([1.0, -2.0], RHO0, 9e4, H20, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0),
])
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()
