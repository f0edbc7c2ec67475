"""Fuzzed case files: every bad input is rejected with a CaseError naming the field.

Hypothesis mutates the paper's case file: values replaced by junk of every
type (wrong units, wrong types, NaN and infinities, extreme magnitudes),
keys deleted or added, and the TOML text itself corrupted. Loading must
either succeed (the mutation was still a valid case) or raise a
:class:`~rvcomp.errors.CaseError` whose field names the culprit; the CLI must
exit with status 2 and print no traceback. Valid mutants are simulated
through the CLI and must end with status 0, 1 (a solver error) or 2.
"""

import contextlib
import io

import tomli_w
import tomllib
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rvcomp.case import case_from_dict, loads_case, paper_case_path
from rvcomp.cli import main
from rvcomp.errors import CaseError

from .conftest import examples, record_bad_input

PAPER_TEXT = paper_case_path().read_text()
PAPER = tomllib.loads(PAPER_TEXT)
FIELDS = [(section, key) for section, table in PAPER.items() for key in table]

junk_values = st.one_of(
    st.text(max_size=12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-10**30, max_value=10**30),
    st.booleans(),
    st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
    st.sampled_from(["nan kg", "inf ft", "-inf m/s", "1e400 m", "3 kg", "20 parsecs",
                     "2 Hz", "0 slug", "-1 deg", "90 deg", "1e-300 ft", "1e300 slug*ft**2",
                     "5 m/s**2", "rev/s", "", "   ", "1 / rad / rad", "NaN"]),
    st.floats(min_value=-1e6, max_value=1e6).map(lambda x: f"{x} " + "ft"),
)

