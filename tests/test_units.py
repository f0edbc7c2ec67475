import math

import pytest

from rvcomp.errors import CaseError
from rvcomp.units import (
    Written,
    as_si,
    display_unit,
    parse_bounded,
    parse_quantity,
    range_text,
    registry,
)


@pytest.mark.parametrize("text, kind, expected", [
    ("23 kft/s", "speed", 7010.4),
    ("8.703 slug", "mass", 8.703 * 14.593902937),
    ("300 kft", "length", 91440.0),
    ("1.767 ft**2", "area", 1.767 * 0.09290304),
    ("15 slug*ft**2", "inertia", 15 * 14.593902937 * 0.09290304),
    ("2 rev/s", "angular_rate", 4 * math.pi),
    ("2 rps", "angular_rate", 4 * math.pi),
    ("120 rpm", "angular_rate", 4 * math.pi),
    ("720 deg/s", "angular_rate", 4 * math.pi),
    ("20 deg", "angle", math.radians(20)),
    ("1.9 / rad", "per_angle", 1.9),
    (1.9, "per_angle", 1.9),
    (0.1, "dimensionless", 0.1),
])
def test_parse_quantity_to_si(text, kind, expected):
    assert parse_quantity(text, kind, "f") == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("value, kind, fragment", [
    ("3 m", "speed", "wrong dimension"),
    ("2 Hz", "angular_rate", "ambiguous"),
    (5, "mass", "bare number"),
    ("abc", "mass", "not a quantity"),
    ("nan kg", "mass", "finite"),
    ("inf m", "length", "finite"),
    ("", "length", "expected a length"),
    ([1], "length", "expected a length"),
    (True, "dimensionless", "plain number"),
    ("3 m", "angle", "wrong dimension"),
])
def test_parse_quantity_rejects_with_field_and_value(value, kind, fragment):
    with pytest.raises(CaseError) as info:
        parse_quantity(value, kind, "entry.field", source="x.toml")
    message = str(info.value)
    assert "entry.field" in message and fragment in message and message.startswith("x.toml")


def test_display_unit_keeps_the_users_unit():
    assert display_unit("23 kft/s") == "kft/s"
    assert display_unit(0.1) is None


# --- range-checked parsing, quantities at the public boundary ---------------------------------


def test_parse_bounded_echoes_the_flag_and_the_text_with_degree_bounds():
    with pytest.raises(CaseError) as info:
        parse_bounded("95 deg", "angle", "--theta0", 0, 90, unit="deg", inclusive=(True, False))
    assert str(info.value) == '--theta0 = "95 deg": must be in [0, 90) deg'
    assert parse_bounded("45 deg", "angle", "--theta0", 0, 90, unit="deg") == \
        pytest.approx(math.pi / 4, rel=1e-15)


@pytest.mark.parametrize("value, expected", [
    # Radians are echoed as written but the bounds read in degrees, with the value beside them.
    ("1.7 rad", '--theta0 = "1.7 rad": must be in [0, 90) deg (1.7 rad is 97.4028 deg)'),
    ("-1 deg", '--theta0 = "-1 deg": must be in [0, 90) deg'),
    ("100 grad", '--theta0 = "100 grad": must be in [0, 100) grad'),
])
def test_parse_bounded_shows_bounds_in_the_users_unit(value, expected):
    with pytest.raises(CaseError) as info:
        parse_bounded(value, "angle", "--theta0", 0, 90, unit="deg", inclusive=(True, False))
    assert str(info.value) == expected


def test_parse_bounded_in_si_and_one_sided():
    with pytest.raises(CaseError, match=r'--max-residual = "-1 cm": must be > 0 cm$'):
        parse_bounded("-1 cm", "length", "--max-residual", 0.0, inclusive=(False, True))
    with pytest.raises(CaseError, match=r'--window = "700 kft": must be <= 656.168 kft$'):
        parse_bounded("700 kft", "length", "--window", maximum=200e3)


