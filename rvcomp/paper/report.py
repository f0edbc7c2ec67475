"""The Markdown report of a :class:`~rvcomp.paper.reproduce.PaperReproduction`.

:func:`report_markdown` joins one section per part of the paper: its stated
numbers, Table 1 (saying which of its rows were fitted and which are
predictions), the reference density behind Table 1, the factor of Eq. 28,
Fig. 4, the average of G, and Figs. 7-8. Altitudes, lengths and velocities
are shown through their display role (:mod:`rvcomp.display`) in the unit
system given (``rvcomp paper --units``): by default the paper's English units
(kft, ft, ft/s), where its values appear as printed; in SI its values are
converted with no more significant digits than it printed
(:meth:`~rvcomp.paper.numbers.PaperNumber.paper_text`), and rvcomp's with
the resolution they have in the paper's units. ``paper.json`` holds them in
SI. Each K printed is named by the scale height it takes (:func:`_k_values`).
"""

from __future__ import annotations

import math
import pathlib
import re

import numpy as np

from ..display import ENGLISH_UNITS, ROLES, DisplayUnits, format_number, to_display
from ..units import FOOT, KILOFOOT, convert
from .numbers import (
    PAPER_DEFLECTION_LEAD,
    PAPER_K,
    PAPER_SCALE_HEIGHT,
    PAPER_TABLE1,
    significant,
)

__all__ = ["report_markdown"]

#: The Table 1 readings shown, in column order, with their column headings.
_TABLE1_COLUMNS = (("implied", "implied ρ_0"), ("us76", "US76 ρ_0"),
                   ("us76_printed", "US76 ρ_0, Eq. 28 printed"),
                   ("us76_atmosphere", "US76 inverted"))

#: How the report writes the display units whose pint spelling differs.
_WRITTEN_UNIT = {"kg/m**3": "kg/m³", "slug/ft**3": "slug/ft³", "m/s**2": "m/s²",
                 "ft/s**2": "ft/s²"}

#: The paper's units in the prose of names and notes, and the role of each.
_ROLE_OF_PAPER_UNIT = {"kft": "altitude", "ft/s": "velocity", "ft/rad": "length_per_angle",
                       "ft": "length"}
_PROSE_QUANTITY = re.compile(r"([-−]?\d+(?:\.\d+)?) (kft|ft/s|ft/rad|ft)(?![\w/])")


def _fmt(value: float, digits: int = 4) -> str:
    if value is None or not math.isfinite(value):
        return "—"
    if value != 0 and (abs(value) < 1e-3 or abs(value) >= 1e5):
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}g}"


def _joined(values, template: str) -> str:
    return ", ".join(template.format(value) for value in values)


def _unit(role: str, units: DisplayUnits) -> str:
    """The display unit of ``role`` as the report writes it (``kg/m³``, not ``kg/m**3``)."""
    unit = units.unit(role)
    return _WRITTEN_UNIT.get(unit, unit)


def _extra_decimals(role: str, units: DisplayUnits) -> int:
    """Decimals to add to a figure written for the paper's unit, to keep its resolution.

    0.1 kft is 0.03 km: a value with one decimal in kft takes two in km.
    """
    si_unit = ROLES[role][0]
    one_paper_unit = convert(1.0, ENGLISH_UNITS.unit(role), si_unit)
    ratio = abs(to_display(one_paper_unit, role, units))
    return max(0, math.ceil(-math.log10(ratio) - 1e-9))


def _fixed(value_si: float, role: str, units: DisplayUnits, decimals: int,
           sign: str = "") -> str:
    """``value_si`` in the display unit of ``role``, without the unit.

    With ``decimals`` as written for the paper's unit, more where the display unit is
    smaller.

    Parameters
    ----------
    value_si : float
        The value [SI].
    role : str
        Its display role.
    units : rvcomp.display.DisplayUnits
        The unit system.
    decimals : int
        Decimals in the paper's unit.
    sign : str
        ``"+"`` to show the sign of positive values.
    """
    places = decimals + _extra_decimals(role, units)
    return f"{to_display(value_si, role, units):{sign}.{places}f}"