FUZZ = settings(max_examples=examples(150), deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def _check_rejection(load):
    """Run a loader; return the CaseError or None if the input was valid."""
    try:
        load()
    except CaseError as exc:
        record_bad_input(bool(exc.field and str(exc)))
        assert exc.field and str(exc)
        return exc
    except Exception:
        record_bad_input(False)
        raise
    return None


def _cli_status(path):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(["simulate", str(path), "--json"])
    return status, err.getvalue()


@FUZZ
@given(st.sampled_from(FIELDS), junk_values)
def test_replaced_value_is_rejected_naming_the_field(field, value):
    section, key = field
    data = {s: dict(t) for s, t in PAPER.items()}
    data[section][key] = value
    exc = _check_rejection(lambda: case_from_dict(data, source="fuzz.toml"))
    if exc is not None:
        assert exc.field.startswith(f"{section}.") or exc.field in (section, "entry.altitude",
                                                                      "simulation.stop_altitude")


@FUZZ
@given(st.sampled_from(FIELDS))
def test_missing_required_key_is_named(field):
    section, key = field
    data = {s: dict(t) for s, t in PAPER.items()}
    del data[section][key]
    exc = _check_rejection(lambda: case_from_dict(data))
    if exc is not None:
        assert key in exc.field


@FUZZ
@given(st.sampled_from(sorted(PAPER)), st.text(min_size=1, max_size=10))
def test_unknown_key_is_named(section, key):
    data = {s: dict(t) for s, t in PAPER.items()}
    if key in data[section]:
        return
    data[section][key] = "1 m"
    exc = _check_rejection(lambda: case_from_dict(data))
    assert exc is not None and exc.field == f"{section}.{key}"


@FUZZ
@given(st.integers(0, len(PAPER_TEXT)), st.text(min_size=1, max_size=6))
def test_corrupted_toml_never_crashes(position, noise):
    text = PAPER_TEXT[:position] + noise + PAPER_TEXT[position:]
    _check_rejection(lambda: loads_case(text, source="fuzz.toml"))


@settings(max_examples=examples(40), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(FIELDS), junk_values)
def test_cli_exits_cleanly_on_any_mutant(tmp_path_factory, field, value):
    section, key = field
    data = {s: dict(t) for s, t in PAPER.items()}
    data[section][key] = value
    try:
        text = tomli_w.dumps(data)
    except (TypeError, ValueError):
        return  # not representable in TOML (e.g. NaN keys); covered by the loaders above
    path = tmp_path_factory.mktemp("fuzz") / "case.toml"
    path.write_text(text)
    status, err = _cli_status(path)
    if status == 2:
        record_bad_input(err.startswith("rvcomp: error: ") and err.count("\n") == 1)
        assert err.startswith("rvcomp: error: ") and err.count("\n") == 1
    assert status in (0, 1, 2)
    assert "Traceback" not in err


# --- the sections of real vehicles on the real Earth: wgs84, Mach tables, winds ---------------

GEODETIC_TEXT = PAPER_TEXT.replace(
    'misalignment_orientation = "0 deg"',
    'misalignment_orientation = "0 deg"\nlatitude = "28.5 deg"\nlongitude = "-80.6 deg"\n'
    'azimuth = "90 deg"') + """
[targeting]
earth = "wgs84"
gravity = "j2"
earth_rotation = true
target_latitude = "28.5 deg"
target_longitude = "-78.99 deg"

[aerodynamics]
mach = [2, 5, 12, 20, 30]
axial_force_coefficient = [0.16, 0.13, 0.11, 0.102, 0.1]
normal_force_slope = [1.62, 1.75, 1.86, 1.9, 1.9]
static_margin = ["0.14 ft", "0.165 ft", "0.19 ft", "0.2 ft", "0.2 ft"]

[wind]
altitude = ["0 km", "10 km", "20 km"]
east = ["5 m/s", "30 m/s", "0 m/s"]
north = ["0 m/s", "-5 m/s", "0 m/s"]
"""
GEODETIC = tomllib.loads(GEODETIC_TEXT)
GEODETIC_FIELDS = [(section, key) for section, table in GEODETIC.items() for key in table]
TABLE_ENTRIES = [(section, key, i) for section in ("aerodynamics", "wind")
                 for key, values in GEODETIC[section].items() for i in range(len(values))]
#: Fields a bad value elsewhere can make the culprit: the cross-section checks.
CROSS_SECTION = ("entry.latitude", "entry.longitude", "entry.azimuth", "wind.east",
                 "atmosphere.temperature", "entry.altitude", "simulation.stop_altitude")


def _geodetic_data():
    return {s: dict(t) for s, t in GEODETIC.items()}


def test_the_geodetic_base_case_is_valid():
    case = case_from_dict(_geodetic_data())
    assert case.earth_model == "wgs84" and case.aerodynamics and case.wind


@FUZZ
@given(st.sampled_from(GEODETIC_FIELDS), junk_values)
def test_replaced_geodetic_value_is_rejected_naming_the_field(field, value):
    section, key = field
    data = _geodetic_data()
    data[section][key] = value
    exc = _check_rejection(lambda: case_from_dict(data, source="fuzz.toml"))
    if exc is not None:
        assert exc.field.startswith(f"{section}.") or exc.field in (section, *CROSS_SECTION)


@FUZZ
@given(st.sampled_from(TABLE_ENTRIES), junk_values)
def test_replaced_table_entry_is_rejected_naming_the_field_and_row(entry, value):
    section, key, row = entry
    data = _geodetic_data()
    data[section][key] = list(data[section][key])
    data[section][key][row] = value
    exc = _check_rejection(lambda: case_from_dict(data, source="fuzz.toml"))
    if exc is not None:
        # The entry itself, or (when it breaks the order) the row after or before it.
        named = {f"{section}.{key}[{r}]" for r in (row - 1, row, row + 1)}
        assert exc.field in named | {f"{section}.{key}"}, exc


@FUZZ
@given(st.sampled_from(GEODETIC_FIELDS))
def test_missing_geodetic_key_is_named(field):
    section, key = field
    data = _geodetic_data()
    del data[section][key]
    exc = _check_rejection(lambda: case_from_dict(data))
    if exc is not None:
        # The key itself, or another key of its section that the default makes wrong
        # (targeting.gravity once earth falls back to "flat"), or a cross-section check.
        assert (key in exc.field or exc.field.startswith(f"{section}.")
                or exc.field in (section, *CROSS_SECTION)), exc


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(GEODETIC_FIELDS), junk_values)
def test_cli_exits_cleanly_on_any_geodetic_mutant(tmp_path_factory, field, value):
    section, key = field
    data = _geodetic_data()
    data[section][key] = value
    try:
        text = tomli_w.dumps(data)
    except (TypeError, ValueError):
        return
    path = tmp_path_factory.mktemp("fuzz") / "case.toml"
    path.write_text(text)
    status, err = _cli_status(path)
    if status == 2:
        record_bad_input(err.startswith("rvcomp: error: ") and err.count("\n") == 1)
        assert err.startswith("rvcomp: error: ") and err.count("\n") == 1
    assert status in (0, 1, 2)
    assert "Traceback" not in err
