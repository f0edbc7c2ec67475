"""Parameter matrices from the columns: bit for bit what one Case per row gives."""

import numpy as np
import pytest

from rvcomp import studies
from rvcomp.case import ExponentialAtmosphere
from rvcomp.case.fields import STUDY_FIELDS, nominal_value
from rvcomp.errors import CaseError
from rvcomp.models import trajectory
from rvcomp.models.earth import Earth
from rvcomp.studies import columns as cols

#: Relative spread of each field's sampled values about the nominal (all valid cases).
SPREAD = 0.05


def fields_of(case):
    """The study fields the case has (a flat-Earth case has no geodetic entry, tables, wind)."""
    names = []
    for name in STUDY_FIELDS:
        try:
            nominal_value(case, name)
        except CaseError:
            continue
        names.append(name)
    return names


def _columns(case, rows=40, seed=3):
    rng = np.random.default_rng(seed)
    table = {}
    for name in fields_of(case):
        nominal = nominal_value(case, name)
        if name == "entry.angle_of_attack":
            table[name] = rng.uniform(0.0, 1.2, rows)
        elif name == "entry.flight_path_angle":
            table[name] = rng.uniform(0.2, 1.5, rows)
        elif nominal == 0.0:
            table[name] = rng.normal(0.0, 0.1, rows)
        else:
            table[name] = nominal * (1 + SPREAD * rng.uniform(-1, 1, rows))
    return table


@pytest.mark.parametrize("earth", [Earth(), Earth("spherical")])
def test_every_field_from_its_column(paper_case, earth):
    table = _columns(paper_case)
    matrix = cols.parameter_matrix(paper_case, table, earth, 0.0)
    np.testing.assert_array_equal(matrix, cols.parameters_per_row(paper_case, table, earth, 0.0))
    # The pitch damping also sets the damping flag (zero or not): two parameters, so the
    # table above took one Case per row. Without it, every field sets its own row, and none
    # is silently left at the nominal value (the pitch and precession rates only enter with
    # motion = "rates").
    assert cols.parameter_rows(paper_case, table, earth, 0.0) is None
    del table["vehicle.pitch_damping_sum"]
    mapping = cols.parameter_rows(paper_case, table, earth, 0.0)
    silent = {n for n, (row, _) in mapping.items() if row is None}
    assert silent == {"entry.pitch_rate", "entry.precession_rate"}
    np.testing.assert_array_equal(cols.parameter_matrix(paper_case, table, earth, 0.0),
                                  cols.parameters_per_row(paper_case, table, earth, 0.0))


def test_an_exponential_atmospheres_density_scale_scales_its_reference_density(paper_case):
    case = paper_case.with_atmosphere(ExponentialAtmosphere(1.2, 7000.0))
    table = {"atmosphere.density_scale": np.array([0.8, 1.0, 1.3]),
             "entry.roll_rate": np.array([10.0, 12.0, 14.0])}
    matrix = cols.parameter_matrix(case, table, Earth(), 0.0)
    np.testing.assert_array_equal(matrix, cols.parameters_per_row(case, table, Earth(), 0.0))
    row, factor = cols.parameter_rows(case, table, Earth(), 0.0)["atmosphere.density_scale"]
    assert trajectory.TRAJECTORY_PARAMETERS[row] == "atmosphere_0" and factor == 1.2


def test_a_field_entering_two_parameters_falls_back_to_one_case_per_row(paper_case,
                                                                        monkeypatch):
    real = trajectory.trajectory_parameters

    def coupled(case, earth=Earth(), **kw):
        p = real(case, earth, **kw)
        p[trajectory.parameter_index("speed")] += case.vehicle.mass   # mass enters twice
        return p

    monkeypatch.setattr(trajectory, "trajectory_parameters", coupled)
    table = {"vehicle.mass": np.array([4.0, 5.0]), "entry.roll_rate": np.array([11.0, 12.0])}
    assert cols.parameter_rows(paper_case, table, Earth(), 0.0) is None
    np.testing.assert_array_equal(cols.parameter_matrix(paper_case, table, Earth(), 0.0),
                                  cols.parameters_per_row(paper_case, table, Earth(), 0.0))


def test_no_columns_is_the_nominal_case_repeated(paper_case):
    matrix = cols.parameter_matrix(paper_case, {}, Earth(), 0.0, count=3)
    assert matrix.shape == (len(trajectory.TRAJECTORY_PARAMETERS), 3)
    np.testing.assert_array_equal(matrix[:, 2], trajectory.trajectory_parameters(paper_case))


def test_the_monte_carlo_study_uses_the_columns(paper_case, monkeypatch):
    # A chunk of 64 samples builds its parameters from the columns: a handful of Cases
    # (the probes), not 2 x 64.
    built = []
    real = cols.apply_values
    monkeypatch.setattr(cols, "apply_values", lambda c, v: built.append(1) or real(c, v))
    study = studies.monte_carlo_study(paper_case)
    u = studies.parse_uncertainty_section({
        "angle_of_attack": {"dist": "rayleigh", "scale": "3 deg"},
        "misalignment_orientation": {"dist": "uniform", "low": "0 deg", "high": "360 deg"}})
    inputs = studies.draw_samples(paper_case, u, 64, 1)
    study._entries({c: inputs[c].to_numpy() for c in inputs.columns})
    assert len(built) <= 2 * 3