def _many(values_si, role: str, units: DisplayUnits, decimals: int) -> str:
    return ", ".join(_fixed(value, role, units, decimals) for value in values_si)


def _exact(value_si: float, role: str, units: DisplayUnits) -> str:
    """An exact quantity (an input such as the paper's H = 20 kft, a case value) with its unit."""
    return f"{format_number(to_display(value_si, role, units), 4)} {_unit(role, units)}"


def _stated(value_si: float, role: str, units: DisplayUnits, digits: int) -> str:
    """A value the paper printed with ``digits`` significant digits, without the unit.

    In the paper's unit, as printed; converted, with no more digits than printed.

    Parameters
    ----------
    value_si : float
        The paper's value [SI].
    role : str
        Its display role.
    units : rvcomp.display.DisplayUnits
        The unit system.
    digits : int
        The significant digits the paper printed.
    """
    value = to_display(value_si, role, units)
    if units.unit(role) == ENGLISH_UNITS.unit(role):
        return f"{value:g}"
    return significant(value, digits)


def _prose(text: str, units: DisplayUnits) -> str:
    """``text`` (a number's name or note) with its quantities in ``units``.

    The names and notes of :class:`~rvcomp.paper.numbers.PaperNumber` are written in
    the paper's units; the quantities they hold are exact inputs (``H = 20 kft``) or
    rvcomp's own values, shown converted with the digits they were written with, at
    least 4.
    """
    def shown(match):
        role = _ROLE_OF_PAPER_UNIT[match.group(2)]
        if units.unit(role) == ENGLISH_UNITS.unit(role):
            return match.group(0)
        written = match.group(1).replace("−", "-")
        value = to_display(convert(float(written), match.group(2), ROLES[role][0]), role,
                           units)
        digits = max(4, sum(c.isdigit() for c in written.lstrip("-0.")))
        return f"{significant(value, digits)} {_unit(role, units)}"

    return _PROSE_QUANTITY.sub(shown, text)


def _deg(angle: float) -> str:
    """An angle [rad] in degrees with one decimal and its sign: the lead angle's form."""
    return f"{math.degrees(angle):+.1f}"


# --- the sections -----------------------------------------------------------------------
# Each takes the reproduction and the display units; lengths, altitudes and velocities go
# through their role (rvcomp.display), so that one section serves every unit system.


def _header(rep, units: DisplayUnits) -> list:
    lines = [
        f"# Platus's paper reproduced by rvcomp ({rep.case.name})",
        "",
    ]
    if any(n.is_converted(units) for n in rep.numbers):
        return lines + [
            "Every number the paper states, with rvcomp's value and the difference "
            f"(rvcomp − paper), in {units.system.upper()} units. The paper's values are "
            "converted from its English units, with no more significant digits than it "
            "printed them with. SI values are in `paper.json`."]
    return lines + [
        "Every number the paper states, with rvcomp's value and the difference "
        "(rvcomp − paper), in the paper's units. SI values are in `paper.json`."]


def _numbers_table(rep, units: DisplayUnits) -> list:
    lines = ["", "| quantity | paper | rvcomp | difference | unit | how rvcomp computed it |",
             "|---|---|---|---|---|---|"]
    for n in rep.numbers:
        unit = n.shown_unit(units)
        unit = _WRITTEN_UNIT.get(unit, unit) or "-"
        paper = n.shown(n.paper, units)
        ours = n.shown(n.rvcomp, units)
        printed = n.paper_text(units) or _fmt(paper)
        rel = f" ({100 * n.relative_difference:+.1f}%)" if n.paper else ""
        lines.append(f"| {_prose(n.name, units)} | {printed} | {_fmt(ours)} | "
                     f"{_fmt(ours - paper, 3)}{rel} | {unit} | {_prose(n.note, units)} |")
    return lines


