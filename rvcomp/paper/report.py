"""The Markdown report of a :class:`~rvcomp.paper.reproduce.PaperReproduction`.

:func:`report_markdown` joins one section per part of the paper: its stated
numbers, Table 1 (saying which of its rows were fitted and which are
predictions), the reference density behind Table 1, the factor of Eq. 28,
Fig. 4, the average of G, and Figs. 7-8. Numbers are shown in the paper's
units (ft, kft, ft/s) whatever the case: every row compares with a number
the paper prints in them, so ``rvcomp paper`` has no ``--units``;
``paper.json`` holds them in SI. Each K printed is named by the scale height
it takes (:func:`_k_values`).
"""

from __future__ import annotations

import math
import pathlib

import numpy as np

from ..units import FOOT, KILOFOOT, convert
from .numbers import PAPER_DEFLECTION_LEAD, PAPER_K, PAPER_SCALE_HEIGHT, PAPER_TABLE1

__all__ = ["report_markdown"]

#: The Table 1 readings shown, in column order, with their column headings.
_TABLE1_COLUMNS = (("implied", "implied ρ_0"), ("us76", "US76 ρ_0"),
                   ("us76_printed", "US76 ρ_0, Eq. 28 printed"),
                   ("us76_atmosphere", "US76 inverted"))


def _fmt(value: float, digits: int = 4) -> str:
    if value is None or not math.isfinite(value):
        return "—"
    if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}g}"


def _q(value, unit_from, unit_to):
    return convert(value, unit_from, unit_to)


def _joined(values, template: str) -> str:
    return ", ".join(template.format(value) for value in values)


def _kft(value: float) -> float:
    return value / KILOFOOT


def _ft(value: float) -> float:
    return value / FOOT


def _deg(angle: float) -> str:
    """An angle [rad] in degrees with one decimal and its sign: the lead angle's form."""
    return f"{math.degrees(angle):+.1f}"


# --- the sections -----------------------------------------------------------------------


def _header(rep) -> list:
    return [
        f"# Platus's paper reproduced by rvcomp ({rep.case.name})",
        "",
        "Every number the paper states, with rvcomp's value and the difference "
        "(rvcomp − paper), in the paper's units. SI values are in `paper.json`.",
    ]


def _numbers_table(rep) -> list:
    lines = ["", "| quantity | paper | rvcomp | difference | unit | how rvcomp computed it |",
             "|---|---|---|---|---|---|"]
    for n in rep.numbers:
        unit = n.display_unit or "-"
        paper = n.display(n.paper)
        ours = n.display(n.rvcomp)
        rel = f" ({100 * n.relative_difference:+.1f}%)" if n.paper else ""
        lines.append(f"| {n.name} | {_fmt(paper)} | {_fmt(ours)} | {_fmt(ours - paper, 3)}{rel} "
                     f"| {unit} | {n.note} |")
    return lines


def _k_values(rep) -> list:
    """The three K of the paper's case, each named by the scale height it takes (Eq. 21)."""
    from .. import theory

    q28 = rep.eq28
    band = rep.result.deflection_band
    return [
        "",
        "K = 2 H p_r/(u_0 sin γ) (Eq. 21) depends on the scale height H, so the report names "
        "the H of every K it prints: "
        f"**K = {theory.case_k_parameter(rep.case, PAPER_SCALE_HEIGHT):.3f} with the paper's "
        f"H = {_kft(PAPER_SCALE_HEIGHT):g} kft** (the row above); **K = {q28['K']:.3f} with "
        f"H = {_kft(q28['scale_height_m']):.2f} kft fitted to the case atmosphere over the "
        f"deflection band {_kft(band[0]):.1f} to {_kft(band[1]):g} kft** (what `rvcomp "
        f"simulate` prints, and the K of the sections below); K = {PAPER_K:g} as the paper "
        "rounds it, the K of its Ḡ (the averages section).",
    ]


