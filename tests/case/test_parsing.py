import math

import pytest

import rvcomp
from rvcomp.case import case_from_dict, loads_case, paper_case_path
from rvcomp.errors import CaseError

PAPER = paper_case_path().read_text()


def test_paper_case_in_si(paper_case):
    v, e = paper_case.vehicle, paper_case.entry
    assert v.mass == pytest.approx(127.0107, rel=1e-6)
    assert v.roll_inertia == pytest.approx(1.15 * 14.593902937 * 0.09290304)
    assert v.static_margin == pytest.approx(0.06096)
    assert e.altitude == pytest.approx(91440.0)
    assert e.speed == pytest.approx(7010.4)
    assert e.flight_path_angle == pytest.approx(math.radians(30))
    assert e.roll_rate == pytest.approx(4 * math.pi)
    assert e.angle_of_attack == pytest.approx(math.radians(20))
    assert e.motion == "zero-coning"
    assert paper_case.units["entry.speed"] == "kft/s"


def test_load_case_reads_a_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(PAPER.replace('"20 deg"', '"5 deg"'))
    case = rvcomp.load_case(path)
    assert case.entry.angle_of_attack == pytest.approx(math.radians(5))
    assert case.name == "c"


def _replace(old, new):
    assert old in PAPER
    return PAPER.replace(old, new)


@pytest.mark.parametrize("text, field", [
    (_replace('mass = "8.703 slug"', 'mass = "-8.703 slug"'), "vehicle.mass"),
    (_replace('mass = "8.703 slug"', 'mass = "8.703 m"'), "vehicle.mass"),
    (_replace('roll_inertia = "1.15 slug*ft**2"', 'roll_inertia = "31 slug*ft**2"'),
     "vehicle.roll_inertia"),
    (_replace('static_margin = "0.2 ft"', 'static_margin = "-0.2 ft"'), "vehicle.static_margin"),
    (_replace('angle_of_attack = "20 deg"', 'angle_of_attack = "95 deg"'),
     "entry.angle_of_attack"),
    (_replace('angle_of_attack = "20 deg"', 'angle_of_attack = "-1 deg"'),
     "entry.angle_of_attack"),
    (_replace('flight_path_angle = "30 deg"', 'flight_path_angle = "0 deg"'),
     "entry.flight_path_angle"),
    (_replace('flight_path_angle = "30 deg"', 'flight_path_angle = "91 deg"'),
     "entry.flight_path_angle"),
    (_replace('altitude = "300 kft"', 'altitude = "900 km"'), "entry.altitude"),
    (_replace('motion = "zero-coning"', 'motion = "wobbly"'), "entry.motion"),
    (_replace('speed = "23 kft/s"', 'sped = "23 kft/s"'), "entry.sped"),
    (_replace('[atmosphere]\nmodel = "us76"', '[atmosphere]\nmodel = "mars"'),
     "atmosphere.model"),
    (_replace('[simulation]', '[simulatoin]'), "simulatoin"),
    (_replace('speed = "23 kft/s"\n', ''), "entry.speed"),
    (_replace('roll_rate = "2 rev/s"', 'roll_rate = "2 Hz"'), "entry.roll_rate"),
    (_replace('stop_altitude = "100 kft"', 'stop_altitude = "400 kft"'),
     "simulation.stop_altitude"),
    (_replace('motion = "zero-coning"', 'motion = "zero-coning"\npitch_rate = "1 deg/s"'),
     "entry.pitch_rate"),
    ("[vehicle\nmass=", "(toml)"),
])
def test_bad_case_names_the_field(text, field):
    with pytest.raises(CaseError) as info:
        loads_case(text, source="bad.toml")
    assert info.value.field == field
    assert str(info.value).startswith("bad.toml: ")


def test_missing_file_is_a_case_error(tmp_path):
    with pytest.raises(CaseError, match="no such case file"):
        rvcomp.load_case(tmp_path / "nope.toml")


def test_exponential_atmosphere_section():
    case = loads_case(_replace(
        '[atmosphere]\nmodel = "us76"',
        '[atmosphere]\nmodel = "exponential"\ndensity = "2.6e-6 kg/m**3"\n'
        'scale_height = "20 kft"\nreference_altitude = "300 kft"'))
    assert case.atmosphere.scale_height_m == pytest.approx(6096.0)
    assert case.atmosphere.density(91440.0) == pytest.approx(2.6e-6)


def test_rates_motion_takes_rates():
    case = loads_case(_replace('motion = "zero-coning"',
                               'motion = "rates"\npitch_rate = "0 deg/s"\n'
                               'precession_rate = "10 deg/s"'))
    assert case.entry.precession_rate == pytest.approx(math.radians(10))


def test_case_from_dict_requires_sections():
    with pytest.raises(CaseError, match=r"\[vehicle\]"):
        case_from_dict({"entry": {}})


def test_with_entry_revalidates(paper_case):
    with pytest.raises(CaseError, match="entry.speed"):
        paper_case.with_entry(speed=-1.0)


@pytest.mark.parametrize("given, missing", [
    ('pitch_rate = "0.1 rad/s"\n', "entry.precession_rate"),
    ('precession_rate = "0.1 rad/s"\n', "entry.pitch_rate"),
    ("", "entry.pitch_rate"),
])
def test_motion_rates_requires_both_rates(given, missing):
    text = paper_case_path().read_text().replace('motion = "zero-coning"',
                                                 'motion = "rates"\n' + given)
    with pytest.raises(CaseError) as info:
        loads_case(text)
    assert info.value.field == missing and "required" in str(info.value)
