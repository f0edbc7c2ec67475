"""Sweeps: the grid, row by row against rvcomp.simulate, beside the paper's numbers."""

import math
import re
import warnings

import numpy as np
import pytest

import rvcomp
from rvcomp import studies
from rvcomp.errors import CaseError
from rvcomp.studies.sweep import CLOSED_FORM_COLUMNS

from ..conftest import FT


def test_parse_sweep_parameter():
    name, values = studies.parse_sweep_parameter("roll_rate=1:4 rev/s:4")
    assert name == "entry.roll_rate"
    np.testing.assert_allclose(values, 2 * math.pi * np.array([1, 2, 3, 4]))
    name, values = studies.parse_sweep_parameter("vehicle.static_margin=0.1 ft:0.3 ft:3")
    np.testing.assert_allclose(values, FT * np.array([0.1, 0.2, 0.3]))
    for bad in ("roll_rate", "roll_rate=1:2", "roll_rate=1:2 rev/s:x", "roll_rate=1 m:2 m:3",
                "wingspan=1:2:3", "roll_rate=1:2 rev/s:0", "roll_rate=1:2 rev/s:1"):
        with pytest.raises(CaseError, match="--param"):
            studies.parse_sweep_parameter(bad)


def test_parse_quantity_range():
    assert studies.parse_quantity_range("0.25:4 rev/s", "angular_rate", "--bounds") == \
        pytest.approx((0.5 * math.pi, 8 * math.pi))
    assert studies.parse_quantity_range("1 kft:2 km", "length", "--window") == \
        pytest.approx((1000 * FT, 2000.0))
    for bad in ("4:1 rev/s", "1 rev/s", "1:", "a:b"):
        with pytest.raises(CaseError, match="--bounds"):
            studies.parse_quantity_range(bad, "angular_rate", "--bounds")


def test_the_grid_of_two_fields():
    grid = studies.sweep_grid({"a": [1.0, 2.0], "b": [10.0, 20.0, 30.0]})
    assert list(grid.index) == list(range(6)) and grid.index.name == "point"
    assert list(zip(grid["a"], grid["b"], strict=True)) == [
        (1, 10), (1, 20), (1, 30), (2, 10), (2, 20), (2, 30)]
    with pytest.raises(CaseError, match="one or two"):
        studies.sweep_grid({"a": [1.0], "b": [1.0], "c": [1.0]})


@pytest.fixture(scope="module")
def roll_rate_sweep(paper_case):
    rates = 2 * math.pi * np.array([1.0, 2.0, 4.0])
    return rates, studies.sweep(paper_case, {"roll_rate": rates}, progress=False)


def test_sweep_matches_simulate_row_by_row(paper_case, roll_rate_sweep):
    rates, table = roll_rate_sweep
    assert list(table.index) == [0, 1, 2]
    for point, rate in enumerate(rates):
        case = paper_case.with_entry(roll_rate=rate)
        r = rvcomp.simulate(case)
        row = table.loc[point]
        # The batched integration is the single one of rvcomp.simulate.
        assert row["v_bar_m_s"] == pytest.approx(r.dispersion_velocity.real, abs=1e-12)
        assert row["w_bar_m_s"] == pytest.approx(r.dispersion_velocity.imag, abs=1e-12)
        # The exact quarter-cycle altitude, from the simulated ψ on its own.
        turned = np.abs(r.psi - r.psi[0])
        j = int(np.argmax(turned >= math.pi / 2))
        assert r.altitude[j] <= row["deflection_altitude_m"] <= r.altitude[j - 1]
        # Eq. 23 by hand: V̄− = −I_x p θ_0 / (m x_st).
        v, e = case.vehicle, case.entry
        assert row["eq23_m_s"] == pytest.approx(
            -v.roll_inertia * rate * e.angle_of_attack / (v.mass * v.static_margin), rel=1e-12)