def _k_values(rep, units: DisplayUnits) -> list:
    """The three K of the paper's case, each named by the scale height it takes (Eq. 21)."""
    from .. import theory

    q28 = rep.eq28
    band = rep.result.deflection_band
    alt = _unit("altitude", units)
    return [
        "",
        "K = 2 H p_r/(u_0 sin γ) (Eq. 21) depends on the scale height H, so the report names "
        "the H of every K it prints: "
        f"**K = {theory.case_k_parameter(rep.case, PAPER_SCALE_HEIGHT):.3f} with the paper's "
        f"H = {_exact(PAPER_SCALE_HEIGHT, 'altitude', units)}** (the row above); "
        f"**K = {q28['K']:.3f} with "
        f"H = {_fixed(q28['scale_height_m'], 'altitude', units, 2)} {alt} fitted to the case "
        f"atmosphere over the deflection band {_fixed(band[0], 'altitude', units, 1)} to "
        f"{_exact(band[1], 'altitude', units)}** (what `rvcomp "
        f"simulate` prints, and the K of the sections below); K = {PAPER_K:g} as the paper "
        "rounds it, the K of its Ḡ (the averages section).",
    ]


def _table1(rep, units: DisplayUnits) -> list:
    alt, per_rad = _unit("altitude", units), _unit("length_per_angle", units)
    headings = " | ".join(f"{title} h_1 [{alt}] | CR/θ_0 [{per_rad}]"
                          for _, title in _TABLE1_COLUMNS)
    lines = ["", "## Table 1 (altitude of trajectory deflection)", "",
             f"| K | paper h_1 [{alt}] | paper CR/θ_0 [{per_rad}] | {headings} |",
             "|---" * (3 + 2 * len(_TABLE1_COLUMNS)) + "|"]
    for i, (k, h1, cr) in enumerate(PAPER_TABLE1):
        cells = [f"{k:g}", _stated(h1 * KILOFOOT, "altitude", units, 3),
                 _stated(cr * FOOT, "length_per_angle", units, 3)]
        for key, _ in _TABLE1_COLUMNS:
            row = rep.tables[key]["rows"][i]
            cells += [_fixed(row["h1_m"], "altitude", units, 1),
                      _fixed(row["cr_per_theta0_m_per_rad"], "length_per_angle", units, 1)]
        lines.append("| " + " | ".join(cells) + " |")
    lines += [
        "",
        f"All columns use H = {_exact(PAPER_SCALE_HEIGHT, 'altitude', units)} and Eqs. 29-31; "
        "they differ only in ρ_0 and Eq. 28. "
        "'US76 inverted' solves ρ_US76(h_1) = ρ_1 in the standard atmosphere itself.",
    ]
    return lines + _table1_fitted_and_predicted(rep, units)


def _table1_fitted_and_predicted(rep, units: DisplayUnits) -> list:
    """Which of Table 1's numbers the implied-ρ_0 reading fits, and which it predicts."""
    rows = rep.tables["implied"]["rows"]
    alt = _unit("altitude", units)
    paper_h1 = np.array([h1 for _, h1, _ in PAPER_TABLE1]) * KILOFOOT
    ours_h1 = np.array([r["h1_m"] for r in rows])
    residuals = ours_h1 - paper_h1
    last_k = PAPER_TABLE1[-1][0]
    ours_spacing, paper_spacing = ours_h1[:-1] - ours_h1[-1], paper_h1[:-1] - paper_h1[-1]
    cr_gap = max(abs(r["cr_per_theta0_m_per_rad"] / (cr * FOOT) - 1.0)
                 for (_, _, cr), r in zip(PAPER_TABLE1, rows, strict=True))
    return [
        "",
        "What is fitted and what is predicted:",
        "",
        "* **Fitted:** the h_1 of the 'implied ρ_0' column. Its ρ_0 is the one number chosen so "
        "that Eq. 30 matches the five printed h_1 (below), so their agreement "
        f"(residuals {_fixed(residuals.min(), 'altitude', units, 2, '+')} to "
        f"{_fixed(residuals.max(), 'altitude', units, 2, '+')} {alt}) is a fit, not a check.",
        f"* **Predicted:** the spacing of the rows, h_1(K) − h_1({last_k:g}) = "
        f"H ln[ρ_1({last_k:g})/ρ_1(K)], which no ρ_0 changes (it is the same in every column but "
        "'US76 inverted'): rvcomp " + _many(ours_spacing, "altitude", units, 1)
        + f" {alt} against the paper's "
        + ", ".join(_stated(d, "altitude", units, 2) for d in paper_spacing)
        + f" {alt} for K = " + _joined([k for k, _, _ in PAPER_TABLE1[:-1]], "{:g}")
        + " (the paper's differences carry ±"
        + _exact(KILOFOOT, "altitude", units) + " of rounding).",
        "* **Predicted:** the CR/θ_0 columns, Eq. 31 with the paper's "
        f"H = {_exact(PAPER_SCALE_HEIGHT, 'altitude', units)}. No parameter "
        "is fitted to them; they depend on the fitted ρ_0 only through h_1, linearly "
        f"({100 * max(abs(residuals / paper_h1)):.1f}% at most). The 'implied ρ_0' column is "
        f"within {100 * cr_gap:.1f}% of the printed one. The 'US76' columns take nothing from "
        "Table 1 but its K.",
    ]