def _table1(rep) -> list:
    headings = " | ".join(f"{title} h_1 [kft] | CR/θ_0 [ft/rad]" for _, title in _TABLE1_COLUMNS)
    lines = ["", "## Table 1 (altitude of trajectory deflection)", "",
             f"| K | paper h_1 [kft] | paper CR/θ_0 [ft/rad] | {headings} |",
             "|---" * (3 + 2 * len(_TABLE1_COLUMNS)) + "|"]
    for i, (k, h1, cr) in enumerate(PAPER_TABLE1):
        cells = [f"{k:g}", f"{h1:g}", f"{cr:g}"]
        for key, _ in _TABLE1_COLUMNS:
            row = rep.tables[key]["rows"][i]
            cells += [f"{_kft(row['h1_m']):.1f}", f"{_ft(row['cr_per_theta0_m_per_rad']):.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += [
        "",
        "All columns use H = 20 kft and Eqs. 29-31; they differ only in ρ_0 and Eq. 28. "
        "'US76 inverted' solves ρ_US76(h_1) = ρ_1 in the standard atmosphere itself.",
    ]
    return lines + _table1_fitted_and_predicted(rep)


def _table1_fitted_and_predicted(rep) -> list:
    """Which of Table 1's numbers the implied-ρ_0 reading fits, and which it predicts."""
    rows = rep.tables["implied"]["rows"]
    paper_h1 = np.array([h1 for _, h1, _ in PAPER_TABLE1])
    ours_h1 = np.array([_kft(r["h1_m"]) for r in rows])
    residuals = ours_h1 - paper_h1
    last_k = PAPER_TABLE1[-1][0]
    ours_spacing, paper_spacing = ours_h1[:-1] - ours_h1[-1], paper_h1[:-1] - paper_h1[-1]
    cr_gap = max(abs(_ft(r["cr_per_theta0_m_per_rad"]) / cr - 1.0)
                 for (_, _, cr), r in zip(PAPER_TABLE1, rows, strict=True))
    return [
        "",
        "What is fitted and what is predicted:",
        "",
        "* **Fitted:** the h_1 of the 'implied ρ_0' column. Its ρ_0 is the one number chosen so "
        "that Eq. 30 matches the five printed h_1 (below), so their agreement "
        f"(residuals {residuals.min():+.2f} to {residuals.max():+.2f} kft) is a fit, not a check.",
        f"* **Predicted:** the spacing of the rows, h_1(K) − h_1({last_k:g}) = "
        f"H ln[ρ_1({last_k:g})/ρ_1(K)], which no ρ_0 changes (it is the same in every column but "
        "'US76 inverted'): rvcomp " + _joined(ours_spacing, "{:.1f}") + " kft against the "
        "paper's " + _joined(paper_spacing, "{:g}") + " kft for K = "
        + _joined([k for k, _, _ in PAPER_TABLE1[:-1]], "{:g}")
        + " (the paper's differences carry ±1 kft of rounding).",
        "* **Predicted:** the CR/θ_0 columns, Eq. 31 with the paper's H = 20 kft. No parameter "
        "is fitted to them; they depend on the fitted ρ_0 only through h_1, linearly "
        f"({100 * max(abs(residuals / paper_h1)):.1f}% at most). The 'implied ρ_0' column is "
        f"within {100 * cr_gap:.1f}% of the printed one. The 'US76' columns take nothing from "
        "Table 1 but its K.",
    ]


