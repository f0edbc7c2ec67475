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
