"""The compiled floor (floor_numba.py) integrates rvcomp's equations, to the accuracy it claims.

Run: ``pytest benchmarks/test_floor_accuracy.py`` (needs the ``bench`` extra: numba).

Independent checks: the floor's right-hand side and entry state against rvcomp's CasADi
functions at random states, its density spline against rvcomp's B-spline, its tight
impact points against rvcomp's BDF reference integrator (a different method on a
different code path), and its default tolerance against its own tight solution.
"""

import math
import pathlib
import sys

import casadi as ca
import numpy as np
import pytest

import rvcomp
from rvcomp.case.atmosphere import ExponentialAtmosphere, US76Atmosphere
from rvcomp.models import integration
from rvcomp.models import trajectory as tr
from rvcomp.models.earth import Earth
from rvcomp.simulation import trajectory as sim

pytest.importorskip("numba")  # a bench extra, not a test extra

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import floor_numba as fl  # noqa: E402

DEG = math.pi / 180

#: |floor(1e-13) − rvcomp BDF 1e-11| over the paper case, θ_0 0-40 deg, planes 0-270 deg,
#: 1 and 4 rev/s and the exponential atmosphere, flat and spherical: at most 2.0e-6 m. It is
#: the reference's own error: rvcomp BDF 1e-11 differs from BDF 1e-12 by up to 1.8e-6 m,
#: while the floor at 1e-13 is within 1.2e-7 m of rvcomp Adams 1e-12. Margin 5x.
REFERENCE_GAP_M = 1e-5
#: The floor's claim: its default tolerance keeps the impact within 1 mm of its own
#: rtol = atol = 1e-13 solution (measured worst 3.0e-4 m over the grid below).
ONE_MILLIMETRE = 1e-3


def _case(theta_deg=20.0, plane_deg=0.0, rev_per_s=2.0, atmosphere=None):
    case = rvcomp.paper_case().with_entry(angle_of_attack=theta_deg * DEG,
                                          misalignment_orientation=plane_deg * DEG,
                                          roll_rate=2 * math.pi * rev_per_s)
    return case if atmosphere is None else case.with_atmosphere(atmosphere)


@pytest.fixture(scope="module", autouse=True)
def compiled():
    fl.warm_up()


@pytest.mark.parametrize("earth", ["flat", "spherical"])
@pytest.mark.parametrize("atmosphere", ["us76", "exponential"])
def test_rhs_matches_rvcomp_model(earth, atmosphere):
    # Random states and parameters (pitch damping on, so every term is exercised); measured
    # at most 7.4e-15 of the largest component over 200 states. Tolerance 1e-12 of it.
    rng = np.random.default_rng(7)
    model = tr.trajectory_model(earth, atmosphere)
    case = _case() if atmosphere == "us76" else _case(
        atmosphere=ExponentialAtmosphere(1.225, 7200.0, 500.0))
    p0 = tr.trajectory_parameters(case, Earth(earth))
    p0[tr.parameter_index("damping_enabled")] = 1.0
    p0[tr.parameter_index("pitch_damping_sum")] = -3.5
    p0[tr.parameter_index("impact_altitude")] = 1500.0
    for _ in range(20):
        p = p0.copy()
        p[tr.parameter_index("roll_rate")] *= rng.uniform(0.3, 2.0)
        x = rng.normal(size=tr.STATE_SCALE.size)
        x[3] = rng.uniform(-0.8, 0.0)  # z (down) of the displacement: above ground
        x[4:7] = [6.0, 0.3, 3.5] + 0.2 * rng.normal(size=3)  # descending, about 7 km/s
        x[7:10] /= np.linalg.norm(x[7:10])
        sigma = rng.uniform(0.0, 1.0)
        expected = np.asarray(model.rhs(x, p, sigma), dtype=float).ravel()
        k = fl._constants(p, fl.EARTH_FLAGS[earth], fl.ATMOSPHERE_FLAGS[atmosphere])
        got = np.empty(fl.N_STATES)
        fl._rhs(sigma, x, k, fl._SPLINE, fl._SPLINE_START, fl._SPLINE_STEP, got)
        np.testing.assert_allclose(got, expected, rtol=0,
                                   atol=1e-12 * np.max(np.abs(expected)))


