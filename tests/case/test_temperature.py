"""The US 1976 temperature table against ussa1976, and the speed of sound."""

import casadi as ca
import numpy as np
import pytest
import ussa1976

from rvcomp.case.atmosphere import (
    ExponentialAtmosphere,
    US76Atmosphere,
    speed_of_sound,
    us76_table,
    us76_temperature_table,
)
from rvcomp.errors import CaseError


def test_shipped_table_matches_ussa1976_at_its_nodes():
    altitude, temperature = us76_temperature_table()
    reference = ussa1976.compute(z=altitude, variables=["t"])["t"].values
    # Written with 8 decimals: 5e-9 K measured.
    np.testing.assert_allclose(temperature, reference, rtol=0, atol=1e-8)
    assert np.array_equal(altitude, us76_table()[0])  # one grid for density and temperature


def test_spline_between_nodes_matches_ussa1976():
    altitude, _ = us76_temperature_table()
    mid = 0.5 * (altitude[:-1] + altitude[1:])
    reference = ussa1976.compute(z=mid, variables=["t"])["t"].values
    error = np.abs(US76Atmosphere().temperature(mid) - reference)
    # The profile's kinks (layer boundaries at 11, 20, 32, 47, 51, 71, 86 km) bound the
    # midpoint error of the cubic through the 100 m table: 0.047 K measured at 47 km, 3e-4 K
    # inside the layers. The speed of sound follows to half that, relatively (1e-4).
    assert error.max() < 0.06
    assert np.median(error) < 1e-3


def test_speed_of_sound_and_the_two_output_spline():
    atm = US76Atmosphere(density_scale=1.3)
    assert float(atm.speed_of_sound(0.0)) == pytest.approx(340.294, abs=1e-3)  # US76, 0 m
    h = ca.SX.sym("h")
    rho, t = atm.casadi_density_and_temperature(h)
    f = ca.Function("f", [h], [rho, t, atm.casadi_density(h)])
    for altitude in (0.0, 47e3, 75e3, 150e3):
        both, temperature, alone = (float(v) for v in f(altitude))
        # The two-output B-spline solves the same interpolation as the density alone.
        assert both == pytest.approx(alone, rel=1e-13)
        assert temperature == pytest.approx(float(atm.temperature(altitude)), rel=1e-14)
    assert speed_of_sound(288.15) == pytest.approx(340.294, abs=1e-3)


def test_exponential_temperature_is_isothermal_and_optional():
    atm = ExponentialAtmosphere(1.2, 7000.0, temperature_k=250.0)
    np.testing.assert_array_equal(atm.temperature([0.0, 5e4]), [250.0, 250.0])
    assert not ExponentialAtmosphere(1.2, 7000.0).has_temperature
    with pytest.raises(CaseError, match="atmosphere.temperature"):
        ExponentialAtmosphere(1.2, 7000.0).temperature(0.0)
    with pytest.raises(CaseError, match="atmosphere.temperature"):
        ExponentialAtmosphere(1.2, 7000.0, temperature_k=-5.0)
