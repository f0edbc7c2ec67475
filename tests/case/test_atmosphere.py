import numpy as np
import pytest
import ussa1976

from rvcomp.case.atmosphere import ExponentialAtmosphere, US76Atmosphere, us76_table
from rvcomp.errors import CaseError


def test_shipped_table_matches_ussa1976_at_its_nodes():
    altitude, density = us76_table()
    reference = ussa1976.compute(z=altitude, variables=["rho"])["rho"].values
    np.testing.assert_allclose(density, reference, rtol=1e-9)


def test_spline_between_nodes_matches_ussa1976():
    # Midpoints between table nodes are where the interpolation is worst; the
    # kinks of the standard atmosphere's temperature profile (11 km, 86 km)
    # bound it, at 2e-4 and 1e-4.
    altitude, _ = us76_table()
    mid = 0.5 * (altitude[:-1] + altitude[1:])
    reference = ussa1976.compute(z=mid, variables=["rho"])["rho"].values
    np.testing.assert_allclose(US76Atmosphere().density(mid), reference, rtol=2e-4)
    band = (mid > 60e3) & (mid < 120e3)  # where re-entry dispersion is made
    np.testing.assert_allclose(US76Atmosphere().density(mid[band]), reference[band], rtol=1e-4)


def test_density_scale_multiplies_density():
    h = np.array([50e3, 80e3])
    np.testing.assert_allclose(US76Atmosphere(1.3).density(h), 1.3 * US76Atmosphere().density(h))


def test_paper_scale_height_between_220_and_300_kft_is_about_20_kft():
    kft = 304.8
    H = US76Atmosphere().scale_height(220 * kft, 300 * kft) / kft
    assert 19.0 < H < 22.0


def test_exponential_atmosphere_is_eq12():
    atm = ExponentialAtmosphere(2e-6, 6000.0, reference_altitude=90e3)
    assert atm.density(90e3) == pytest.approx(2e-6)
    assert atm.density(84e3) == pytest.approx(2e-6 * np.e)
    assert atm.scale_height(60e3, 90e3) == 6000.0


def test_symbolic_and_numeric_density_agree():
    import casadi as ca
    h = ca.SX.sym("h")
    atm = US76Atmosphere()
    f = ca.Function("rho", [h], [atm.casadi_density(h)])
    assert float(f(75e3)) == pytest.approx(float(atm.density(75e3)), rel=1e-12)


def test_exponential_atmosphere_validates():
    with pytest.raises(CaseError, match="atmosphere.scale_height"):
        ExponentialAtmosphere(1e-6, -5.0)


@pytest.mark.parametrize("atmosphere", [US76Atmosphere(), US76Atmosphere(0.7),
                                        ExponentialAtmosphere(1e-6, 6500.0, 90e3)])
def test_altitude_at_density_inverts_density(atmosphere):
    h = np.array([0.0, 10_950.0, 47_000.0, 73_169.4, 86_000.0, 120_000.0, 199_000.0])
    np.testing.assert_allclose(atmosphere.altitude_at_density(atmosphere.density(h)), h,
                               atol=1e-6)
