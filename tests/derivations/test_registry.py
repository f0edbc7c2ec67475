"""The registry: every derivation of the paper, in its order, each verified, each misprint found."""

import pytest

from rvcomp import derivations as D

#: The paper's order, written out: the registry (and ``rvcomp verify``) must keep it.
PAPER_ORDER = (
    "eq6_first_integral", "eq8_quasi_steady_precession", "eq9_angle_of_attack",
    "eq10_11_small_angle", "eq13_xi_rate", "eq14_lift", "eq15_17_transverse_velocity",
    "eq18_precession_slope", "eq19_20_precession_angle", "eq23_dispersion_velocity",
    "eq24_26_lift_curve", "appendix_a_real_part", "appendix_a_inflection_points",
    "appendix_a_first_average", "appendix_a_large_k", "appendix_b_change_of_variable",
    "appendix_b_damping", "eq27_31_cross_range",
)

#: The printed-paper discrepancies the derivations must find, by derivation.
EXPECTED_DISCREPANCIES = {
    "eq18_precession_slope": {"Eq. 18"},
    "appendix_a_inflection_points": {"Eq. A10"},
    "appendix_a_first_average": {"Eq. A11"},
    "appendix_b_damping": {"Eq. B3"},
    "eq27_31_cross_range": {"Eq. 28", "Eq. 30", "Eq. 31"},
}


def test_registry_is_in_the_papers_order_and_covers_the_issue():
    assert D.derivation_names() == PAPER_ORDER
    covered = {eq for name in PAPER_ORDER for eq in D.DERIVATIONS[name].equations}
    required = {f"Eq. {n}" for n in (3, 6, 7, 8, 9, 10, 11, 13, 14, 15, 17, 18, 19, 20, 23, 27,
                                      28, 29, 30, 31)}
    required |= {f"Eq. A{n}" for n in (1, 3, 5, 6, 9, 10, 12, 13, 14, 15)}
    required |= {"Eq. B3", "Eq. B4", "Eq. B5", "Eq. B6"}
    assert required <= covered
    for name in PAPER_ORDER:
        assert D.DERIVATIONS[name].__doc__, name
        assert getattr(D, "derive_" + name) is D.DERIVATIONS[name]


@pytest.mark.parametrize("name", PAPER_ORDER)
def test_every_derivation_is_verified(derivation_results, name):
    result = derivation_results[name]
    failed = [f"{c.text}: {c.detail}" for c in result.failed_checks]
    assert result.verified, failed
    kinds = {c.kind for c in result.checks}
    # Re-derived symbolically and checked numerically against an independent computation.
    assert kinds == {"symbolic", "numeric"}, kinds
    assert result.steps


@pytest.mark.parametrize("name", PAPER_ORDER)
def test_discrepancies_found_where_expected_and_only_there(derivation_results, name):
    found = {d.equation for d in derivation_results[name].discrepancies}
    assert found == EXPECTED_DISCREPANCIES.get(name, set())
    for d in derivation_results[name].discrepancies:
        assert d.correct == "derived" and d.reason and d.summary
        assert d.printed is not None and d.derived is not None


def test_paper_numbers_reproduced_in_the_checks(derivation_results):
    """The paper's −2.90, −2.75 ft/s, Ḡ = −2.0 and −1.78 are compared, not just printed."""
    texts = {c.text: c for r in derivation_results.values() for c in r.checks}
    for needle in ("−2.90 ft/s", "−2.75 ft/s", "paper's −2.0", "paper's −1.78", "Table 1"):
        hits = [c for t, c in texts.items() if needle in t]
        assert hits and all(c.passed for c in hits), needle


def test_a_derivation_that_raises_is_reported_failed(monkeypatch):
    def broken():
        """Broken on purpose."""
        raise ZeroDivisionError("boom")
    broken.equations = ("Eq. 0",)
    monkeypatch.setitem(D.DERIVATIONS, "broken", broken)
    result = D.run_derivation("broken")
    assert not result.verified and result.title == "Broken on purpose."
    assert "ZeroDivisionError: boom" in result.checks[0].detail
    assert [r.name for r in D.verify_all(["broken"])] == ["broken"]
    with pytest.raises(KeyError, match="eq6_first_integral"):
        D.run_derivation("no_such_derivation")
