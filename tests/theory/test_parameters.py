"""p_r, ξ, x, l and K (rvcomp.theory.parameters) from the paper's own numbers, in feet."""

import math

import pytest

from rvcomp import theory
from rvcomp.units import FOOT

# The worked case as printed, in the paper's units (slug, ft, s).
ROLL_INERTIA_SLUG_FT2 = 1.15
TRANSVERSE_INERTIA_SLUG_FT2 = 15.0
MASS_SLUG = 8.703
STATIC_MARGIN_FT = 0.2
SPEED_FT_S = 23_000.0
GAMMA = math.radians(30.0)
ROLL_RATE = 2 * 2 * math.pi  # 2 rev/s
SCALE_HEIGHT_FT = 20_000.0


def test_k_of_the_paper_computed_in_feet():
    # Eq. 21 by hand in the paper's units: K = 2 H (μp/2) / (u sin γ) = 1.6755; the paper
    # prints 1.68 (measured gap 0.0045, inside its rounding of ±0.005).
    by_hand = (2 * SCALE_HEIGHT_FT * (0.5 * ROLL_INERTIA_SLUG_FT2 / TRANSVERSE_INERTIA_SLUG_FT2
                                      * ROLL_RATE) / (SPEED_FT_S * math.sin(GAMMA)))
    assert by_hand == pytest.approx(1.68, abs=0.005)
    pr = theory.reduced_roll_rate(ROLL_RATE, ROLL_INERTIA_SLUG_FT2, TRANSVERSE_INERTIA_SLUG_FT2)
    assert theory.k_parameter(SCALE_HEIGHT_FT * FOOT, pr, SPEED_FT_S * FOOT, GAMMA) == \
        pytest.approx(by_hand, rel=1e-14)


def test_l_p_r_is_the_third_form_of_eq23():
    # Eq. 23: 2 l p_r = I_x p / (m x_st) = k_x² p / x_st with k_x² = I_x / m.
    length = theory.characteristic_length(TRANSVERSE_INERTIA_SLUG_FT2, MASS_SLUG,
                                          STATIC_MARGIN_FT)
    pr = theory.reduced_roll_rate(ROLL_RATE, ROLL_INERTIA_SLUG_FT2, TRANSVERSE_INERTIA_SLUG_FT2)
    radius_of_gyration_squared = ROLL_INERTIA_SLUG_FT2 / MASS_SLUG
    third_form = radius_of_gyration_squared * ROLL_RATE / STATIC_MARGIN_FT
    assert 2 * length * pr == pytest.approx(third_form, rel=1e-14)
    # and with θ_0 = 20 deg it is the paper's −2.90 ft/s (measured −2.898).
    assert -2 * length * pr * math.radians(20) == pytest.approx(-2.90, abs=0.005)


def test_x_and_xi_are_inverse():
    xi = theory.xi_parameter(3.0, 0.5)  # ω² = 3, p_r = 0.5: ξ = 12
    assert xi == pytest.approx(12.0, rel=1e-15)
    assert theory.x_variable(xi) == pytest.approx(math.sqrt(13.0), rel=1e-15)