def test_sweep_beside_the_papers_numbers(roll_rate_sweep):
    _, table = roll_rate_sweep
    paper = table.loc[1]
    # Printed: Eq. 23 -2.90 ft/s, the exact mean -2.60 ft/s (Fig. 7), K = 1.68 (to the
    # printed digits; measured -2.898, -2.599, 1.684).
    assert paper["eq23_m_s"] / FT == pytest.approx(-2.90, abs=0.005)
    assert paper["v_bar_m_s"] / FT == pytest.approx(-2.60, abs=0.01)
    assert paper["K"] == pytest.approx(1.68, abs=0.005)
    # Eq. 30's h_1 above the exact quarter-cycle altitude: measured 2.37 kft.
    assert 0 < paper["eq30_deflection_altitude_m"] - paper["deflection_altitude_m"] < 2.6e3 * FT
    # V̄ grows about linearly with p (Eq. 23: 4 times from 1 to 4 rev/s); measured 3.83.
    assert table["v_bar_m_s"].iloc[2] / table["v_bar_m_s"].iloc[0] == pytest.approx(4, rel=0.05)


def test_eq27_is_the_signed_crossrange_compensate_prints(roll_rate_sweep, paper_case):
    _, table = roll_rate_sweep
    paper = table.loc[1]
    # Eq. 27 by hand, CR = V̄− h_1 / (u sin γ), with the table's Eq. 23 and Eq. 30.
    e = paper_case.entry
    assert paper["eq27_crossrange_m"] == pytest.approx(
        paper["eq23_m_s"] * paper["eq30_deflection_altitude_m"]
        / (e.speed * math.sin(e.flight_path_angle)), rel=1e-12)
    assert paper["eq27_downrange_m"] == 0
    # The magnitudes are named as magnitudes; the signed components carry the sign.
    assert "miss_m" not in table and "closed_form_miss_m" not in table
    assert paper["miss_magnitude_m"] == pytest.approx(
        math.hypot(paper["miss_downrange_m"], paper["miss_crossrange_m"]), rel=1e-12)
    # rvcomp compensate prints the closed form crossrange -60.47 ft = -18.43 m.
    assert paper["eq27_crossrange_m"] == pytest.approx(-60.47 * FT, abs=0.005 * FT)
    # The plane ψ_0 = 0 of the paper's case: the closed-form miss is all crossrange.
    assert paper["closed_form_miss_crossrange_m"] == pytest.approx(paper["eq27_crossrange_m"],
                                                                   rel=1e-12)
    # The 3-D trajectory's crossrange: 5.7 % below the closed form (measured), the same sign.
    assert paper["miss_crossrange_m"] == pytest.approx(paper["eq27_crossrange_m"], rel=0.07)


@pytest.mark.parametrize("roll_rev_s", [2.0, -2.0])
def test_eq27_components_carry_the_sign_compensate_prints(paper_case, roll_rev_s):
    # The sweep's Eq. 27 (closed_form_summary, through theory.cross_range) against the
    # closed form rvcomp compensate prints (targeting.compensate, through
    # theory.ground_miss.closed_form_miss), for planes psi0 whose signs differ: a sign
    # flip of either component, or a plane ignored, fails.
    from rvcomp import targeting

    case = paper_case.with_entry(roll_rate=2 * math.pi * roll_rev_s)
    orientations = np.radians([0.0, 90.0, 135.0, 180.0])
    table = studies.sweep(case, {"misalignment_orientation": orientations}, miss=False,
                          progress=False)
    for psi0, (_, row) in zip(orientations, table.iterrows(), strict=True):
        closed = targeting.compensate(case.with_entry(misalignment_orientation=psi0)).closed_form
        # The two paths agree to rounding (measured 4e-15 relative); 1e-9 m absolute for
        # the zero components.
        assert row["eq27_downrange_m"] == pytest.approx(closed.downrange, rel=1e-9, abs=1e-9)
        assert row["eq27_crossrange_m"] == pytest.approx(closed.crossrange, rel=1e-9, abs=1e-9)
    # The paper's plane, p > 0: to the left, -18.43 m (compensate: -60.47 ft).
    assert table["eq27_crossrange_m"].iloc[0] == pytest.approx(
        -60.47 * FT * np.sign(roll_rev_s), abs=0.005 * FT)