def _reference_density(rep) -> list:
    e = rep.case.entry
    rd = rep.reference_density
    h1_cr = np.array(rd["h1_from_cr_column_m"]) / KILOFOOT
    odd = int(np.argmax(np.abs(h1_cr - np.array([r[1] for r in PAPER_TABLE1]))))
    deviations = np.array(rd["per_row_eq28_corrected_kg_m3"]) / rd[
        "implied_eq28_corrected_kg_m3"] - 1.0
    outside = [i for i, d in enumerate(deviations) if abs(d) > rd["rounding_allowance"]]
    return [
        "",
        "### The reference density behind Table 1",
        "",
        "* The CR/θ_0 column fixes H: Eq. 31 gives CR/θ_0 = I K h_1/(m H x_st), so each row "
        "implies H = I K h_1/(m x_st CR/θ_0) = "
        + _joined((_kft(h) for h in rd["scale_height_per_row_m"]), "{:.2f}")
        + " kft: the paper's H = 20 kft. With H = 20 kft the CR/θ_0 entries belong to h_1 = "
        + _joined(h1_cr, "{:.1f}") + " kft; the largest mismatch with the printed "
        f"h_1 is the K = {PAPER_TABLE1[odd][0]:g} row ({h1_cr[odd]:.1f} against "
        f"{PAPER_TABLE1[odd][1]:g} kft), a rounding or typesetting slip of the paper.",
        "* With H fixed, each h_1 fixes ρ_0 by Eq. 30 solved for ρ_0, "
        "ρ_0 = ρ_1 exp[−(h_0 − h_1)/H]: "
        + _joined(rd["per_row_eq28_corrected_kg_m3"], "{:.3e}")
        + " kg/m³ (corrected Eq. 28), within " + _joined(100 * deviations, "{:+.1f}%")
        + " of their geometric mean. "
        f"Rounding h_1 to 1 kft allows ±{100 * rd['rounding_allowance']:.1f}%; "
        + _rows_outside_rounding(outside) + ".",
        "* Their geometric mean (the least-squares fit of the five h_1) is "
        f"**ρ_0 = {rd['implied_eq28_corrected_kg_m3']:.3e} kg/m³** with the corrected Eq. 28, "
        f"or {rd['implied_eq28_printed_kg_m3']:.3e} kg/m³ "
        f"({_q(rd['implied_eq28_printed_kg_m3'], 'kg/m**3', 'slug/ft**3'):.3e} slug/ft³) if "
        "the table was computed with Eq. 28 as printed: Table 1 pins only ρ_0/c.",
        f"* The US 1976 density at h_0 = {_kft(e.altitude):g} kft is "
        f"{rd['us76_at_entry_kg_m3']:.3e} kg/m³: "
        f"{rd['implied_eq28_printed_kg_m3'] / rd['us76_at_entry_kg_m3']:.2f} times the implied "
        "value with the printed Eq. 28, "
        f"{rd['implied_eq28_corrected_kg_m3'] / rd['us76_at_entry_kg_m3']:.2f} times with the "
        "corrected one. The paper does not name its standard atmosphere; in US 1976 terms, "
        "Table 1's exponential atmosphere is anchored at the density US 1976 has at "
        f"{_kft(rd['us76_altitude_of_implied_eq28_corrected_m']):.1f} kft (corrected Eq. 28) "
        f"or {_kft(rd['us76_altitude_of_implied_eq28_printed_m']):.1f} kft (printed), not at "
        f"{_kft(e.altitude):g} kft.",
    ]


def _rows_outside_rounding(outside: list) -> str:
    if not outside:
        return "every row is inside it"
    many = len(outside) > 1
    return (f"the K = {', '.join(f'{PAPER_TABLE1[i][0]:g}' for i in outside)} row"
            f"{'s' if many else ''} exceed{'' if many else 's'} it "
            "slightly (a coarse solution of Eq. 29, which the paper writes with ≈, would do it)")


def _verdict(q28) -> str:
    """How far the simulated quarter cycle lies from Eq. 30 in each form, and which is right."""
    sim = q28["simulated_quarter_cycle_altitude_m"]
    corrected = abs(q28["h1_corrected_m"] - sim)
    printed = abs(q28["h1_printed_m"] - sim)
    us76 = abs(q28["h1_corrected_us76_m"] - sim)
    better = "corrected" if corrected < printed else "printed"
    return (f"{_kft(corrected):.2f} kft from the corrected Eq. 30 ({_kft(us76):.2f} kft from "
            f"the US76 altitude of the corrected ρ_1) and {_kft(printed):.2f} kft from the "
            f"printed one: the {better} form is right")


def _eq28(rep) -> list:
    q28 = rep.eq28
    return [
        "",
        "### The factor of Eq. 28",
        "",
        "ξ = ω²/p_r² = x² − 1 with ω² = C_Nα q S x_st/I and q = ρu²/2 gives "
        "ρ_1 = **2** p_r² I (x_1² − 1)/(C_Nα u² S x_st); the printed Eq. 28 lacks the 2. "
        f"For a given ρ_0 the printed form puts h_1 higher by H ln 2 = "
        f"{_kft(q28['h1_shift_formula_m']):.1f} kft. For the paper case (K = {q28['K']:.3f} with "
        f"H = {_kft(q28['scale_height_m']):.2f} kft fitted over the deflection band, ρ_0 = US76 "
        "at h_0) Eq. 30 gives "
        f"h_1 = {_kft(q28['h1_corrected_m']):.1f} kft corrected, "
        f"{_kft(q28['h1_printed_m']):.1f} kft printed; the US76 atmosphere itself reaches "
        f"the corrected ρ_1 at {_kft(q28['h1_corrected_us76_m']):.1f} kft. The exact "
        "simulation's lift vector completes its first quarter cycle at "
        f"**{_kft(q28['simulated_quarter_cycle_altitude_m']):.1f} kft**, "
        + _verdict(q28) + ".",
    ]


