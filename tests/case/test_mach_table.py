"""The monotone C¹ cubic of the Mach tables: against scipy, and its defining properties."""

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from rvcomp.case.mach_table import casadi_tables, evaluate_tables, pchip_slopes

MACH = np.array([2, 3, 5, 8, 12, 16, 20, 25, 30.0])
AXIAL = np.array([0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1])
SLOPE = np.array([1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9])


def _casadi(knots, columns):
    m = ca.SX.sym("m")
    slopes = [pchip_slopes(knots, c) for c in columns]
    return ca.Function("t", [m], casadi_tables(m, knots, columns, slopes)), slopes


def test_interior_slopes_are_scipy_pchip_and_the_end_slopes_zero():
    slopes = pchip_slopes(MACH, AXIAL)
    reference = PchipInterpolator(MACH, AXIAL).derivative()(MACH)
    np.testing.assert_allclose(slopes[1:-1], reference[1:-1], rtol=1e-14, atol=1e-17)
    assert slopes[0] == slopes[-1] == 0.0


def test_casadi_and_numpy_evaluate_one_interpolant_equal_to_scipy_inside():
    f, slopes = _casadi(MACH, [AXIAL, SLOPE])
    mach = np.linspace(0.0, 40.0, 4001)
    symbolic = np.array([np.asarray(v).ravel() for v in f(mach.reshape(1, -1))])
    numeric = evaluate_tables(mach, MACH, [AXIAL, SLOPE], slopes)
    # One cubic in two bases (truncated powers in CasADi, local powers in numpy): 1.9e-13
    # and 6.5e-13 measured for values of 0.1 and 1.9 (the ramps' rounding, 3e-13 relative);
    # 5e-12 relative leaves a margin of 10.
    np.testing.assert_allclose(symbolic, numeric, rtol=5e-12, atol=0)
    # Between the second and the last-but-one knot scipy's PCHIP is the same Hermite cubic
    # (the end slopes differ by design): 3e-16 measured.
    inside = (mach >= MACH[1]) & (mach <= MACH[-2])
    for row, values in zip(numeric, (AXIAL, SLOPE), strict=True):
        np.testing.assert_allclose(row[inside], PchipInterpolator(MACH, values)(mach[inside]),
                                   rtol=0, atol=1e-14)


def test_interpolant_hits_the_table_is_held_beyond_it_and_is_c1():
    f, _ = _casadi(MACH, [AXIAL])
    at_knots = np.asarray(f(MACH.reshape(1, -1))).ravel()
    # The truncated-power rounding: 4.8e-14 measured at the knots, 4e-14 held beyond.
    np.testing.assert_allclose(at_knots, AXIAL, rtol=5e-12, atol=0)
    assert float(f(0.5)) == AXIAL[0] and float(f(1e3)) == pytest.approx(AXIAL[-1], rel=5e-12)
    m = ca.SX.sym("m")
    derivative = ca.Function("d", [m], [ca.jacobian(f(m), m)])
    for knot in MACH:
        left, right = float(derivative(knot - 1e-9)), float(derivative(knot + 1e-9))
        # C¹: the derivative jumps by nothing at a knot (the second derivative's jump
        # times 2e-9 is all that is left: 6.9e-11 measured).
        assert abs(left - right) < 1e-9
    assert float(derivative(MACH[0] - 0.5)) == 0.0 and float(derivative(MACH[-1] + 0.5)) == 0.0


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.05, 5.0), min_size=2, max_size=12),
       st.lists(st.floats(-3.0, 3.0), min_size=12, max_size=12))
def test_interpolant_is_monotone_where_the_data_are_and_never_overshoots(steps, increments):
    knots = np.cumsum(steps)
    values = np.cumsum(np.abs(increments[:knots.size]))  # non-decreasing data
    slopes = pchip_slopes(knots, values)
    mach = np.linspace(knots[0] - 1, knots[-1] + 1, 2001)
    v = evaluate_tables(mach, knots, [values], [slopes])[0]
    assert np.all(np.diff(v) >= -1e-12 * max(1.0, np.max(np.abs(values))))
    assert np.min(v) >= values[0] - 1e-12 and np.max(v) <= values[-1] + 1e-12


