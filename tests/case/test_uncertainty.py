"""The [uncertainty] section: distributions parsed in SI, every bad key named."""

import math

import pytest

from rvcomp.case import loads_case, paper_case_path
from rvcomp.case.uncertainty import parse_uncertainty_section
from rvcomp.errors import CaseError

from ..conftest import FT

PAPER = paper_case_path().read_text()


def test_uncertainty_section_is_parsed_in_si():
    case = loads_case(PAPER + """
[uncertainty]
seed = 7
samples = 12
angle_of_attack = {dist = "rayleigh", scale = "3 deg"}
misalignment_orientation = {dist = "uniform", low = "0 deg", high = "360 deg"}
""")
    u = case.sections["uncertainty"]
    assert u.seed == 7 and u.samples == 12
    assert u.fields == ("entry.angle_of_attack", "entry.misalignment_orientation")
    by_field = {d.field: d for d in u.distributions}
    assert by_field["entry.angle_of_attack"].kind == "rayleigh"
    assert by_field["entry.angle_of_attack"].parameters["scale"] == pytest.approx(math.radians(3))
    assert by_field["entry.misalignment_orientation"].parameters["high"] == pytest.approx(
        2 * math.pi)


def test_every_distribution_and_dotted_names():
    u = parse_uncertainty_section({
        "vehicle.static_margin": {"dist": "normal", "std": "0.01 ft"},
        "speed": {"dist": "normal", "mean": "23 kft/s", "std": "10 ft/s"},
        "density_scale": {"dist": "lognormal", "sigma": 0.1},
    })
    kinds = {d.field: d.kind for d in u.distributions}
    assert kinds == {"vehicle.static_margin": "normal", "entry.speed": "normal",
                     "atmosphere.density_scale": "lognormal"}
    assert u.distributions[0].parameters["std"] == pytest.approx(0.01 * FT)
    assert u.distributions[1].parameters == pytest.approx({"mean": 23e3 * FT, "std": 10 * FT})
    assert u.distributions[2].parameters == {"sigma": 0.1}
    assert u.seed is None and u.samples is None


@pytest.mark.parametrize("section, field", [
    ({"angle_of_attack": {"dist": "cauchy", "scale": "1 deg"}},
     "uncertainty.angle_of_attack.dist"),
    ({"angle_of_attack": {"dist": "rayleigh"}}, "uncertainty.angle_of_attack.scale"),
    ({"angle_of_attack": {"dist": "rayleigh", "scale": "3 m"}},
     "uncertainty.angle_of_attack.scale"),
    ({"angle_of_attack": {"dist": "rayleigh", "scale": "-3 deg"}},
     "uncertainty.angle_of_attack.scale"),
    ({"angle_of_attack": {"dist": "normal", "std": "1 deg", "sigma": 1}},
     "uncertainty.angle_of_attack.sigma"),
    ({"misalignment_orientation": {"dist": "uniform", "low": "10 deg", "high": "0 deg"}},
     "uncertainty.misalignment_orientation.high"),
    ({"density_scale": {"dist": "lognormal", "sigma": 0.1, "median": 0}},
     "uncertainty.density_scale.median"),
    ({"wingspan": {"dist": "normal", "std": "1 m"}}, "uncertainty.wingspan"),
    ({"angle_of_attack": "3 deg"}, "uncertainty.angle_of_attack"),
    ({"seed": -1}, "uncertainty.seed"),
    ({"seed": True}, "uncertainty.seed"),
    ({"samples": 0}, "uncertainty.samples"),
    ({"roll_rate": {"dist": "normal", "std": "0.1 rev/s"},
      "entry.roll_rate": {"dist": "normal", "std": "0.2 rev/s"}}, "uncertainty.entry.roll_rate"),
])
def test_bad_uncertainty_names_the_field(section, field):
    with pytest.raises(CaseError) as info:
        parse_uncertainty_section(section, "case.toml")
    assert info.value.field == field


def test_bad_uncertainty_in_a_case_file_is_a_case_error():
    with pytest.raises(CaseError, match="uncertainty.angle_of_attack.dist"):
        loads_case(PAPER + '[uncertainty]\nangle_of_attack = {dist = "gauss"}\n', source="c.toml")


def test_the_section_is_not_a_table():
    with pytest.raises(CaseError, match="TOML table"):
        parse_uncertainty_section(["angle_of_attack"])
