"""A roll-rate design study: entry misalignment against a body-fixed trim asymmetry.

Platus's conclusion: the dispersion from an entry misalignment grows with the
roll rate p (Eq. 23: V̄ = −I_x p θ_0/(m x_st)), while that of a body-fixed
configurational asymmetry (a trim angle θ_T fixed in the rolling body) falls
as 1/p (lift nonaveraging). A designer picks the roll rate that minimises the
root-sum-square of the two. This script, with :mod:`rvcomp.studies.trade`:

1. simulates both dispersion velocities over a range of roll rates
   (:func:`~rvcomp.studies.trade.dispersion_sweep`: the misalignment θ_0 without
   trim, the trim θ_T with θ_0 = 0, CVODES, all rates in one mapped call),
   beside their closed forms (Eq. 26, and A/p with A the trim lift per unit
   mass), and fits the power laws D_mis ∝ p^α, D_trim ∝ p^β;
2. for each trim angle finds the roll rate of least simulated RSS on a dense
   sweep, beside the analytic optimum p* = sqrt(b/a) of a·p + b/p;
3. solves the design NLP (:func:`~rvcomp.studies.trade.roll_rate_trade`, IPOPT with
   CVODES inside and exact derivatives) for the nominal trim angle.

Run::

    python examples/roll_rate_design.py                   # four trim angles, about 20 s
    python examples/roll_rate_design.py --fast            # one trim angle, coarser sweep
    python examples/roll_rate_design.py --theta0 5 --trim 0.02 0.05 --plot design.png
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

import rvcomp
from rvcomp import theory
from rvcomp.studies.trade import TradeWindow, dispersion_sweep, roll_rate_trade
from rvcomp.units import FOOT as FT

REV = 2.0 * math.pi
TRIM_DEG = (0.02, 0.05, 0.1, 0.2)
NOMINAL_TRIM_DEG = 0.05


def power_law(p, d) -> float:
    """The exponent of a least-squares fit d ∝ p^k in log-log."""
    return float(np.polyfit(np.log(p), np.log(d), 1)[0])


def least_rss(rates, rss) -> tuple[float, float]:
    """The minimum of the sampled RSS, refined by a parabola in ln p through its neighbours."""
    k = int(np.argmin(rss))
    if k in (0, len(rates) - 1):
        return float(rates[k]), float(rss[k])
    x, y = np.log(rates[k - 1:k + 2]), np.asarray(rss[k - 1:k + 2])
    a, b, c = np.polyfit(x, y, 2)
    x_min = -b / (2 * a)
    return float(np.exp(x_min)), float(np.polyval([a, b, c], x_min))


def parse_args(argv):
    """The command line of the example."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", nargs="?", metavar="CASE.toml",
                        help="case file (default: the paper's case)")
    parser.add_argument("--theta0", type=float, metavar="DEG",
                        help="entry misalignment [deg] (default: the case's angle of attack)")
    parser.add_argument("--trim", nargs="+", type=float, metavar="DEG",
                        help=f"trim angles [deg] (default: {TRIM_DEG})")
    parser.add_argument("--rates", nargs=2, type=float, default=(0.25, 4.0),
                        metavar=("LOW", "HIGH"), help="roll-rate range [rev/s] (default: 0.25 4)")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the dispersions and the RSS")
    parser.add_argument("--fast", action="store_true",
                        help="one trim angle and a coarser sweep (the test suite)")
    return parser.parse_args(argv)