def _density_aside(value_kg_m3: float, units: DisplayUnits) -> str:
    """`` (x slug/ft³)`` beside a density in kg/m³ where ``units`` shows densities otherwise."""
    if units.unit("density") == ROLES["density"][0]:
        return ""
    return (f" ({to_display(value_kg_m3, 'density', units):.3e} "
            f"{_unit('density', units)})")


def _reference_density(rep, units: DisplayUnits) -> list:
    e = rep.case.entry
    rd = rep.reference_density
    alt = _unit("altitude", units)
    h1_cr = np.array(rd["h1_from_cr_column_m"])
    odd = int(np.argmax(np.abs(h1_cr / KILOFOOT - np.array([r[1] for r in PAPER_TABLE1]))))
    deviations = np.array(rd["per_row_eq28_corrected_kg_m3"]) / rd[
        "implied_eq28_corrected_kg_m3"] - 1.0
    outside = [i for i, d in enumerate(deviations) if abs(d) > rd["rounding_allowance"]]
    printed = rd["implied_eq28_printed_kg_m3"]
    return [
        "",
        "### The reference density behind Table 1",
        "",
        "* The CR/θ_0 column fixes H: Eq. 31 gives CR/θ_0 = I K h_1/(m H x_st), so each row "
        "implies H = I K h_1/(m x_st CR/θ_0) = "
        + _many(rd["scale_height_per_row_m"], "altitude", units, 2)
        + f" {alt}: the paper's H = {_exact(PAPER_SCALE_HEIGHT, 'altitude', units)}. With "
        f"H = {_exact(PAPER_SCALE_HEIGHT, 'altitude', units)} the CR/θ_0 entries belong to "
        "h_1 = " + _many(h1_cr, "altitude", units, 1) + f" {alt}; the largest mismatch with "
        f"the printed h_1 is the K = {PAPER_TABLE1[odd][0]:g} row "
        f"({_fixed(h1_cr[odd], 'altitude', units, 1)} against "
        f"{_stated(PAPER_TABLE1[odd][1] * KILOFOOT, 'altitude', units, 3)} {alt}), a rounding "
        "or typesetting slip of the paper.",
        "* With H fixed, each h_1 fixes ρ_0 by Eq. 30 solved for ρ_0, "
        "ρ_0 = ρ_1 exp[−(h_0 − h_1)/H]: "
        + _joined(rd["per_row_eq28_corrected_kg_m3"], "{:.3e}")
        + " kg/m³ (corrected Eq. 28), within " + _joined(100 * deviations, "{:+.1f}%")
        + " of their geometric mean. "
        f"Rounding h_1 to {_exact(KILOFOOT, 'altitude', units)} allows "
        f"±{100 * rd['rounding_allowance']:.1f}%; " + _rows_outside_rounding(outside) + ".",
        "* Their geometric mean (the least-squares fit of the five h_1) is "
        f"**ρ_0 = {rd['implied_eq28_corrected_kg_m3']:.3e} kg/m³** with the corrected Eq. 28, "
        f"or {printed:.3e} kg/m³{_density_aside(printed, units)} if "
        "the table was computed with Eq. 28 as printed: Table 1 pins only ρ_0/c.",
        f"* The US 1976 density at h_0 = {_exact(e.altitude, 'altitude', units)} is "
        f"{rd['us76_at_entry_kg_m3']:.3e} kg/m³: "
        f"{printed / rd['us76_at_entry_kg_m3']:.2f} times the implied "
        "value with the printed Eq. 28, "
        f"{rd['implied_eq28_corrected_kg_m3'] / rd['us76_at_entry_kg_m3']:.2f} times with the "
        "corrected one. The paper does not name its standard atmosphere; in US 1976 terms, "
        "Table 1's exponential atmosphere is anchored at the density US 1976 has at "
        f"{_fixed(rd['us76_altitude_of_implied_eq28_corrected_m'], 'altitude', units, 1)} "
        f"{alt} (corrected Eq. 28) or "
        f"{_fixed(rd['us76_altitude_of_implied_eq28_printed_m'], 'altitude', units, 1)} {alt} "
        f"(printed), not at {_exact(e.altitude, 'altitude', units)}.",
    ]