@pytest.mark.parametrize("motion", ["zero-coning", "symmetric-coning", "rates"])
def test_entry_state_matches_rvcomp(motion):
    # The same formula written twice; measured difference 0. Tolerance 1e-14.
    model = tr.trajectory_model("flat", "us76")
    case = _case(theta_deg=12.0, plane_deg=130.0).with_entry(
        motion=motion, pitch_rate=0.4, precession_rate=-1.3)
    p = tr.trajectory_parameters(case, heading=0.7)
    expected = np.asarray(model.entry_state(p), dtype=float).ravel() / tr.STATE_SCALE
    np.testing.assert_allclose(fl._entry_state(p), expected, rtol=0, atol=1e-14)


def test_density_spline_is_rvcomps():
    # rvcomp's models evaluate ln ρ through CasADi's bspline interpolant, the not-a-knot cubic
    # through the same table: measured max |Δ ln ρ| = 1.2e-14 below 100 km. Tolerance 1e-12.
    h = ca.SX.sym("h")
    casadi_density = ca.Function("rho", [h], [US76Atmosphere().casadi_density(h)])
    altitude = np.linspace(0.0, 100e3, 20001)
    rvcomp_log = np.log(np.asarray(casadi_density(altitude.reshape(1, -1))).ravel())
    assert np.max(np.abs(fl.log_density(altitude) - rvcomp_log)) < 1e-12


REFERENCE_CASES = [
    ("flat", _case()),
    ("flat", _case(0.0)),
    ("flat", _case(40.0, 270.0)),
    ("flat", _case(5.0, 90.0, 4.0)),
    ("flat", _case(atmosphere=ExponentialAtmosphere(1.225, 7000.0))),
    ("spherical", _case()),
    ("spherical", _case(40.0, 180.0, 1.0)),
]


@pytest.mark.parametrize("earth,case", REFERENCE_CASES)
def test_tight_floor_matches_rvcomp_reference(earth, case):
    reference = sim.impact_point(case, Earth(earth), integration.REFERENCE_INTEGRATOR)
    downrange, crossrange, time_of_flight, _ = fl.floor_impact(
        case, fl.TIGHT_TOLERANCE, fl.TIGHT_TOLERANCE, Earth(earth))
    gap = math.hypot(downrange - reference.downrange, crossrange - reference.crossrange)
    assert gap < REFERENCE_GAP_M
    # Measured up to 3.4e-8 s (the reference's own error again); margin 5x.
    assert abs(time_of_flight - reference.time_of_flight) < 2e-7


GRID = [(theta, plane, rev) for theta in (0.0, 5.0, 20.0, 40.0)
        for plane in ((0.0,) if theta == 0 else (0.0, 90.0, 180.0, 270.0))
        for rev in (1.0, 2.0, 3.0, 4.0)]


@pytest.mark.parametrize("earth", ["flat", "spherical"])
def test_default_tolerance_within_1mm_of_own_tight_solution(earth):
    worst = 0.0
    for theta, plane, rev in GRID:
        case = _case(theta, plane, rev)
        loose = fl.floor_impact(case, earth=Earth(earth))
        tight = fl.floor_impact(case, fl.TIGHT_TOLERANCE, fl.TIGHT_TOLERANCE, Earth(earth))
        worst = max(worst, math.hypot(loose[0] - tight[0], loose[1] - tight[1]))
    assert worst < ONE_MILLIMETRE


def test_batch_loop_matches_rvcomp_reference():
    # Monte Carlo-like rows; the loop at the default tolerance within 1 mm (its claim) plus
    # the reference gap of rvcomp's BDF 1e-11.
    rng = np.random.default_rng(2026)
    rows = np.repeat(tr.trajectory_parameters(rvcomp.paper_case())[None, :], 4, axis=0)
    rows[:, tr.parameter_index("angle_of_attack")] = rng.rayleigh(3 * DEG, 4)
    rows[:, tr.parameter_index("misalignment_orientation")] = rng.uniform(0, 2 * math.pi, 4)
    out = fl.floor_impacts(rows)
    assert np.all(out[:, 5] == fl.OK)
    reference = sim.impact_points(rows, settings=integration.REFERENCE_INTEGRATOR,
                                  workers=1)["impact"]
    assert np.max(np.hypot(*(out[:, :2] - reference).T)) < ONE_MILLIMETRE + REFERENCE_GAP_M


def test_climbing_path_is_refused():
    # A shallow, super-orbital entry over the sphere climbs out: the ascent measure must
    # flag it, as rvcomp does.
    case = rvcomp.paper_case().with_entry(flight_path_angle=1 * DEG, speed=8500.0)
    sphere = Earth("spherical")
    with pytest.raises(RuntimeError, match="descend"):
        fl.floor_impact(case, earth=sphere)
    with pytest.raises(rvcomp.errors.SolverError):
        sim.impact_point(case, sphere)