def show_the_two_sources(trim, table) -> None:
    """Step 1: the simulated dispersions beside their closed forms, and their power laws."""
    print(f"\n1. the two sources against the roll rate (trim {trim:g} deg) [ft/s]")
    print("   p [rev/s]  misalignment   Eq. 26     trim    A/p (closed form)     RSS")
    for p, row in table.iloc[::max(1, len(table) // 9)].iterrows():
        print(f"   {p / REV:9.3f}  {row.misalignment_m_s / FT:12.4f} {row.eq26_m_s / FT:8.4f} "
              f"{row.trim_m_s / FT:8.4f} {row.trim_closed_form_m_s / FT:12.4f}"
              f"        {row.rss_m_s / FT:8.4f}")
    p = table.index.to_numpy()
    below = p <= np.median(p)   # the 1/p law holds below roll resonance
    alpha = power_law(p, table.misalignment_m_s.to_numpy())
    beta = power_law(p[below], table.trim_m_s.to_numpy()[below])
    print(f"   power laws: misalignment ∝ p^{alpha:.3f} (Eq. 23: p^1); "
          f"trim ∝ p^{beta:.3f} over the lower half of the rates (lift nonaveraging: p^-1)")


def show_least_rss(case, theta0, sweeps) -> dict:
    """Step 2: per trim angle, the sweep's least RSS beside the analytic optimum sqrt(b/a)."""
    print("\n2. the roll rate of least RSS dispersion, per trim angle")
    print("   trim [deg]   sweep p* [rev/s]  RSS [ft/s]   analytic sqrt(b/a) [rev/s]  "
          "RSS sqrt(2ab) [ft/s]   RSS at the case's p [ft/s]")
    # Eq. 26 is linear in p: a = |V̄−| at p = 1 rad/s.
    a = abs(theory.case_dispersion_velocity_eq26(
        case.with_entry(angle_of_attack=theta0, roll_rate=1.0)))
    best = {}
    for trim, table in sweeps.items():
        rr = table.index.to_numpy()
        b = float(np.mean(table.trim_closed_form_m_s.to_numpy() * rr))
        p_best, rss_best = least_rss(rr, table.rss_m_s.to_numpy())
        best[trim] = p_best
        at_case = float(np.interp(math.log(abs(case.entry.roll_rate)), np.log(rr),
                                  table.rss_m_s.to_numpy()))
        print(f"   {trim:10.3f}   {p_best / REV:16.3f}  {rss_best / FT:10.4f}   "
              f"{math.sqrt(b / a) / REV:26.3f}  {math.sqrt(2 * a * b) / FT:20.4f}   "
              f"{at_case / FT:24.4f}")
    return best


def show_design_nlp(case, theta0, trim, rates, window, sweep_best) -> None:
    """Step 3: the design NLP for one trim angle, beside the sweep's and the analytic optima."""
    print(f"\n3. the design NLP for trim {trim:g} deg (IPOPT, CVODES inside, exact gradients)")
    trade = roll_rate_trade(case, theta0, math.radians(trim), bounds=(rates[0], rates[-1]),
                            window=window)
    print(f"   {trade.solver['status']} in {trade.solver['iterations']} iterations, "
          f"{trade.solver['wall_s']:.2f} s: p* = {trade.roll_rate / REV:.4f} rev/s, "
          f"RSS {trade.rss / FT:.4f} ft/s")
    low, high = (v / REV for v in trade.solver["bracket_rad_s"])
    print(f"   (in the bracket {low:.4f}-{high:.4f} rev/s of its own sweep's least RSS, from "
          f"{trade.solver['start_rad_s'] / REV:.4f} rev/s)")
    print(f"   sweep minimum {sweep_best / REV:.4f} rev/s; analytic sqrt(b/a) "
          f"{trade.analytic_roll_rate / REV:.4f} rev/s (simulated RSS there "
          f"{trade.rss_at_analytic / FT:.4f} ft/s)")


def main(argv=None) -> int:
    args = parse_args(argv)
    case = rvcomp.load_case(args.case) if args.case else rvcomp.paper_case()
    theta0 = math.radians(args.theta0) if args.theta0 is not None else case.entry.angle_of_attack
    trims = args.trim or ((NOMINAL_TRIM_DEG,) if args.fast else TRIM_DEG)
    rates = np.geomspace(args.rates[0], args.rates[1], 13 if args.fast else 33) * REV
    window = TradeWindow()
    print(f"roll-rate design for {case.name}: theta0 = {math.degrees(theta0):g} deg, "
          f"dispersion velocities over {window.low / 1e3:g}-{window.high / 1e3:g} km")
    sweeps = {trim: dispersion_sweep(case, theta0, math.radians(trim), rates, window=window)
              for trim in trims}
    show_the_two_sources(trims[0], sweeps[trims[0]])
    best = show_least_rss(case, theta0, sweeps)
    nominal = NOMINAL_TRIM_DEG if NOMINAL_TRIM_DEG in trims else trims[0]
    show_design_nlp(case, theta0, nominal, rates, window, best[nominal])
    if args.plot:
        plot(sweeps, best, args.plot)
    return 0


def plot(sweeps, best, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rvcomp.io import save_figure

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    first_trim = next(iter(sweeps))
    t = sweeps[first_trim]
    p = t.index.to_numpy() / REV
    left.loglog(p, t.misalignment_m_s / FT, "C0-", label="misalignment, simulated")
    left.loglog(p, t.eq26_m_s / FT, "C0--", label="Eq. 26")
    left.loglog(p, t.trim_m_s / FT, "C1-", label=f"trim {first_trim:g} deg, simulated")
    left.loglog(p, t.trim_closed_form_m_s / FT, "C1--", label="A/p (lift nonaveraging)")
    left.set_xlabel("roll rate p [rev/s]")
    left.set_ylabel("dispersion velocity [ft/s]")
    left.set_title("the two sources")
    left.grid(alpha=0.3, which="both")
    left.legend(fontsize=8)
    for k, (trim, table) in enumerate(sweeps.items()):
        right.semilogx(table.index / REV, table.rss_m_s / FT, f"C{k}-", label=f"trim {trim:g} deg")
        right.axvline(best[trim] / REV, color=f"C{k}", ls=":", lw=1)
    right.set_xlabel("roll rate p [rev/s]")
    right.set_ylabel("RSS dispersion velocity [ft/s]")
    right.set_title("RSS of both; dotted: least RSS")
    right.grid(alpha=0.3, which="both")
    right.legend(fontsize=8, loc="upper center")
    from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter
    ticks = [v for v in (0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0) if p[0] <= v <= p[-1]]
    for ax in (left, right):
        ax.set_xticks(ticks)
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(NullFormatter())
    left.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    left.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    left.yaxis.set_minor_formatter(NullFormatter())
    save_figure(fig, path)
    plt.close(fig)
    print(f"\nfigure written to {path}")


if __name__ == "__main__":
    sys.exit(main())