def _rows_outside_rounding(outside: list) -> str:
    if not outside:
        return "every row is inside it"
    many = len(outside) > 1
    return (f"the K = {', '.join(f'{PAPER_TABLE1[i][0]:g}' for i in outside)} row"
            f"{'s' if many else ''} exceed{'' if many else 's'} it "
            "slightly (a coarse solution of Eq. 29, which the paper writes with ≈, would do it)")


def _verdict(q28, units: DisplayUnits) -> str:
    """How far the simulated quarter cycle lies from Eq. 30 in each form, and which is right."""
    sim = q28["simulated_quarter_cycle_altitude_m"]
    corrected = abs(q28["h1_corrected_m"] - sim)
    printed = abs(q28["h1_printed_m"] - sim)
    us76 = abs(q28["h1_corrected_us76_m"] - sim)
    better = "corrected" if corrected < printed else "printed"
    alt = _unit("altitude", units)
    return (f"{_fixed(corrected, 'altitude', units, 2)} {alt} from the corrected Eq. 30 "
            f"({_fixed(us76, 'altitude', units, 2)} {alt} from the US76 altitude of the "
            f"corrected ρ_1) and {_fixed(printed, 'altitude', units, 2)} {alt} from the "
            f"printed one: the {better} form is right")


def _eq28(rep, units: DisplayUnits) -> list:
    q28 = rep.eq28
    alt = _unit("altitude", units)

    def h(key: str) -> str:
        return f"{_fixed(q28[key], 'altitude', units, 1)} {alt}"

    return [
        "",
        "### The factor of Eq. 28",
        "",
        "ξ = ω²/p_r² = x² − 1 with ω² = C_Nα q S x_st/I and q = ρu²/2 gives "
        "ρ_1 = **2** p_r² I (x_1² − 1)/(C_Nα u² S x_st); the printed Eq. 28 lacks the 2. "
        f"For a given ρ_0 the printed form puts h_1 higher by H ln 2 = "
        f"{h('h1_shift_formula_m')}. For the paper case (K = {q28['K']:.3f} with "
        f"H = {_fixed(q28['scale_height_m'], 'altitude', units, 2)} {alt} fitted over the "
        "deflection band, ρ_0 = US76 at h_0) Eq. 30 gives "
        f"h_1 = {h('h1_corrected_m')} corrected, "
        f"{h('h1_printed_m')} printed; the US76 atmosphere itself reaches "
        f"the corrected ρ_1 at {h('h1_corrected_us76_m')}. The exact "
        "simulation's lift vector completes its first quarter cycle at "
        f"**{h('simulated_quarter_cycle_altitude_m')}**, "
        + _verdict(q28, units) + ".",
    ]


def _figure4(rep, units: DisplayUnits) -> list:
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


def _averages(rep, units: DisplayUnits) -> list:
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


