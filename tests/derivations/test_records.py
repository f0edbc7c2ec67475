"""The records a derivation writes into, and what they serialise to: checks that can fail."""

import json

import sympy as sp

from rvcomp.derivations import DerivationRecord, DerivationResult
from rvcomp.derivations.records import derivation
from rvcomp.io import dumps_json

x = sp.Symbol("x", positive=True)


def test_a_wrong_identity_fails():
    record = DerivationRecord("t", "t", ("Eq. 0",))
    assert not record.identity("x is not x + 1", x - (x + 1))
    assert record.identity("x is x", x - x)
    result = record.result()
    assert not result.verified and len(result.failed_checks) == 1
    assert result.failed_checks[0].detail == "residual -1"


def test_an_identity_needs_its_simplifier():
    record = DerivationRecord("t", "t", ())
    residual = sp.sin(x)**2 + sp.cos(x)**2 - 1
    assert not record.identity("expand alone does not see it", residual)
    assert record.identity("trigsimp does", residual, sp.trigsimp)


def test_a_numeric_mismatch_or_nan_fails():
    record = DerivationRecord("t", "t", ())
    assert not record.close("off", [1.0, 2.0], [1.0, 2.1], rtol=1e-3)
    assert not record.close("nan", [float("nan")], [1.0], atol=1.0)
    assert record.close("on", [1.0, 2.0], [1.0, 2.0 + 1e-12], rtol=1e-9)
    assert record.close("per-element atol", [1.0, 2.5], [1.0, 2.0], atol=[0.0, 0.6])
    assert not record.close("per-element atol, too tight", [1.0, 2.5], [1.0, 2.0],
                            atol=[0.6, 0.0])
    assert not DerivationResult("t", "t", (), (), ()).verified  # no check is not verified


def test_the_decorator_records_steps_in_order_and_times_the_run():
    @derivation("sample", "x² − 1 factored", ("Eq. 0",))
    def derive_sample(r):
        """A sample derivation."""
        factored = r.step("factor", sp.factor(x**2 - 1))
        r.identity("(x − 1)(x + 1) = x² − 1", factored - (x**2 - 1))
        r.note("a note")

    assert derive_sample.derivation_name == "sample" and derive_sample.equations == ("Eq. 0",)
    assert derive_sample.__doc__ == "A sample derivation."
    result = derive_sample()
    assert [s.text for s in result.steps] == ["factor"]
    assert result.steps[0].expression == (x - 1) * (x + 1)
    assert result.verified and result.notes == ("a note",) and result.elapsed > 0


def test_results_serialise_to_json(derivation_results):
    data = json.loads(dumps_json([r.to_dict() for r in derivation_results.values()]))
    assert {"name", "equations", "verified", "discrepancy", "checks", "notes"} <= set(data[0])
    by_name = {d["name"]: d for d in data}
    assert by_name["eq6_first_integral"]["discrepancy"] is None
    eq28 = by_name["eq27_31_cross_range"]["discrepancy"][0]
    assert eq28["equation"] == "Eq. 28" and "2*I*p_r**2" in eq28["derived"]
    # A discrepancy whose derived form is a tuple serialises each member.
    (eq18,) = by_name["eq18_precession_slope"]["discrepancy"]
    assert eq18["derived"].count("K*x") == 2