def test_range_text_forms():
    assert range_text("angle", "deg", 0.0, math.pi / 2, (False, True)) == "in (0, 90] deg"
    assert range_text("length", "kft", 0.0) == ">= 0 kft"
    assert range_text("dimensionless", "", maximum=1.0, inclusive=(True, False)) == "< 1"
    # 91440 m is 299.99999999999994 kft in floating point: the noise is not shown.
    assert range_text("length", "kft", maximum=91440.0) == "<= 300 kft"


def test_written_text_reads_between_double_quotes():
    assert repr(Written('8.703 slug')) == '"8.703 slug"'
    assert str(CaseError("vehicle.mass", Written("-8.703 slug"), "must be positive")) == \
        'vehicle.mass = "-8.703 slug": must be positive'


@pytest.mark.parametrize("value", ["2 rev/s", 4 * math.pi, "720 deg/s", "120 rpm"])
def test_as_si_reads_quantities_and_passes_si_numbers(value):
    assert as_si(value, "angular_rate", "roll_rate") == pytest.approx(4 * math.pi, rel=1e-15)
    assert as_si(registry().Quantity(2, "rev/s"), "angular_rate", "p") == \
        pytest.approx(4 * math.pi, rel=1e-15)
    assert as_si(None, "angle", "orientation") is None


def test_as_si_names_the_argument_and_checks_bounds():
    with pytest.raises(CaseError, match=r'^theta0 = "95 deg": must be in \[0, 90\) deg$'):
        as_si("95 deg", "angle", "theta0", 0, 90, unit="deg", inclusive=(True, False))
    with pytest.raises(CaseError, match=r"^theta0 = 1.7: must be in \[0, 90\) deg \(1.7 rad"):
        as_si(1.7, "angle", "theta0", 0, 90, unit="deg", inclusive=(True, False))
    with pytest.raises(CaseError, match=r'^heading = "3 m": wrong dimension'):
        as_si("3 m", "angle", "heading")


def test_public_functions_take_quantities(paper_case):
    from rvcomp.simulation.trajectory import impact_point
    from rvcomp.theory.ground_miss import closed_form_miss

    assert closed_form_miss(paper_case, "30 deg") == closed_form_miss(paper_case,
                                                                       math.radians(30))
    # 100 ft = 30.48 m exactly; the same inputs give the same impact to the last bit.
    assert impact_point(paper_case, heading="1 deg", impact_altitude="100 ft") == \
        impact_point(paper_case, heading=math.radians(1), impact_altitude=30.48)


@pytest.mark.parametrize("function", ["roll_rate_trade", "dispersion_sweep"])
def test_the_trade_refuses_a_bad_theta0_naming_it_as_written(paper_case, function):
    from rvcomp.studies import trade

    rates = ([10.0, 20.0],) if function == "dispersion_sweep" else ()
    arguments = (paper_case, "95 deg", "0.2 deg", *rates)
    with pytest.raises(CaseError, match=r'^theta0 = "95 deg": must be in \[0, 90\) deg$'):
        getattr(trade, function)(*arguments)


def test_theory_functions_take_quantities(paper_case):
    from rvcomp import theory

    assert theory.case_k_parameter(paper_case, "7 km") == \
        theory.case_k_parameter(paper_case, 7000.0)
    # 1e-6 slug/ft³ and 7 km, by hand: 1 slug/ft³ = (0.45359237 × 9.80665 / 0.3048) / 0.3048³.
    rho = 1e-6 * 0.45359237 * 9.80665 / 0.3048 / 0.3048**3
    assert theory.case_deflection_altitude(paper_case, "1e-6 slug/ft**3", "7 km") == \
        pytest.approx(theory.case_deflection_altitude(paper_case, rho, 7000.0), rel=1e-12)
    with pytest.raises(CaseError, match=r'^scale_height = "7 km/s": wrong dimension'):
        theory.case_k_parameter(paper_case, "7 km/s")