def _figure4(rep) -> list:
    f4 = rep.figure4
    neg, pos = f4["negative"], f4["positive"]
    return [
        "",
        f"## Fig. 4: small-angle against exact, θ_0 = {math.degrees(f4['theta0_rad']):g} deg",
        "",
        f"Over 0 < ξ ≤ {f4['xi_max']:g}, negative precession (the mode of Fig. 4): the "
        f"largest |θ_small − θ_exact| is {100 * neg['max_theta_difference_over_theta0']:.2f}% "
        f"of θ_0 (at ξ = {neg['xi_at_max_theta_difference']:.3g}); the largest relative "
        f"difference of ψ̇− is {100 * neg['max_rate_relative_difference']:.1f}% (at ξ = "
        f"{neg['xi_at_max_rate_difference']:.3g}). The paper calls them good approximations "
        "even for very large angles, which holds. For the positive mode (not in Fig. 4) "
        f"they differ more: {100 * pos['max_theta_difference_over_theta0']:.1f}% of θ_0 and "
        f"{100 * pos['max_rate_relative_difference']:.0f}% in ψ̇+ as ξ → 0, where Eq. 8 "
        "keeps the exoatmospheric rate 2p_r/cos θ_0 and Eq. 11 gives 2p_r.",
    ]


def _complex(pair, digits: int = 4) -> str:
    return f"{pair[0]:.{digits}f} {pair[1]:+.{digits}f}i"


def _per_k(k_values, values) -> str:
    return ", ".join(f"{k:g}: {value:.3f}" for k, value in zip(k_values, values, strict=True))


def _averages(rep) -> list:
    av = rep.averages
    c, p = av["corrected"], av["plain"]
    over_k = av["plain_over_K"]
    return [
        "",
        "## The average of G (Appendix A, Figs. 5, 6 and A1)",
        "",
        "G oscillates about a mean level with an amplitude growing as sqrt(x). Appendix A "
        "defines the average by the values of v at its inflection points (v″ = 0). Those "
        "values alternate about the mean level "
        f"(the paper's K = {av['K']}: v = " + _joined(av["inflection_points_plain"]["v"], "{:.3f}")
        + ", …), so the paper's −2.0 and −1.78 are the mean line through them. rvcomp "
        "gives three estimates, which agree:",
        "",
        f"| the paper's K = {av['K']} | mean level (Abel limit) | inflection points "
        "| mean of 12 cycles |",
        "|---|---|---|---|",
        f"| Eq. 22 | {_complex(p['limit'])} | {_complex(p['inflection'])} | "
        f"{_complex(p['cycle'])} |",
        f"| with the Eq. 25 factor | {_complex(c['limit'])} | {_complex(c['inflection'])} | "
        f"{_complex(c['cycle'])} |",
        "",
        "Re Ḡ of Eq. 22 against K: " + _per_k(over_k["K"], over_k["real"])
        + ". The imaginary part tends to 0 only slowly with K (Eq. A15 'for K large "
        "enough'): " + _per_k(over_k["K"], over_k["imag"]) + ".",
        "",
        "Positive precession (Fig. 5, Eq. 20 from x = 1 + ε with ε = "
        f"{av['positive_epsilon']:g}): |Ḡ+| = "
        + _joined((math.hypot(*g) for g in av["positive_limit"]), "{:.4f}") + " for K = "
        + _joined(av["figure56_K"], "{:g}") + ", i.e. "
        + _joined((100 * r for r in av["positive_over_negative_magnitude"]), "{:.1f}%")
        + " of |Ḡ−|; only its direction depends on ε.",
        "",
        f"With Appendix B's damping (b = {av['damping_b']:.3g}) the corrected Ḡ becomes "
        f"{_complex(av['corrected_damped_limit'])}: the paper's 'negligible effect' holds.",
    ]