# --- the 3-D trajectory with Mach tables, against an independent numpy model --------------

import tomllib  # noqa: E402

from rvcomp.case import case_from_dict, paper_case_path  # noqa: E402
from rvcomp.models.integration import IntegratorSettings  # noqa: E402
from rvcomp.simulation.trajectory import miss  # noqa: E402
from tests.reference.mach_reference import FlatReference  # noqa: E402

TIGHT = IntegratorSettings(method="bdf", rtol=1e-11, atol=1e-11)

#: The issue's example tables.
TABLES = {"mach": [2, 3, 5, 8, 12, 16, 20, 25, 30],
          "axial_force_coefficient": [0.16, 0.145, 0.13, 0.118, 0.11, 0.105, 0.102, 0.1, 0.1],
          "normal_force_slope": [1.62, 1.68, 1.75, 1.81, 1.86, 1.88, 1.9, 1.9, 1.9],
          "static_margin": ["0.14 ft", "0.15 ft", "0.165 ft", "0.18 ft", "0.19 ft", "0.195 ft",
                            "0.2 ft", "0.2 ft", "0.2 ft"]}


def table_case(tables=TABLES, **sections):
    data = tomllib.loads(paper_case_path().read_text())
    data["aerodynamics"] = tables
    data.update(sections)
    return case_from_dict(data)


@pytest.fixture(scope="module")
def mach_case():
    return table_case()


@pytest.mark.slow
def test_mach_table_trajectory_agrees_with_a_numpy_model(mach_case):
    reference = FlatReference(mach_case)
    nominal, _ = reference.impact(reference.entry_state(0.0, angle_of_attack=0.0))
    for psi in np.radians([0.0, 90.0]):
        impact, _ = reference.impact(reference.entry_state(psi))
        ours = miss(mach_case.with_entry(misalignment_orientation=psi), settings=TIGHT)
        # Nominal impact (152.7 km downrange) and the miss (17 to 27 m): 9.7e-7 m and
        # 8.3e-7 m measured; the 1 m and 1 % or 0.05 m, and 1e-4 m (margin 100).
        assert np.hypot(*(ours.nominal_impact - nominal)) < 1e-4
        gap = np.hypot(*(ours.vector - (impact - nominal)))
        assert gap < max(0.01 * np.hypot(*(impact - nominal)), 0.05) and gap < 1e-4


def test_the_tables_change_the_miss(paper_case, mach_case):
    # Below Mach 20 the tables' larger drag and smaller static margin act: measured, the
    # nominal impact moves 15 m up-range and the downrange miss grows by 9 % (-2.20 to
    # -2.40 m); the crossrange, made above Mach 20 where the tables are the constants,
    # stays within 0.01 %.
    plain, tabulated = miss(paper_case), miss(mach_case)
    assert tabulated.nominal_impact[0] - plain.nominal_impact[0] == pytest.approx(-15.4, abs=1)
    assert tabulated.vector[0] / plain.vector[0] == pytest.approx(1.093, abs=0.01)
    assert tabulated.vector[1] == pytest.approx(plain.vector[1], rel=1e-3)


def test_constant_tables_equal_to_the_vehicle_reproduce_it(paper_case):
    v = paper_case.vehicle
    constant = table_case({"mach": [2, 30],
                           "axial_force_coefficient": [v.axial_force_coefficient] * 2,
                           "normal_force_slope": [v.normal_force_slope] * 2,
                           "static_margin": [f"{v.static_margin} m"] * 2})
    for integrator in (None, TIGHT):
        kwargs = {} if integrator is None else {"settings": integrator}
        plain, tabulated = miss(paper_case, **kwargs), miss(constant, **kwargs)
        # The constant cubic is the constant exactly and the same steps follow: 0 measured.
        np.testing.assert_allclose(tabulated.vector, plain.vector, rtol=1e-9, atol=0)
        np.testing.assert_allclose(tabulated.nominal_impact, plain.nominal_impact, rtol=1e-9,
                                   atol=1e-9)
