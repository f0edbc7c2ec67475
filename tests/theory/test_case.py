"""The closed forms for a case (rvcomp.theory.case): the paper case's numbers, the fitted
atmosphere and the fixed point of the deflection band, each checked independently."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from rvcomp import theory
from rvcomp.case.atmosphere import ExponentialAtmosphere
from rvcomp.models.aerodynamics import pitch_frequency_squared
from rvcomp.units import FOOT, KILOFOOT

H20 = 20 * KILOFOOT


def test_k_of_the_paper_case(paper_case):
    # The case file in SI gives the paper's K = 1.68: measured 1.6755 with H = 20 kft and
    # 1.6840 with H fitted to US 1976 over the deflection band (printed rounding ±0.005).
    assert theory.case_k_parameter(paper_case, H20) == pytest.approx(1.68, abs=0.005)
    assert theory.case_k_parameter(paper_case) == pytest.approx(1.68, abs=0.005)


def test_eq23_and_eq26_of_the_paper_case(paper_case):
    # Measured −2.898 and −2.746 ft/s; the paper prints −2.90 and −2.75 (rounding ±0.005).
    assert theory.case_dispersion_velocity_eq23(paper_case) / FOOT == pytest.approx(-2.90,
                                                                                   abs=0.005)
    assert theory.case_dispersion_velocity_eq26(paper_case) / FOOT == pytest.approx(-2.75,
                                                                                   abs=0.005)


def test_case_corrected_velocity(paper_case):
    # The paper's corrected −2.59 ft/s (measured −2.5864 with K from the fitted H).
    assert theory.case_dispersion_velocity_corrected(paper_case).real / FOOT == pytest.approx(
        -2.59, abs=0.005)


def test_corrected_velocity_mirrors_and_rotates_like_the_simulation(paper_case):
    base = theory.case_dispersion_velocity_corrected(paper_case)
    mirrored = theory.case_dispersion_velocity_corrected(
        paper_case.with_entry(roll_rate=-paper_case.entry.roll_rate))
    assert mirrored == pytest.approx(-base.conjugate(), rel=1e-12)
    turned = theory.case_dispersion_velocity_corrected(
        paper_case.with_entry(misalignment_orientation=1.0))
    assert turned == pytest.approx(base * complex(math.cos(1.0), math.sin(1.0)), rel=1e-12)


def test_deflection_band_remembered_is_the_band_computed(paper_case):
    from rvcomp.theory import case as theory_case

    theory_case._BAND_MEMO.clear()
    first = theory.case_deflection_band(paper_case)
    first["band_m"][0] = -1.0                      # the caller's copy, not the memo's
    again = theory.case_deflection_band(paper_case)
    assert again["band_m"][0] > 0
    # θ_0 and the plane are not inputs of the band: the same band, computed afresh.
    other = paper_case.with_entry(angle_of_attack=0.1, misalignment_orientation=2.0)
    theory_case._BAND_MEMO.clear()
    assert theory.case_deflection_band(other) == again
    # A different roll rate is another band.
    faster = theory.case_deflection_band(paper_case.with_entry(roll_rate=2 * math.pi * 3))
    assert faster["K"] != again["K"]
    assert len(theory_case._BAND_MEMO) == 2


def test_deflection_band_is_its_own_fixed_point(paper_case):
    # Recomputed here without the theory: H as the least-squares slope of ln ρ over
    # [h_1, h_0] (numpy.polyfit), K by Eq. 21, x_1 by brentq on Eq. 29, ρ_1 from ξ = ω²/p_r²
    # with ω² of Eq. 5, and the altitude where US 1976 has ρ_1 by brentq. Measured: H within
    # 2.2e-7 (h_1 converges to 0.1 m), h_1 within 1e-9 m.
    v, e, atm = paper_case.vehicle, paper_case.entry, paper_case.atmosphere
    band = theory.case_deflection_band(paper_case)
    h1, h0 = band["band_m"]
    heights = np.linspace(h1, h0, 201)
    scale_height = -1 / np.polyfit(heights, np.log(atm.density(heights)), 1)[0]
    assert band["scale_height_m"] == pytest.approx(scale_height, rel=1e-6)
    pr = 0.5 * v.roll_inertia / v.transverse_inertia * e.roll_rate
    k = 2 * scale_height * pr / (e.speed * math.sin(e.flight_path_angle))
    assert band["K"] == pytest.approx(k, rel=1e-6)
    x1 = brentq(lambda x: math.log((x + 1) / 2) - x + math.pi / (2 * k) + 1, 1.0, 100.0,
                xtol=1e-14, rtol=1e-15)
    rho1 = (x1**2 - 1) * pr**2 / pitch_frequency_squared(
        1.0, e.speed, v.normal_force_slope, v.reference_area, v.static_margin,
        v.transverse_inertia)
    altitude = brentq(lambda h: float(atm.density(h)) - rho1, 0.0, h0, xtol=1e-6)
    assert h1 == pytest.approx(altitude, abs=1.0)


def test_eq30_with_the_fitted_scale_height_is_near_the_us76_deflection(paper_case):
    # Eq. 30 in the exponential atmosphere with the band's H and ρ_0 = ρ(h_0) against the
    # altitude where US 1976 itself has ρ_1: measured 37.6 m apart, bounded at 50 m.
    band = theory.case_deflection_band(paper_case)
    assert theory.case_deflection_altitude(paper_case) == pytest.approx(
        band["deflection_altitude_m"], abs=50.0)


def test_fitted_scale_height(paper_case):
    # The paper: H ≈ 20 kft between 220 and 300 kft (measured 20.81 kft for US 1976).
    assert theory.fitted_scale_height(paper_case.atmosphere, 220 * KILOFOOT, 300 * KILOFOOT) \
        / KILOFOOT == pytest.approx(20.0, abs=1.0)
    # An exponential atmosphere is fitted by its own scale height.
    exponential = ExponentialAtmosphere(reference_density=1.2, scale_height_m=7000.0)
    assert theory.fitted_scale_height(exponential, 10e3, 50e3) == pytest.approx(7000.0,
                                                                                 rel=1e-12)


def test_altitude_of_density_against_brentq(paper_case):
    atm = paper_case.atmosphere
    for density in (1e-5, 3e-6, 1e-7):
        by_brentq = brentq(lambda h, d=density: float(atm.density(h)) - d, 0.0, 200e3,
                           xtol=1e-6)
        assert theory.altitude_of_density(atm, density)[0] == pytest.approx(by_brentq,
                                                                            abs=1e-5)
    # Clipped to the bounds asked for.
    assert theory.altitude_of_density(atm, 1e-5, low=90e3)[0] == 90e3


def test_entry_x_of_the_paper_case(paper_case):
    # ξ_0 = ω²/p_r² at 300 kft with ω² = C_Nα (ρu²/2) S x_st / I written out here: 0.262,
    # the 0.26 the docstring quotes.
    v, e = paper_case.vehicle, paper_case.entry
    rho0 = float(paper_case.atmosphere.density(e.altitude))
    omega2 = (v.normal_force_slope * 0.5 * rho0 * e.speed**2 * v.reference_area
              * v.static_margin / v.transverse_inertia)
    pr = 0.5 * v.roll_inertia / v.transverse_inertia * e.roll_rate
    xi0 = omega2 / pr**2
    assert xi0 == pytest.approx(0.26, abs=0.005)
    assert theory.case_entry_x(paper_case) == pytest.approx(math.sqrt(1 + xi0), rel=1e-12)
    assert theory.case_entry_x(paper_case.with_entry(roll_rate=0.0)) == math.inf


def test_case_average_has_the_damping_factor_only_with_pitch_damping(paper_case):
    # The paper case has no pitch damping, so Ḡ has no Eq. B5 factor; with C_mq + C_mα̇ = −5
    # it has the factor of b = 2.05e-4 (Eq. B4, measured 2.0547e-4 with H = 20 kft).
    assert not paper_case.vehicle.damping_enabled
    k = theory.case_k_parameter(paper_case, H20)
    plain = theory.case_dispersion_integral_average(paper_case, lift_curve=False,
                                                    scale_height=H20)
    assert plain == pytest.approx(theory.dispersion_integral_average(k), rel=1e-12)
    damped_case = paper_case.with_vehicle(pitch_damping_sum=-5.0)
    damped = theory.case_dispersion_integral_average(damped_case, lift_curve=False,
                                                     scale_height=H20)
    assert damped == pytest.approx(theory.dispersion_integral_average(k, damping_b=2.05e-4),
                                   abs=1e-5)
    assert damped != plain