def test_v_bar_in_the_misalignment_plane_compares_with_eq23(paper_case):
    # Turning the plane by 180 deg turns the exact V-bar with it; turned back it keeps
    # the sign of Eq. 23 (measured equal to 1e-6 relative, the integration's tolerance).
    table = studies.sweep(paper_case, {"misalignment_orientation": [0.0, math.pi]},
                          miss=False, progress=False)
    assert np.sign(table["v_bar_m_s"].iloc[1]) == -np.sign(table["v_bar_m_s"].iloc[0])
    np.testing.assert_allclose(table["v_bar_in_plane_m_s"], table["v_bar_m_s"].iloc[0],
                               rtol=1e-5)
    assert (np.sign(table["v_bar_in_plane_m_s"]) == np.sign(table["eq23_m_s"])).all()


def test_two_parameter_sweep_is_the_full_grid(paper_case):
    table = studies.sweep(paper_case, {"roll_rate": [6.0, 12.0],
                                       "angle_of_attack": [0.05, 0.1, 0.2]}, miss=False,
                          progress=False)
    assert len(table) == 6 and "miss_magnitude_m" not in table
    assert sorted(zip(table["entry.roll_rate"], table["entry.angle_of_attack"],
                      strict=True)) == sorted((p, a) for p in (6.0, 12.0) for a in (0.05, 0.1, 0.2))
    # Eq. 23 is linear in θ_0 and the exact solution nearly so at these angles: measured
    # 1.973 for twice θ_0.
    small = table[(table["entry.roll_rate"] == 12.0)].set_index("entry.angle_of_attack")
    assert small.loc[0.2, "v_bar_m_s"] / small.loc[0.1, "v_bar_m_s"] == pytest.approx(2, rel=0.02)


def test_without_roll_the_closed_forms_are_not_given(paper_case):
    summary = studies.closed_form_summary(paper_case.with_entry(roll_rate=0.0))
    assert set(summary) == set(CLOSED_FORM_COLUMNS[:6])
    assert all(math.isnan(v) for v in summary.values())


def test_sweep_warns_once_per_assumption_naming_the_values(paper_case):
    # Roll rates 0, 0 and 2 rev/s: the two at 0 share one warning, naming both points.
    with pytest.warns(rvcomp.PhysicsWarning) as caught:
        table = studies.sweep(paper_case, {"roll_rate": [0.0, 0.0, 4 * math.pi]}, miss=True,
                              progress=False)
    no_roll = [str(w.message) for w in caught if "non-spinning" in str(w.message)]
    assert len(no_roll) == 1
    assert no_roll[0].startswith("sweep at entry.roll_rate = 0 rev/s; entry.roll_rate = 0 "
                                 "rev/s, 2 of 3 points: ")
    # The closed forms, Eq. 27 on the ground too, are not given without roll.
    assert table.loc[0, ["eq23_m_s", "K", "closed_form_miss_magnitude_m"]].isna().all()
    assert table.loc[2, ["eq23_m_s", "K", "closed_form_miss_magnitude_m"]].notna().all()


def test_sweep_warns_of_a_speed_that_is_not_hypersonic(paper_case):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        studies.sweep(paper_case, {"speed": [1000 * FT, 23e3 * FT]},
                      miss=False, progress=False)
    messages = [str(w.message) for w in caught if w.category is rvcomp.PhysicsWarning]
    # At 1 kft/s K is 43.7 as well: both assumptions are named, each once.
    assert any(re.match(r"^sweep at entry.speed = 1 kft/s, 1 of 2 points: entry.speed = .*not "
                        r"hypersonic", m) for m in messages), messages
    assert any("K = 43.7 is far outside" in m for m in messages), messages
    assert len(messages) == len(set(messages))


def test_sweep_rejects_a_bad_row(paper_case):
    with pytest.raises(CaseError, match="--param"):
        studies.sweep(paper_case, {"angle_of_attack": [0.1, 2.0]}, progress=False)