def _figures_7_8(rep, units: DisplayUnits) -> list:
    e = rep.case.entry
    x = rep.explanation
    sim = x["simulation_mean_all_cycles_m_s"]
    cf = x["closed_form_corrected_m_s"]
    cf0 = x["closed_form_from_entry_x_m_s"]
    alt, vel = _unit("altitude", units), _unit("velocity", units)

    def v(value: float, sign: str = "") -> str:
        return _fixed(value, "velocity", units, 3, sign)

    def h(value: float, decimals: int) -> str:
        return f"{_fixed(value, 'altitude', units, decimals)} {alt}"

    return [
        "",
        "## Figs. 7 and 8: the exact solution against the closed form",
        "",
        f"The exact solution's mean over {x['cycles']} complete cycles (to "
        f"{h(x['stop_altitude_m'], 0)}) is v̄ = {v(sim[0])} {vel}, "
        f"w̄ = {v(sim[1])} {vel}; the corrected closed form gives "
        f"{v(cf[0])} {v(cf[1], '+')}i {vel}, Eq. 23 "
        f"{v(rep.number('V̄− from Eq. 23').rvcomp)} "
        f"and Eq. 26 {v(rep.number('V̄− from Eq. 26').rvcomp)} {vel}. As the paper says, "
        f"Eq. 23 is high, by {100 * (x['eq23_over_simulation'] - 1):.1f}%, and the Eq. 25 "
        f"correction leaves {100 * (cf[0] / sim[0] - 1):+.1f}%. What remains:",
        "",
        f"* The theory starts at ξ = 0; the entry at {_exact(e.altitude, 'altitude', units)} is "
        f"already at ξ_0 = {x['entry_xi']:.3f} (x_0 = {x['entry_x']:.3f}), where the vehicle is "
        "released without precession while the quasi-steady theory has it precessing. "
        f"Integrating G from x_0 instead of 1 gives {v(cf0[0])} {v(cf0[1], '+')}i {vel}.",
        "* The atmosphere is not exponential: the local scale height of US 1976 is "
        + ", ".join(f"{h(val, 1)} at {_prose(key, units)}"
                    for key, val in x["local_scale_height_m"].items())
        + f"; the fit over {format_number(to_display(220 * KILOFOOT, 'altitude', units), 4)}-"
        f"{_exact(300 * KILOFOOT, 'altitude', units)} gives "
        f"{h(x['scale_height_220_300_kft_m'], 2)}, "
        f"over the deflection band {_fixed(x['band_m'][0], 'altitude', units, 0)}-"
        f"{h(x['band_m'][1], 0)} {h(x['scale_height_band_m'], 2)}.",
        "* The exact motion has nutation about the quasi-steady precession (θ̈, θ̇ ≠ 0), the "
        "exact large-angle convergence (Eq. 9, not Eq. 10), the sin θ cos θ lift, and drag "
        "slows the vehicle; the per-cycle means of v wander up to "
        f"{v(x['cycle_mean_v_max_deviation_m_s'] or 0.0)} {vel} about their mean.",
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


def _files(rep, units: DisplayUnits) -> list:
    if not rep.files:
        return []
    return ["", "## Files", ""] + [f"* `{pathlib.Path(f).name}`" for f in rep.files]


_SECTIONS = (_header, _numbers_table, _k_values, _table1, _reference_density, _eq28, _figure4,
             _averages, _figures_7_8, _files)


def report_markdown(rep, units: DisplayUnits = ENGLISH_UNITS) -> str:
    """The Markdown report: every number the paper states, rvcomp's value, the difference.

    Parameters
    ----------
    rep : PaperReproduction
        What :func:`rvcomp.paper.reproduce_paper` computed.
    units : rvcomp.display.DisplayUnits
        The unit system of its altitudes, lengths and velocities (default English, the
        paper's own: its values as printed). In another system the paper's values are
        shown converted, with no more significant digits than it printed.

    Returns
    -------
    str
        The report, one section per part of the paper, ending with a newline.
    """
    lines = [line for section in _SECTIONS for line in section(rep, units)]
    return "\n".join(lines + [""])