def _figures_7_8(rep) -> list:
    e = rep.case.entry
    x = rep.explanation
    sim = x["simulation_mean_all_cycles_m_s"]
    cf = x["closed_form_corrected_m_s"]
    cf0 = x["closed_form_from_entry_x_m_s"]
    return [
        "",
        "## Figs. 7 and 8: the exact solution against the closed form",
        "",
        f"The exact solution's mean over {x['cycles']} complete cycles (to "
        f"{_kft(x['stop_altitude_m']):.0f} kft) is v̄ = {_ft(sim[0]):.3f} ft/s, "
        f"w̄ = {_ft(sim[1]):.3f} ft/s; the corrected closed form gives "
        f"{_ft(cf[0]):.3f} {_ft(cf[1]):+.3f}i ft/s, Eq. 23 "
        f"{_ft(rep.number('V̄− from Eq. 23').rvcomp):.3f} "
        f"and Eq. 26 {_ft(rep.number('V̄− from Eq. 26').rvcomp):.3f} ft/s. As the paper says, "
        f"Eq. 23 is high, by {100 * (x['eq23_over_simulation'] - 1):.1f}%, and the Eq. 25 "
        f"correction leaves {100 * (cf[0] / sim[0] - 1):+.1f}%. What remains:",
        "",
        f"* The theory starts at ξ = 0; the entry at {_kft(e.altitude):g} kft is already at "
        f"ξ_0 = {x['entry_xi']:.3f} (x_0 = {x['entry_x']:.3f}), where the vehicle is released "
        "without precession while the quasi-steady theory has it precessing. Integrating G "
        f"from x_0 instead of 1 gives {_ft(cf0[0]):.3f} {_ft(cf0[1]):+.3f}i ft/s.",
        "* The atmosphere is not exponential: the local scale height of US 1976 is "
        + ", ".join(f"{_kft(val):.1f} kft at {key}"
                    for key, val in x["local_scale_height_m"].items())
        + f"; the fit over 220-300 kft gives {_kft(x['scale_height_220_300_kft_m']):.2f} kft, "
        f"over the deflection band {_kft(x['band_m'][0]):.0f}-{_kft(x['band_m'][1]):.0f} kft "
        f"{_kft(x['scale_height_band_m']):.2f} kft.",
        "* The exact motion has nutation about the quasi-steady precession (θ̈, θ̇ ≠ 0), the "
        "exact large-angle convergence (Eq. 9, not Eq. 10), the sin θ cos θ lift, and drag "
        "slows the vehicle; the per-cycle means of v wander up to "
        f"{_ft(x['cycle_mean_v_max_deviation_m_s'] or 0.0):.3f} ft/s about their mean.",
        "* The imaginary part differs most (w̄ is the small difference of large oscillations): "
        "the closed form's w̄ is the Im Ḡ that Eq. A15 neglects.",
        "",
        "Lead angle λ of the deflection over the misalignment plane (from the plane ψ_0 to the "
        "deflection i V̄, positive toward increasing ψ, see docs/frames.md): "
        f"{_deg(rep.deflection_plane['lead_simulation_rad'])} deg in the simulation, "
        f"{_deg(rep.deflection_plane['lead_closed_form_rad'])} deg from the corrected "
        f"closed-form Ḡ, {_deg(rep.deflection_plane['lead_eq23_rad'])} deg from Eq. 23 (the "
        "paper: \"about 90 deg\" ahead in the sense of the negative precession, i.e. "
        f"{_deg(PAPER_DEFLECTION_LEAD)} deg).",
    ]


def _files(rep) -> list:
    if not rep.files:
        return []
    return ["", "## Files", ""] + [f"* `{pathlib.Path(f).name}`" for f in rep.files]


_SECTIONS = (_header, _numbers_table, _k_values, _table1, _reference_density, _eq28, _figure4,
             _averages, _figures_7_8, _files)


def report_markdown(rep) -> str:
    """The Markdown report: every number the paper states, rvcomp's value, the difference.

    Parameters
    ----------
    rep : PaperReproduction
        What :func:`rvcomp.paper.reproduce_paper` computed.

    Returns
    -------
    str
        The report, one section per part of the paper, ending with a newline.
    """
    lines = [line for section in _SECTIONS for line in section(rep)]
    return "\n".join(lines + [""])
