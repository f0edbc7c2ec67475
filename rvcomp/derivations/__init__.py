"""Symbolic verification of the paper's derivations, step by step, with sympy.

Each ``derive_*`` function re-derives one step of D. H. Platus's analysis
from the equations it starts from -- it does not restate the printed answer
and simplify it against itself -- and checks the result twice:

* **symbolically**: the derived form is compared with the printed one (after
  a targeted ``expand``/``cancel``/``trigsimp``, never a blind ``simplify`` of
  a large expression), and where a result can be differentiated back to its
  starting point, it is;
* **numerically**: the derived expression is lambdified and compared at
  sample points with an independent computation -- the CasADi model of
  :mod:`rvcomp.models.straight_path` (its Euler-angle accelerations, its linearised
  modes, a slow-ramp CVODES integration of Eqs. 2-3), an mpmath quadrature
  of the dispersion integral, the exact :func:`rvcomp.simulate` solution of
  the paper's case, or the numbers the paper states.

Where the printed paper differs from the derivation (READING.md flags Eq. 18,
Eq. 28, A10 and B3; the derivations here also find A11 and the damping
factor of B3), the result carries a :class:`Discrepancy` with both forms and
which is right, and why.

Every derivation returns a :class:`DerivationResult`; :func:`verify_all` runs
them all (``rvcomp verify`` is a thin layer over it), :func:`latex_document`
writes their steps as a LaTeX document.

Conventions: the upper sign of ± is the positive precession mode. Symbols
follow READING.md: p_r = μp/2, ξ = ω²/p_r², x = sqrt(1 + ξ),
K = 2Hp_r/(u sin γ), l = I/(m x_st). The numerical checks work in SI, or in
units where p_r = 1 when only ratios matter.
"""

from __future__ import annotations

import functools
import math
import re
import time
import traceback
from dataclasses import dataclass, field
from typing import Callable

import casadi as ca
import mpmath
import numpy as np
import sympy as sp

from ..models import aerodynamics, angular_motion

from .. import theory
from ..case import paper_case

__all__ = [
    "Step", "Check", "Discrepancy", "DerivationResult", "DERIVATIONS",
    "derivation_names", "run_derivation", "verify_all", "latex_document",
    "derive_eq6_first_integral", "derive_eq8_quasi_steady_precession",
    "derive_eq9_angle_of_attack", "derive_eq10_11_small_angle", "derive_eq13_xi_rate",
    "derive_eq14_lift", "derive_eq15_17_transverse_velocity", "derive_eq18_precession_slope",
    "derive_eq19_20_precession_angle", "derive_eq23_dispersion_velocity",
    "derive_eq24_26_lift_curve", "derive_appendix_a_real_part",
    "derive_appendix_a_inflection_points", "derive_appendix_a_first_average",
    "derive_appendix_a_large_k", "derive_appendix_b_change_of_variable",
    "derive_appendix_b_damping", "derive_eq27_31_cross_range",
]

FT = 0.3048

# --- result objects ---------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    """One step of a derivation: what is done and the sympy expression it gives."""

    text: str
    expression: object = None


@dataclass(frozen=True)
class Check:
    """One verification of a derivation.

    Attributes
    ----------
    text : str
        What is checked.
    passed : bool
    kind : str
        ``"symbolic"`` (an identity proved by sympy) or ``"numeric"`` (a
        comparison at sample points with an independent computation).
    detail : str
        The residual, or the largest error against the allowed one.
    """

    text: str
    passed: bool
    kind: str
    detail: str = ""

    def to_dict(self) -> dict:
        """The check for JSON: ``text``, ``passed``, ``kind``, ``detail``."""
        return {"text": self.text, "passed": bool(self.passed), "kind": self.kind,
                "detail": self.detail}


@dataclass(frozen=True)
class Discrepancy:
    """Where the printed paper differs from the derivation.

    Attributes
    ----------
    equation : str
        The printed equation, e.g. ``"Eq. 28"``.
    summary : str
        One line for ``rvcomp verify``.
    printed, derived : sympy expression or str
        The printed form (as READING.md reads the scan; a string when it is
        unreadable) and the derived one.
    correct : str
        ``"derived"`` or ``"printed"``: which is right.
    reason : str
        Why.
    """

    equation: str
    summary: str
    printed: object
    derived: object
    correct: str
    reason: str

    def to_dict(self) -> dict:
        """The discrepancy for JSON, the printed and derived forms as text."""
        return {"equation": self.equation, "summary": self.summary,
                "printed": _as_text(self.printed), "derived": _as_text(self.derived),
                "correct": self.correct, "reason": self.reason}


@dataclass(frozen=True)
class DerivationResult:
    """The outcome of one derivation.

    Attributes
    ----------
    name : str
        Registry name, e.g. ``"eq6_first_integral"``.
    title : str
    equations : tuple of str
        The paper's equations involved, e.g. ``("Eq. 3", "Eq. 6", "Eq. 7")``.
    steps : tuple of Step
    checks : tuple of Check
    discrepancies : tuple of Discrepancy
        Differences from the printed paper (empty when there are none).
    notes : tuple of str
        Remarks that are not discrepancies (scan garbles, approximations and
        the numbers they give).
    elapsed : float
        Wall time [s].
    """

    name: str
    title: str
    equations: tuple
    steps: tuple
    checks: tuple
    discrepancies: tuple = ()
    notes: tuple = ()
    elapsed: float = field(default=0.0, compare=False)

    @property
    def verified(self) -> bool:
        """Whether there is at least one check and every check passed."""
        return bool(self.checks) and all(c.passed for c in self.checks)

    @property
    def failed_checks(self) -> tuple:
        """The checks that did not pass (empty when the derivation is verified)."""
        return tuple(c for c in self.checks if not c.passed)

    @property
    def discrepancy(self) -> str | None:
        """The discrepancies with the printed paper in one line, or None."""
        if not self.discrepancies:
            return None
        return "; ".join(d.summary for d in self.discrepancies)

    def to_dict(self) -> dict:
        """``{name, title, equations, verified, discrepancy, checks, notes}`` for JSON."""
        return {
            "name": self.name, "title": self.title, "equations": list(self.equations),
            "verified": self.verified,
            "discrepancy": [d.to_dict() for d in self.discrepancies] or None,
            "checks": [c.to_dict() for c in self.checks],
            "notes": list(self.notes),
            "elapsed_s": self.elapsed,
        }


def _as_text(obj) -> str:
    if isinstance(obj, str):
        return obj
    if isinstance(obj, (tuple, list)):
        return ", ".join(_as_text(o) for o in obj)
    return sp.sstr(obj)


class _Record:
    """Collects the steps and checks of a derivation while it runs."""

    def __init__(self, name: str, title: str, equations: tuple):
        self.name, self.title, self.equations = name, title, tuple(equations)
        self.steps: list[Step] = []
        self.checks: list[Check] = []
        self.discrepancies: list[Discrepancy] = []
        self.notes: list[str] = []
        self.start = time.perf_counter()

    def step(self, text: str, expression=None):
        self.steps.append(Step(text, expression))
        return expression

    def identity(self, text: str, residual, *simplifiers) -> bool:
        """Check that ``residual`` reduces to zero under ``simplifiers`` applied in turn."""
        r = sp.sympify(residual)
        for simplify in simplifiers or (sp.expand,):
            r = simplify(r)
        passed = r == 0
        detail = "residual reduces to 0" if passed else f"residual {sp.sstr(r)[:300]}"
        self.checks.append(Check(text, bool(passed), "symbolic", detail))
        return bool(passed)

    def close(self, text: str, computed, expected, rtol: float = 0.0, atol: float = 0.0,
              what: str = "points") -> bool:
        """Check ``|computed − expected| ≤ atol + rtol |expected|`` element-wise."""
        computed = np.atleast_1d(np.asarray(computed, dtype=complex)).ravel()
        expected = np.broadcast_to(np.asarray(expected, dtype=complex).ravel()
                                   if np.ndim(expected) else expected, computed.shape)
        error = np.abs(computed - expected)
        allowed = np.broadcast_to(np.ravel(atol) if np.ndim(atol) else atol,
                                  computed.shape) + rtol * np.abs(expected)
        finite = bool(np.all(np.isfinite(computed)) and np.all(np.isfinite(expected)))
        passed = finite and bool(np.all(error <= allowed))
        worst = int(np.argmax(error - allowed)) if finite else 0
        detail = (f"largest error {error[worst]:.3g} (allowed {allowed[worst]:.3g}) "
                  f"over {computed.size} {what}" if finite else "non-finite value")
        self.checks.append(Check(text, passed, "numeric", detail))
        return passed

    def condition(self, text: str, passed: bool, detail: str) -> bool:
        self.checks.append(Check(text, bool(passed), "numeric", detail))
        return bool(passed)

    def discrepancy(self, equation, summary, printed, derived, correct, reason) -> None:
        self.discrepancies.append(Discrepancy(equation, summary, printed, derived, correct,
                                              reason))

    def note(self, text: str) -> None:
        self.notes.append(text)

    def result(self) -> DerivationResult:
        return DerivationResult(self.name, self.title, self.equations, tuple(self.steps),
                                tuple(self.checks), tuple(self.discrepancies),
                                tuple(self.notes), time.perf_counter() - self.start)


#: Registry: name -> derivation function, in the paper's order.
DERIVATIONS: dict[str, Callable[[], DerivationResult]] = {}


def _derivation(name: str, title: str, equations: tuple):
    """Register a derivation; the function receives its :class:`_Record`."""
    def decorate(body):
        @functools.wraps(body)
        def run() -> DerivationResult:
            record = _Record(name, title, equations)
            body(record)
            return record.result()
        run.derivation_name = name
        run.equations = tuple(equations)
        DERIVATIONS[name] = run
        return run
    return decorate


def derivation_names() -> tuple:
    """The registered derivation names, in the paper's order."""
    return tuple(DERIVATIONS)


def run_derivation(name: str) -> DerivationResult:
    """Run one derivation by name; an exception becomes a failed check, not a crash."""
    if name not in DERIVATIONS:
        raise KeyError(f"unknown derivation {name!r}; known: {', '.join(DERIVATIONS)}")
    func = DERIVATIONS[name]
    start = time.perf_counter()
    try:
        return func()
    except Exception as exc:  # a failing step is a result to report, not a crash
        where = traceback.extract_tb(exc.__traceback__)[-1]
        check = Check("the derivation ran to the end", False, "symbolic",
                      f"{type(exc).__name__}: {exc} (line {where.lineno})")
        return DerivationResult(name, func.__doc__.strip().splitlines()[0] if func.__doc__
                                else name, func.equations, (), (check,),
                                elapsed=time.perf_counter() - start)


def verify_all(names=None) -> list[DerivationResult]:
    """Run the derivations (all, or those named) and return their results in order."""
    chosen = derivation_names() if names is None else tuple(names)
    return [run_derivation(name) for name in chosen]


# --- symbols ----------------------------------------------------------------------------

t = sp.Symbol("t", real=True)
theta, theta0 = sp.symbols("theta theta_0", positive=True)
psidot, psiddot, thetadot = sp.symbols("psidot psiddot thetadot", real=True)
mu, p, pr, xi, omega, nu = sp.symbols("mu p p_r xi omega nu", positive=True)
c = sp.Symbol("c", positive=True)           # cos θ, 0 < c ≤ 1
x, X, y, K, eps = sp.symbols("x X y K epsilon", positive=True)
H, u, gamma, rho0, rho1 = sp.symbols("H u gamma rho_0 rho_1", positive=True)
m, I, Ix, x_st, S, d, l, kx = sp.symbols("m I I_x x_st S d l k_x", positive=True)
C_Na, C_A, q = sp.symbols("C_N_alpha C_A q", positive=True)
C_md = sp.Symbol("C_md", real=True)         # C_mq + C_mα̇, the pitch-damping sum
b = sp.Symbol("b", positive=True)
h0, h1, x1 = sp.symbols("h_0 h_1 x_1", positive=True)
G = sp.Symbol("G")
MODES = ("positive", "negative")
SIGN = {"positive": 1, "negative": -1}


# --- numerical models the derivations are checked against ------------------------------


@functools.lru_cache(maxsize=None)
def _euler_accelerations() -> ca.Function:
    """θ̈, ψ̈ of :func:`rvcomp.models.angular_motion.euler_angle_accelerations` as a CasADi Function."""
    args = ca.SX.sym("theta"), ca.SX.sym("theta_dot"), ca.SX.sym("psi_dot"), \
        ca.SX.sym("omega2"), ca.SX.sym("nu"), ca.SX.sym("mu_p")
    return ca.Function("euler_angle_accelerations", list(args),
                       list(angular_motion.euler_angle_accelerations(*args)))


def _model_accelerations(theta_, theta_dot, psi_dot, omega2, nu_, mu_p):
    """Evaluate the CasADi θ̈, ψ̈ at arrays of points (broadcast)."""
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                   (theta_, theta_dot, psi_dot, omega2, nu_, mu_p)))
    n = arrays[0].size
    out = _euler_accelerations().map(n)(*(a.reshape(1, -1) for a in arrays))
    return tuple(np.asarray(o).reshape(arrays[0].shape) for o in out)


@functools.lru_cache(maxsize=None)
def _linearised_modes() -> ca.Function:
    """The Jacobian of the complex-angle model (``axis_acceleration``) at ζ = 0.

    Returns a Function (ω², ν, μp) -> 4x4 matrix of d(ζ, ζ̇)/dt with respect to
    (Re ζ, Im ζ, Re ζ̇, Im ζ̇): its eigenvalues are the two precession modes.
    """
    state = ca.SX.sym("zeta", 4)
    omega2, nu_, mu_p = ca.SX.sym("omega2"), ca.SX.sym("nu"), ca.SX.sym("mu_p")
    zr, zi, zr_dot, zi_dot = ca.vertsplit(state)
    cos_theta = ca.sqrt(1 - zr**2 - zi**2)
    axis = ca.vertcat(cos_theta, zr, zi)
    axis_rate = ca.vertcat(-(zr * zr_dot + zi * zi_dot) / cos_theta, zr_dot, zi_dot)
    accel = angular_motion.axis_acceleration(axis, axis_rate, ca.DM([1, 0, 0]), omega2, nu_, mu_p)
    rhs = ca.vertcat(zr_dot, zi_dot, accel[1], accel[2])
    jac = ca.substitute(ca.jacobian(rhs, state), state, ca.DM.zeros(4))
    return ca.Function("linearised_modes", [omega2, nu_, mu_p], [jac])


def _mode_eigenvalues(xi_, nu_=0.0):
    """Eigenvalues of the linearised CasADi model with p_r = 1 (μp = 2), ω² = ξ.

    Returns (positive mode, negative mode): the eigenvalue with the larger and
    the smaller |imaginary part|, i.e. |ψ̇+| = 1 + x and |ψ̇−| = x − 1.
    """
    values = np.linalg.eigvals(np.array(_linearised_modes()(xi_, nu_, 2.0)))
    values = values[np.argsort(-np.abs(values.imag))]
    return values[0], values[2]


_RAMP_START_XI = 1e-6
_RAMP_END_XI = 24.0         # x from 1 to 5
_RAMP_TIME = 20.0           # e-folding time of ξ in units of 1/p_r, so K = 2 p_r T = 40


@functools.lru_cache(maxsize=None)
def _slow_ramp_integrator(points: int = 401) -> ca.Function:
    """CVODES over Eqs. 2-3 (the CasADi Euler-angle model) while ξ grows as exp(t/T).

    Units p_r = 1, so μp = 2, ω² = ξ, and Eq. 13's dξ/ξ = dt/T with
    T = H/(u sin γ), i.e. K = 2T. The damping of Eqs. B1-B2 is ν = ν_1 ξ (ν
    is proportional to density, as ξ is). States θ, θ̇, ψ, ψ̇, ln ξ; time
    scaled to [0, 1]; parameters T, ν_1, the final time.
    """
    state = ca.SX.sym("state", 5)
    ramp_time, nu1, final_time = ca.SX.sym("T"), ca.SX.sym("nu1"), ca.SX.sym("tf")
    xi_ = ca.exp(state[4])
    theta_ddot, psi_ddot = angular_motion.euler_angle_accelerations(
        state[0], state[1], state[3], xi_, nu1 * xi_, 2.0)
    rhs = ca.vertcat(state[1], theta_ddot, state[3], psi_ddot, 1 / ramp_time) * final_time
    dae = {"x": state, "p": ca.vertcat(ramp_time, nu1, final_time), "ode": rhs}
    grid = np.linspace(0.0, 1.0, points).tolist()
    return ca.integrator("slow_ramp", "cvodes", dae, 0.0, grid,
                         {"reltol": 1e-10, "abstol": 1e-12, "max_num_steps": 200000})


@functools.lru_cache(maxsize=None)
def _slow_ramp(theta0_: float, mode: str, damping_b: float = 0.0) -> dict:
    """The exact motion through a slow growth of ξ, from exoatmospheric rest or coning.

    ``mode = "negative"``: zero coning, θ̇ = ψ̇ = 0 (Fig. 3c);
    ``"positive"``: symmetric coning at ψ̇ = μp/cos θ_0 (Fig. 3d).
    ``damping_b`` is the b of Eq. B4, ν_1 = 2b/T.
    """
    psi_rate0 = 0.0 if mode == "negative" else 2.0 / math.cos(theta0_)
    final_time = _RAMP_TIME * math.log(_RAMP_END_XI / _RAMP_START_XI)
    out = _slow_ramp_integrator()(
        x0=[theta0_, 0.0, 0.0, psi_rate0, math.log(_RAMP_START_XI)],
        p=[_RAMP_TIME, 2.0 * damping_b / _RAMP_TIME, final_time])
    states = np.array(out["xf"])
    xi_ = np.exp(states[4])
    return {"xi": xi_, "x": np.sqrt(1 + xi_), "theta": states[0], "theta_rate": states[1],
            "psi": states[2], "psi_rate": states[3], "K": 2.0 * _RAMP_TIME,
            "x_start": math.sqrt(1 + _RAMP_START_XI)}


def _dot_notation(expr):
    """θ(t), ψ(t) and their time derivatives written as θ, θ̇, θ̈, ψ̇, ψ̈ (for display)."""
    th_f, ps_f = sp.Function("theta")(t), sp.Function("psi")(t)
    return expr.subs({th_f.diff(t, 2): sp.Symbol("thetaddot"), ps_f.diff(t, 2): psiddot}).subs(
        {th_f.diff(t): thetadot, ps_f.diff(t): psidot}).subs({th_f: theta, ps_f: sp.Symbol("psi")})


def _split_logs(expr):
    """Expand every logarithm after factoring its argument: ln(1 + y/2) → ln(y + 2) − ln 2."""
    return sp.expand(expr.replace(sp.log, lambda arg: sp.expand_log(sp.log(sp.factor(arg)),
                                                                    force=True)))


def _mp(expr, *args):
    """Lambdify a sympy expression for mpmath."""
    return sp.lambdify(args, expr, modules="mpmath")


def _np(expr, *args):
    """Lambdify a sympy expression for numpy."""
    return sp.lambdify(args, expr, modules="numpy")


def _paper_numbers() -> dict:
    """The paper's case in SI, with H = 20 kft as the paper takes it."""
    case = paper_case()
    v, e = case.vehicle, case.entry
    return {
        "case": case, "m": v.mass, "I": v.transverse_inertia, "I_x": v.roll_inertia,
        "x_st": v.static_margin, "S": v.reference_area, "d": v.reference_diameter,
        "C_A": v.axial_force_coefficient, "C_N_alpha": v.normal_force_slope,
        "u": e.speed, "gamma": e.flight_path_angle, "p": e.roll_rate,
        "theta_0": e.angle_of_attack, "h_0": e.altitude, "H": 20e3 * FT,
        "p_r": float(theory.reduced_roll_rate(e.roll_rate, v.roll_inertia,
                                              v.transverse_inertia)),
    }


# --- the dispersion integral, independently by mpmath quadrature -----------------------
#
# Negative precession in y = x − 1 (Eq. A1 to A3): G(Y) = −iK ∫_0^Y F(y) e^{iψ(y)} dy with
# ψ(y) = K[ln(1 + y/2) − y] and F(y) = sqrt(1 + y) times optional factors (Eq. 25, Eq. B6).


def _psi_negative(K_, y_):
    return K_ * (mpmath.log(1 + y_ / 2) - y_)


def _dispersion_integral(K_: float, upper: float, amplitude=None) -> complex:
    """G(Y) of Eq. A1 at Y = ``upper``, amplitude F(y) (default sqrt(1 + y)), by mpmath."""
    K_, upper = mpmath.mpf(K_), mpmath.mpf(upper)
    F = amplitude or (lambda y_: mpmath.sqrt(1 + y_))
    # Nodes every quarter oscillation keep each panel free of sign changes.
    panels = max(2, int(float(K_ * upper) / (math.pi / 2)) + 2)
    nodes = mpmath.linspace(0, upper, panels)
    real = mpmath.quad(lambda y_: F(y_) * mpmath.sin(_psi_negative(K_, y_)), nodes)
    imag = mpmath.quad(lambda y_: F(y_) * mpmath.cos(_psi_negative(K_, y_)), nodes)
    # −iK e^{iψ} = K sin ψ − iK cos ψ.
    return complex(K_ * real, -K_ * imag)


def _solve_psi(K_, target):
    """y ≥ 0 where ψ(y) = target (ψ decreases monotonically from 0)."""
    return mpmath.findroot(lambda y_: _psi_negative(K_, y_) - target,
                           (0, 4 * abs(target) / K_ + 4), solver="illinois")


def _inflection_points(K_: float, count: int, part: str = "v", amplitude_sym=None) -> list:
    """The first ``count`` points y_n where v'' = 0 (``part="v"``) or w'' = 0 (``"w"``).

    v' = K F sin ψ and w' = −K F cos ψ (Eq. A4), differentiated by sympy;
    each root is bracketed between ψ = −(2n−1)π/2 and ψ = −nπ (v) or between
    ψ = −nπ and −nπ − π/2 (w), where Eq. A5 puts it.
    """
    amplitude_sym = sp.sqrt(1 + y) if amplitude_sym is None else amplitude_sym
    psi_y = K * (sp.log(1 + y / 2) - y)
    trig = sp.sin if part == "v" else sp.cos
    second = sp.diff(amplitude_sym * trig(psi_y), y)
    f2 = _mp(second.subs(K, K_), y)
    points = []
    for n in range(1, count + 1):
        start = -(2 * n - 1) * mpmath.pi / 2 if part == "v" else -n * mpmath.pi
        lo, hi = _solve_psi(K_, start), _solve_psi(K_, start - mpmath.pi / 2)
        points.append(float(mpmath.findroot(f2, (lo, hi), solver="illinois")))
    return points


def _average_over_inflections(values) -> tuple[float, float]:
    """The centre of the oscillation of v from its values at successive inflection points.

    Successive inflection values straddle the mean (Fig. A1); the [1, 2, 1]/4
    filter over the last three cancels the alternation to second order. The
    spread is the change of that estimate from the previous triple.
    """
    v = np.asarray(values, dtype=float)
    last = 0.25 * (v[-3] + 2 * v[-2] + v[-1])
    previous = 0.25 * (v[-4] + 2 * v[-3] + v[-2])
    return float(last), float(abs(last - previous))


def _average_g(K_: float, amplitude_sym=None, count: int = 8) -> tuple[float, float]:
    """Re Ḡ as Appendix A defines it (values of v at the inflection points), by mpmath."""
    amplitude_sym = sp.sqrt(1 + y) if amplitude_sym is None else amplitude_sym
    F = _mp(amplitude_sym, y)
    ys = _inflection_points(K_, count, "v", amplitude_sym)
    return _average_over_inflections([_dispersion_integral(K_, yn, F).real for yn in ys])


# --- Eqs. 3, 6, 7 -----------------------------------------------------------------------


@_derivation("eq6_first_integral", "Eq. 6 as a first integral of Eq. 3; the constants of Eq. 7",
             ("Eq. 2", "Eq. 3", "Eq. 6", "Eq. 7"))
def derive_eq6_first_integral(r: _Record) -> None:
    """Eq. 6 integrates Eq. 3 without yaw damping; Eq. 7's constants from the two entry motions.

    With W = ψ̇ sin θ taken as a function of θ along the motion (d/dt = θ̇ d/dθ),
    Eq. 3 with M_ψ̇ = 0 is θ̇ (dW/dθ + W cot θ − μp) = 0, a linear first-order
    equation that sympy solves: W sin θ + μp cos θ = C, i.e. Eq. 6. The
    constant follows from the exoatmospheric motion: Eq. 2 with ω = 0 and
    θ̈ = θ̇ = 0 has the steady solutions ψ̇ = 0 (no coning, negative precession)
    and ψ̇ = μp/cos θ_0 (symmetric coning, positive precession).
    """
    th, ps = sp.Function("theta")(t), sp.Function("psi")(t)

    def eq3_left(rate):
        return sp.diff(rate * sp.sin(th), t) + th.diff(t) * rate * sp.cos(th) \
            - mu * p * th.diff(t)

    eq3 = eq3_left(ps.diff(t))
    r.step("Eq. 3 without yaw damping (M_ψ̇ = 0): left side = 0", sp.Eq(_dot_notation(eq3), 0))
    W = sp.Function("W")
    ode = sp.Eq(W(theta).diff(theta) + W(theta) * sp.cos(theta) / sp.sin(theta) - mu * p, 0)
    r.step("with W(θ) = ψ̇ sin θ along the motion, d/dt = θ̇ d/dθ: Eq. 3 / θ̇ is linear in W",
           ode)
    r.identity("Eq. 3 with ψ̇ = W(θ)/sin θ is θ̇ times that linear equation",
               eq3_left(W(th) / sp.sin(th)) - th.diff(t) * ode.lhs.subs(theta, th),
               sp.expand, lambda e: sp.expand(e.doit()))
    solution = r.step("sympy dsolve", sp.dsolve(ode, W(theta)))
    C1 = sp.Symbol("C1")
    wsym = sp.Symbol("W")
    constant = sp.solve(sp.Eq(wsym, solution.rhs), C1)[0].subs(wsym, psidot * sp.sin(theta))
    r.step("solved for the integration constant, with W = ψ̇ sin θ", sp.Eq(C1, constant))
    eq6_printed = psidot * sp.sin(theta)**2 + mu * p * sp.cos(theta)
    r.identity("the constant is the printed left side of Eq. 6", constant - eq6_printed)
    eq6_t = ps.diff(t) * sp.sin(th)**2 + mu * p * sp.cos(th)
    r.identity("back by differentiation: d/dt(Eq. 6) = sin θ × (Eq. 3)",
               sp.diff(eq6_t, t) - sp.sin(th) * eq3)

    # Numerically: the CasADi model conserves Eq. 6 (dC/dt = 0) at arbitrary states.
    dC = sp.diff(eq6_t, t).subs({ps.diff(t, 2): psiddot}).subs(
        {ps.diff(t): psidot, th.diff(t): thetadot}).subs(th, theta)
    dC_f = _np(dC, theta, thetadot, psidot, psiddot, mu, p)
    rng = np.random.default_rng(6)
    th_s, thd_s, psd_s = rng.uniform(0.05, 1.4, 12), rng.uniform(-2, 2, 12), rng.uniform(-3, 3, 12)
    om2_s, mup_s = rng.uniform(0.1, 20, 12), rng.uniform(0.2, 3, 12)
    _, psdd_s = _model_accelerations(th_s, thd_s, psd_s, om2_s, 0.0, mup_s)
    scale = np.abs(psdd_s) + np.abs(psd_s * thd_s) + mup_s * np.abs(thd_s)
    r.close("the CasADi Eqs. 2-3 (ν = 0) keep d/dt(Eq. 6) = 0 at 12 random states",
            dC_f(th_s, thd_s, psd_s, psdd_s, mup_s, 1.0) / scale, 0.0, atol=1e-13,
            what="states")

    # Eq. 7: the constants of the two limiting motions.
    steady = sp.expand(mu * p * psidot * sp.sin(theta0)
                       - psidot**2 * sp.sin(theta0) * sp.cos(theta0))
    r.step("Eq. 2 exoatmospheric (ω = 0), θ̈ = θ̇ = 0 at θ_0", sp.Eq(steady, 0))
    rates = sorted(sp.solve(steady, psidot), key=lambda e: e != 0)
    r.step("steady precession rates: ψ̇ = 0 (no coning) and the coning rate", rates)
    r.identity("the coning rate is μp/cos θ_0 (Fig. 3d)", rates[1] - mu * p / sp.cos(theta0),
               sp.cancel)
    printed7 = {"positive": mu * p * (1 / sp.cos(theta0) - sp.cos(theta)),
                "negative": mu * p * (sp.cos(theta0) - sp.cos(theta))}
    for mode, rate in (("negative", rates[0]), ("positive", rates[1])):
        const = eq6_printed.subs({psidot: rate, theta: theta0})
        eq7 = sp.solve(sp.Eq(eq6_printed, const), psidot)[0] * sp.sin(theta)**2
        r.step(f"{mode} precession: constant of Eq. 6 and ψ̇ sin²θ", (const, eq7))
        power = "-1" if mode == "positive" else "+1"
        r.identity(f"Eq. 7, {mode} precession: ψ̇ sin²θ = μp[(cos θ_0)^({power}) − cos θ]",
                   (eq7 - printed7[mode]).subs(sp.sin(theta0)**2, 1 - sp.cos(theta0)**2),
                   sp.expand, sp.cancel)

    # The exact simulation of the paper's case (zero coning) keeps the negative constant.
    result = _paper_simulation()
    e, v = result.case.entry, result.case.vehicle
    mu_p = v.inertia_ratio * e.roll_rate
    r.close("exact simulation of the paper's case: ψ̇ sin²θ + μp cos θ stays μp cos θ_0",
            result.eq6_constant / mu_p, math.cos(e.angle_of_attack), atol=1e-6,
            what="output points")
    r.note("The scan prints the exponent of Eq. 7 as '−τ/2'; it is ∓1 (READING.md), "
           "as derived here.")


@functools.lru_cache(maxsize=1)
def _paper_simulation():
    from ..simulation import simulate
    return simulate(paper_case())


# --- Eq. 8 --------------------------------------------------------------------------------


def _eq8_rates() -> dict:
    """ψ̇± solved from Eq. 2 quasi-steady with Eq. 5 (c = cos θ)."""
    quasi_steady = mu * p * psidot * sp.sin(theta) - psidot**2 * sp.sin(theta) * sp.cos(theta) \
        + omega**2 * sp.sin(theta)
    quadratic = sp.expand(sp.cancel(quasi_steady / sp.sin(theta))).subs(
        {mu * p: 2 * pr, omega**2: xi * pr**2}).subs(sp.cos(theta), c)
    roots = sp.solve(quadratic, psidot)
    roots = sorted(roots, key=lambda e: float(e.subs({pr: 1, c: sp.Rational(1, 2), xi: 1})))
    return {"quasi_steady": quasi_steady, "quadratic": quadratic,
            "negative": roots[0], "positive": roots[1]}


def _eq8_printed(mode: str):
    return pr / c * (1 + SIGN[mode] * sp.sqrt(1 + xi * c))


@_derivation("eq8_quasi_steady_precession", "Eq. 8 from Eq. 2 with θ̈ = θ̇ = 0 and Eq. 5",
             ("Eq. 2", "Eq. 5", "Eq. 8"))
def derive_eq8_quasi_steady_precession(r: _Record) -> None:
    """Eq. 8: the quasi-steady precession rates, roots of the quadratic that Eq. 2 becomes.

    Eq. 2 with θ̈ = θ̇ = 0 and M(θ)/I = −ω² sin θ, divided by sin θ, is
    ψ̇² cos θ − μp ψ̇ − ω² = 0; with μp = 2p_r and ω² = ξ p_r² its roots are
    (p_r/cos θ)(1 ± sqrt(1 + ξ cos θ)).
    """
    rates = _eq8_rates()
    r.step("Eq. 2 with θ̈ = θ̇ = 0 and Eq. 5 (all terms on the left)",
           sp.Eq(rates["quasi_steady"], 0))
    r.step("divided by sin θ, with μp = 2p_r, ω² = ξ p_r², c = cos θ", sp.Eq(rates["quadratic"], 0))
    r.step("sympy solve: the two roots", (rates["positive"], rates["negative"]))
    for mode in MODES:
        which = "upper" if mode == "positive" else "lower"
        r.identity(f"the {mode} root is the printed Eq. 8 with the {which} sign",
                   rates[mode] - _eq8_printed(mode), sp.expand)
    # Numerically: the CasADi Eq. 2 has θ̈ = 0 at θ̇ = 0 and ψ̇ from Eq. 8.
    grid_theta = np.radians([5.0, 20.0, 45.0, 60.0, 80.0])
    grid_xi = np.array([0.1, 1.0, 10.0, 100.0])
    T, XI = np.meshgrid(grid_theta, grid_xi)
    pr_value = 0.4817
    for mode in MODES:
        rate = _np(rates[mode], pr, xi, c)(pr_value, XI, np.cos(T))
        theta_ddot, _ = _model_accelerations(T, 0.0, rate, XI * pr_value**2, 0.0, 2 * pr_value)
        r.close(f"CasADi Eq. 2 gives θ̈ = 0 on the {mode} Eq. 8 rate (θ 5-80 deg, ξ to 100)",
                theta_ddot / (XI * pr_value**2 * np.sin(T)), 0.0, atol=1e-13)
        r.close(f"rvcomp.theory.precession_rate_exact is the derived {mode} rate",
                theory.precession_rate_exact(XI, T, pr_value, mode), rate, rtol=1e-13)


# --- Eq. 9 --------------------------------------------------------------------------------


def _eq9_derived() -> dict:
    """2 cos θ (cos θ_0)^(∓1) from Eq. 7 with Eq. 8 substituted."""
    T0 = sp.Symbol("T_0", positive=True)   # (cos θ_0)^(∓1)
    rates = _eq8_rates()
    out = {}
    for mode in MODES:
        eq7 = sp.Eq(rates[mode] * (1 - c**2), 2 * pr * (T0 - c))
        T_solved = sp.solve(eq7, T0)[0]
        out[mode] = {"eq7": eq7, "T": T_solved, "lhs": sp.expand(2 * c * T_solved)}
    return out


def _eq9_theta(xi_, theta0_, mode: str):
    """θ solving Eq. 9 (derived form) for arrays of ξ, by bisection on cos θ in [cos θ_0, 1]."""
    derived = _eq9_derived()[mode]["lhs"]
    rhs = _np(derived, c, xi)
    c0 = math.cos(theta0_)
    power = 1.0 / c0 if mode == "positive" else c0
    xi_ = np.asarray(xi_, dtype=float)
    lo, hi = np.full(xi_.shape, c0), np.ones(xi_.shape)
    # residual(c) = 2c (cos θ0)^(∓1) − [1 + c² ± sqrt(1 + ξc) sin²θ]: opposite signs at the ends.
    sign_lo = np.sign(2 * c0 * power - rhs(c0, xi_))
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        same = np.sign(2 * mid * power - rhs(mid, xi_)) == sign_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return np.arccos(0.5 * (lo + hi))


@_derivation("eq9_angle_of_attack", "Eq. 9 from Eqs. 7 and 8", ("Eq. 7", "Eq. 8", "Eq. 9"))
def derive_eq9_angle_of_attack(r: _Record) -> None:
    """Eq. 9: the quasi-steady angle of attack, from Eq. 8 substituted in Eq. 7.

    With T_0 = (cos θ_0)^(∓1), Eq. 7 reads ψ̇ sin²θ = 2p_r(T_0 − cos θ);
    substituting Eq. 8 and solving for T_0 gives 2 cos θ T_0 =
    1 + cos²θ ± sqrt(1 + ξ cos θ) sin²θ.
    """
    derived = _eq9_derived()
    for mode in MODES:
        sign = SIGN[mode]
        r.step(f"{mode}: Eq. 7 with Eq. 8 substituted (c = cos θ, T_0 = (cos θ_0)^({-sign}))",
               derived[mode]["eq7"])
        r.step(f"{mode}: solved for 2 c T_0", derived[mode]["lhs"])
        printed = 1 + c**2 + sign * sp.sqrt(1 + xi * c) * (1 - c**2)
        which = "upper" if sign > 0 else "lower"
        r.identity(f"equals the printed right side of Eq. 9, {which} sign",
                   derived[mode]["lhs"] - printed, sp.expand)
    # Numerically against the exact dynamics: a slow ramp of ξ through Eqs. 2-3 in CasADi,
    # from the two exoatmospheric motions at θ_0 = 60 deg (Fig. 4's case).
    theta0_ = math.radians(60.0)
    for mode in MODES:
        ramp = _slow_ramp(theta0_, mode)
        keep = ramp["xi"] > 1e-3
        quasi = _eq9_theta(ramp["xi"][keep], theta0_, mode)
        r.close(f"{mode}: the exact motion (CasADi, slow ξ ramp, θ_0 = 60 deg) follows Eq. 9",
                ramp["theta"][keep], quasi, rtol=1e-3)
        r.close(f"{mode}: rvcomp.theory.angle_of_attack_exact solves the derived Eq. 9",
                theory.angle_of_attack_exact(ramp["xi"][keep], theta0_, mode), quasi, rtol=1e-12)


# --- Eqs. 10 and 11 -----------------------------------------------------------------------


@_derivation("eq10_11_small_angle", "Eqs. 10 and 11 as the small-angle limits of Eqs. 9 and 8",
             ("Eq. 8", "Eq. 9", "Eq. 10", "Eq. 11"))
def derive_eq10_11_small_angle(r: _Record) -> None:
    """Eqs. 10-11: leading-order series of Eqs. 9 and 8 in θ and θ_0.

    θ = εa, θ_0 = εa_0: the ε² term of Eq. 9's residual is
    a² sqrt(1 + ξ) − a_0² for both modes, so θ/θ_0 = (1 + ξ)^(−1/4); the ε⁰ term
    of Eq. 8 is p_r(1 ± sqrt(1 + ξ)).
    """
    e, a, a0 = sp.symbols("varepsilon a a_0", positive=True)
    ratio = sp.Symbol("theta_ratio", positive=True)
    for mode in MODES:
        sign = SIGN[mode]
        power = 1 / sp.cos(e * a0) if mode == "positive" else sp.cos(e * a0)
        residual = 2 * sp.cos(e * a) * power - 1 - sp.cos(e * a)**2 \
            - sign * sp.sqrt(1 + xi * sp.cos(e * a)) * sp.sin(e * a)**2
        series = sp.series(residual, e, 0, 4).removeO()
        r.step(f"{mode}: Eq. 9 residual with θ = εa, θ_0 = εa_0, to order ε³", sp.factor(series))
        r.identity(f"{mode}: no ε⁰ or ε¹ term", series.coeff(e, 0) + series.coeff(e, 1))
        lead = series.coeff(e, 2)
        solution = [s for s in sp.solve(lead.subs(a, ratio * a0), ratio) if s.is_positive]
        r.step(f"{mode}: the ε² term = 0 solved for θ/θ_0", solution)
        r.identity(f"{mode}: θ/θ_0 = (1 + ξ)^(−1/4) (Eq. 10)",
                   solution[0] - (1 + xi)**sp.Rational(-1, 4), sp.expand)
        rate = _eq8_rates()[mode].subs(c, sp.cos(theta))
        rate_series = sp.series(rate, theta, 0, 3).removeO()
        r.step(f"{mode}: Eq. 8 to order θ²", rate_series)
        r.identity(f"{mode}: its θ⁰ term is p_r(1 {'+' if sign > 0 else '−'} sqrt(1 + ξ)) (Eq. 11)",
                   rate_series.coeff(theta, 0) - pr * (1 + sign * sp.sqrt(1 + xi)), sp.expand)
    # Numerically: the linearised CasADi model's modes have Eq. 11's precession rates.
    eq11 = {mode: _np(pr * (1 + SIGN[mode] * sp.sqrt(1 + xi)), pr, xi) for mode in MODES}
    xis = np.array([0.01, 0.5, 3.0, 30.0, 300.0])
    eig = np.array([_mode_eigenvalues(v_) for v_ in xis])
    r.close("the linearised CasADi model's mode frequencies are Eq. 11's |ψ̇+|, |ψ̇−| (p_r = 1)",
            np.abs(eig.imag).ravel(),
            np.abs(np.column_stack([eq11["positive"](1.0, xis),
                                    eq11["negative"](1.0, xis)])).ravel(),
            rtol=1e-9)
    eq10 = _np((1 + xi)**sp.Rational(-1, 4), xi)
    r.close("rvcomp.theory's small-angle θ and ψ̇± are the derived Eqs. 10-11",
            [*theory.angle_of_attack_small_angle(xis, 0.3),
             *theory.precession_rate_small_angle(xis, 0.7, "positive"),
             *theory.precession_rate_small_angle(xis, 0.7, "negative")],
            [*(0.3 * eq10(xis)), *eq11["positive"](0.7, xis), *eq11["negative"](0.7, xis)],
            rtol=1e-14)
    # And the exact motion from a 1 deg misalignment through a slow ramp follows Eq. 10.
    theta0_ = math.radians(1.0)
    for mode in MODES:
        ramp = _slow_ramp(theta0_, mode)
        r.close(f"{mode}: exact motion (CasADi, slow ramp, θ_0 = 1 deg) follows θ_0 (1 + ξ)^(−1/4)",
                ramp["theta"], theta0_ * eq10(ramp["xi"]), rtol=1e-3)
    large = math.radians(60.0)
    xis = np.linspace(0.0, 100.0, 401)
    worst = np.max(np.abs(large * eq10(xis) / _eq9_theta(xis, large, "negative") - 1))
    r.note(f"Fig. 4: for θ_0 = 60 deg, Eq. 10 departs from Eq. 9 (negative precession) by at "
           f"most {100 * worst:.1f} % for ξ ≤ 100.")


# --- Eq. 13 -------------------------------------------------------------------------------


@_derivation("eq13_xi_rate", "Eq. 13 from Eq. 12 and the definition of ξ",
             ("Eq. 5", "Eq. 12", "Eq. 13"))
def derive_eq13_xi_rate(r: _Record) -> None:
    """Eq. 13: dξ/ξ = (u sin γ/H) dt at constant speed and path angle.

    ξ = ω²/p_r² with ω² = C_Nα (ρu²/2) S x_st/I ∝ ρ, ρ = ρ_0 exp(z/H) (Eq. 12)
    and z measured downward, dz/dt = u sin γ.
    """
    z0 = sp.Symbol("z_0", real=True)
    rho = rho0 * sp.exp((z0 + u * sp.sin(gamma) * t) / H)
    xi_t = C_Na * (rho * u**2 / 2) * S * x_st / (I * pr**2)
    r.step("ξ(t) with Eq. 12 along the straight path z = z_0 + u sin γ t", xi_t)
    rate = sp.cancel(sp.diff(xi_t, t) / xi_t)
    r.step("d ln ξ/dt", rate)
    r.identity("d ln ξ/dt = u sin γ / H (Eq. 13)", rate - u * sp.sin(gamma) / H)
    # Numerically: the package's exponential atmosphere and ω² (rvcomp.models.straight_path).
    from ..case.atmosphere import ExponentialAtmosphere
    n = _paper_numbers()
    atm = ExponentialAtmosphere(2.6e-6, n["H"], n["h_0"])
    descent = n["u"] * math.sin(n["gamma"])
    times = np.linspace(0.0, 20.0, 9)
    step = 1e-3

    def log_xi(t_):
        omega2 = aerodynamics.pitch_frequency_squared(atm.density(n["h_0"] - descent * t_), n["u"],
                                                  n["C_N_alpha"], n["S"], n["x_st"], n["I"])
        return np.log(omega2 / n["p_r"]**2)

    numeric = (log_xi(times + step) - log_xi(times - step)) / (2 * step)
    r.close("finite-difference d ln ξ/dt from rvcomp's exponential atmosphere and ω²",
            numeric, _np(rate, u, gamma, H)(n["u"], n["gamma"], n["H"]), rtol=1e-6)


# --- Eq. 14 -------------------------------------------------------------------------------


@_derivation("eq14_lift", "Eq. 14: the lift per unit mass in terms of ξ",
             ("Eq. 5", "Eq. 14", "Eq. 24"))
def derive_eq14_lift(r: _Record) -> None:
    """Eq. 14: L/m = C_Lθ q S θ/m ≈ ξ p_r² l θ.

    C_L = C_N cos θ − C_A sin θ with C_N = C_Nα sin θ; to first order in θ and
    with C_A neglected (restored by Eqs. 24-26), C_Lθ = C_Nα, and
    q S = ω² I/(C_Nα x_st) from Eq. 5, so L/m = ω² I θ/(m x_st) = ξ p_r² l θ.
    """
    lift_coefficient = C_Na * sp.sin(theta) * sp.cos(theta) - C_A * sp.sin(theta)
    slope = sp.diff(lift_coefficient, theta).subs(theta, 0)
    r.step("C_L(θ) = C_Nα sin θ cos θ − C_A sin θ; its slope at θ = 0", slope)
    q_of_omega = sp.solve(sp.Eq(omega**2, C_Na * q * S * x_st / I), q)[0]
    r.step("q from ω² = C_Nα q S x_st / I (Eq. 5)", sp.Eq(q, q_of_omega))
    lift = (slope.subs(C_A, 0) * q * S * theta / m).subs(q, q_of_omega)
    eq14 = lift.subs(omega**2, xi * pr**2).subs(I, l * m * x_st)
    r.step("L/m = C_Lθ q S θ/m with C_A = 0, ω² = ξ p_r², I = l m x_st", eq14)
    r.identity("L/m = ξ p_r² l θ (Eq. 14)", eq14 - xi * pr**2 * l * theta, sp.cancel)
    ratio_series = sp.series((lift_coefficient / (C_Na * theta)).subs(C_A, 0), theta, 0, 4)
    r.step("the exact lift over Eq. 14's, C_A = 0: series in θ", ratio_series)
    coefficient = ratio_series.removeO().coeff(theta, 2)
    r.identity("the first correction is −(2/3)θ²", coefficient + sp.Rational(2, 3))
    # Numerically: the CasADi lift of rvcomp.models.straight_path against ξ p_r² l θ.
    n = _paper_numbers()
    thetas = np.array([1e-3, 3e-3, 1e-2, 3e-2])
    rho_, speed = 2.6e-6, n["u"]
    omega2 = aerodynamics.pitch_frequency_squared(rho_, speed, n["C_N_alpha"], n["S"], n["x_st"],
                                              n["I"])
    lift_model = np.array([
        float(aerodynamics.lift_coefficient_per_sin(math.cos(v_), n["C_N_alpha"], 0.0))
        * aerodynamics.dynamic_pressure(rho_, speed) * n["S"] * math.sin(v_)
        for v_ in thetas]) / n["m"]
    eq14_f = _np(xi * pr**2 * l * theta * (1 + coefficient * theta**2), xi, pr, l, theta)
    predicted = eq14_f(omega2 / n["p_r"]**2, n["p_r"], n["I"] / (n["m"] * n["x_st"]), thetas)
    r.close("CasADi lift / m = ξ p_r² l θ (1 − 2θ²/3) to O(θ⁴) (θ = 0.001 to 0.03 rad)",
            lift_model, predicted, rtol=1e-6)


# --- Eqs. 15 and 17 ---------------------------------------------------------------------


@_derivation("eq15_17_transverse_velocity",
             "Eq. 15 from Eqs. 1, 10, 13, 14; Eq. 17 by the change of variables of Eq. 16",
             ("Eq. 1", "Eq. 10", "Eq. 13", "Eq. 14", "Eq. 15", "Eq. 16", "Eq. 17"))
def derive_eq15_17_transverse_velocity(r: _Record) -> None:
    """Eqs. 15 and 17: Eq. 1 in ξ, then in x = sqrt(1 + ξ).

    Eq. 1's integrand (L/m) e^{iψ} dt with L/m = ξ p_r² l θ_0 (1 + ξ)^(−1/4)
    (Eqs. 10, 14) and dt = H dξ/(u sin γ ξ) (Eq. 13) gives Eq. 15; ξ = x² − 1,
    dξ = 2x dx turns (1 + ξ)^(−1/4) dξ into 2 sqrt(x) dx (Eq. 17).
    """
    dpsi = sp.Symbol("Delta_psi", real=True)
    integrand_t = (-sp.I * xi * pr**2 * l * theta0 * (1 + xi)**sp.Rational(-1, 4)
                   * sp.exp(sp.I * dpsi))
    r.step("Eq. 1 integrand, −(i/m) L e^{iψ}, with Eqs. 10 and 14", integrand_t)
    dt_dxi = H / (u * sp.sin(gamma) * xi)
    integrand_xi = sp.cancel(integrand_t * dt_dxi)
    r.step("times dt/dξ = H/(u sin γ ξ) (Eq. 13)", integrand_xi)
    prefactor15 = -sp.I * l * H * pr**2 * theta0 / (u * sp.sin(gamma))
    r.identity("= −(i l H p_r² θ_0/(u sin γ)) (1 + ξ)^(−1/4) e^{iΔψ}: Eq. 15",
               integrand_xi - prefactor15 * (1 + xi)**sp.Rational(-1, 4) * sp.exp(sp.I * dpsi),
               sp.expand)
    integrand_x = (integrand_xi.subs(xi, x**2 - 1) * sp.diff(x**2 - 1, x))
    r.step("ξ = x² − 1, dξ = 2x dx (Eq. 16); ξ = 0 is x = 1", sp.powsimp(integrand_x))
    prefactor17 = 2 * prefactor15
    r.identity("= −(2i l H p_r² θ_0/(u sin γ)) sqrt(x) e^{iΔψ}: Eq. 17",
               integrand_x - prefactor17 * sp.sqrt(x) * sp.exp(sp.I * dpsi), sp.powsimp,
               sp.expand)
    # Numerically: the three forms of the same integral agree (mpmath), with Δψ of Eq. 19.
    K_ = 1.68
    dpsi_x = lambda x_: -K_ * (mpmath.log(2) - 1 + x_ - mpmath.log(1 + x_))
    upper_xi = mpmath.mpf(8)
    form15 = mpmath.quad(lambda s: (1 + s)**-0.25 * mpmath.expj(dpsi_x(mpmath.sqrt(1 + s))),
                         mpmath.linspace(0, upper_xi, 12))
    form17 = 2 * mpmath.quad(lambda x_: mpmath.sqrt(x_) * mpmath.expj(dpsi_x(x_)),
                             mpmath.linspace(1, mpmath.sqrt(1 + upper_xi), 12))
    # The time form of Eq. 1: ξ = ξ_a exp(t/T), T = H/(u sin γ) = K/(2 p_r), p_r = 1.
    T_ = K_ / 2
    xi_a = mpmath.mpf("1e-12")
    t_end = T_ * mpmath.log(upper_xi / xi_a)
    def in_time(t_):
        xi_t = xi_a * mpmath.exp(t_ / T_)
        return xi_t * (1 + xi_t)**-0.25 * mpmath.expj(dpsi_x(mpmath.sqrt(1 + xi_t)))

    form1 = mpmath.quad(in_time, mpmath.linspace(0, t_end, 40)) / T_
    r.close("∫(1+ξ)^(−1/4)e^{iΔψ}dξ = 2∫sqrt(x)e^{iΔψ}dx = (1/T)∫ξ(1+ξ)^(−1/4)e^{iΔψ}dt "
            "(mpmath, K = 1.68, ξ to 8)", [complex(form17), complex(form1)], complex(form15),
            rtol=1e-9, what="forms")


# --- Eq. 18 -------------------------------------------------------------------------------


def _eq18_derived() -> dict:
    out = {}
    for mode in MODES:
        rate11 = pr * (1 + SIGN[mode] * x)          # Eq. 11 with sqrt(1 + ξ) = x
        dt_dx = H / (u * sp.sin(gamma) * xi) * sp.diff(x**2 - 1, x)
        slope = sp.factor(sp.cancel((rate11 * dt_dx).subs(xi, x**2 - 1)))
        out[mode] = {"rate": rate11, "dt_dx": dt_dx.subs(xi, x**2 - 1),
                     "slope": sp.factor(slope.subs(pr, K * u * sp.sin(gamma) / (2 * H)))}
    return out


@_derivation("eq18_precession_slope", "Eq. 18, both modes, from Eqs. 11, 13 and 16",
             ("Eq. 11", "Eq. 13", "Eq. 16", "Eq. 18", "Eq. 21"))
def derive_eq18_precession_slope(r: _Record) -> None:
    """Eq. 18: dψ±/dx = ψ̇± dt/dx = ±K x/(x ∓ 1).

    ψ̇± = p_r(1 ± x) (Eq. 11 with Eq. 16), dt = H dξ/(u sin γ ξ) (Eq. 13) and
    dξ = 2x dx: the factor (1 ± x)/(x² − 1) cancels to 1/(x − 1) or
    −1/(x + 1). The printed Eq. 18 is unreadable in the scan and, read with
    one overall minus sign, wrong for the positive mode.
    """
    derived = _eq18_derived()
    for mode in MODES:
        sign = SIGN[mode]
        r.step(f"{mode}: ψ̇ (Eq. 11, x = sqrt(1 + ξ)) and dt/dx (Eqs. 13, 16)",
               (derived[mode]["rate"], derived[mode]["dt_dx"]))
        r.step(f"{mode}: dψ/dx with p_r = K u sin γ/(2H) (Eq. 21)", derived[mode]["slope"])
        expected = K * x / (x - 1) if sign > 0 else -K * x / (x + 1)
        r.identity(f"{mode}: dψ/dx = {'+K x/(x − 1)' if sign > 0 else '−K x/(x + 1)'}",
                   derived[mode]["slope"] - expected, sp.cancel)
    printed_reading = -K * x / (x - 1)
    r.identity("the printed form read as −K x/(x ∓ 1) has the wrong sign for positive "
               "precession (it is minus the derived slope)",
               printed_reading + derived["positive"]["slope"], sp.cancel)
    # Numerically against the exact motion: the CasADi slow ramp (K = 40, θ_0 = 1 deg):
    # dψ/dx = ψ̇ / (dx/dt), dx/dt = ξ/(2xT) (p_r = 1).
    theta0_ = math.radians(1.0)
    for mode in MODES:
        ramp = _slow_ramp(theta0_, mode)
        keep = ramp["xi"] > 0.05
        dx_dt = ramp["xi"][keep] / (2 * ramp["x"][keep] * _RAMP_TIME)
        slope_f = _np(derived[mode]["slope"], K, x)
        r.close(f"{mode}: exact ψ̇/(dx/dt) from the CasADi slow ramp matches dψ/dx",
                ramp["psi_rate"][keep] / dx_dt, slope_f(ramp["K"], ramp["x"][keep]), rtol=2e-3)
        r.close(f"{mode}: rvcomp.theory.precession_angle_derivative is the derived slope",
                theory.precession_angle_derivative(ramp["x"][keep], 1.68, mode),
                slope_f(1.68, ramp["x"][keep]), rtol=1e-14)
    r.discrepancy(
        "Eq. 18", "printed Eq. 18 unreadable; one minus sign cannot fit both modes: "
        "dψ±/dx = ±K x/(x ∓ 1)",
        "−(2Hp_r/(u sin γ)) x/(x ≠ l)  [scan; plausibly −K x/(x ∓ 1)]",
        (derived["positive"]["slope"], derived["negative"]["slope"]), "derived",
        "Eq. 11 gives ψ̇+ = p_r(1 + x) > 0 and ψ̇− = p_r(1 − x) < 0 while x increases, so the "
        "two slopes have opposite signs; the paper's own Eqs. 19 and 20 differentiate to "
        "−K x/(x + 1) and +K x/(x − 1), and the exact CasADi motion agrees.")


# --- Eqs. 19 and 20 -------------------------------------------------------------------


@_derivation("eq19_20_precession_angle", "Eqs. 19 and 20 by integrating Eq. 18",
             ("Eq. 18", "Eq. 19", "Eq. 20", "Eq. 21"))
def derive_eq19_20_precession_angle(r: _Record) -> None:
    """Eqs. 19-20: Δψ−(x) from 1 to x and Δψ+(x) from 1 + ε to x, and back.

    The positive slope K x/(x − 1) is singular at x = 1, hence the lower limit
    1 + ε.
    """
    slopes = {mode: _eq18_derived()[mode]["slope"] for mode in MODES}
    neg = sp.integrate(slopes["negative"].subs(x, sp.Symbol("s", positive=True)),
                       (sp.Symbol("s", positive=True), 1, X))
    r.step("∫_1^X of −K x/(x + 1)", neg)
    printed19 = -K * (sp.log(2) - 1 + X - sp.log(1 + X))
    r.identity("equals Eq. 19", neg - printed19, sp.expand_log, sp.expand)
    pos = sp.integrate(slopes["positive"].subs(x, sp.Symbol("s", positive=True)),
                       (sp.Symbol("s", positive=True), 1 + eps, X))
    r.step("∫_{1+ε}^X of K x/(x − 1) (X > 1 + ε)", pos)
    printed20 = K * (X - 1 + sp.log(X - 1) - eps - sp.log(eps))
    r.identity("equals Eq. 20", pos - printed20, sp.expand_log, sp.expand)
    r.identity("back by differentiation: d(Eq. 19)/dX = −K X/(X + 1)",
               sp.diff(printed19, X) - slopes["negative"].subs(x, X), sp.cancel)
    r.identity("back by differentiation: d(Eq. 20)/dX = K X/(X − 1)",
               sp.diff(printed20, X) - slopes["positive"].subs(x, X), sp.cancel)
    r.identity("both vanish at their lower limits",
               printed19.subs(X, 1) + printed20.subs(X, 1 + eps), sp.expand)
    # Numerically: mpmath quadrature of Eq. 18 against the lambdified Eqs. 19-20.
    K_, eps_ = 1.68, 1e-3
    xs = [1.5, 2.0, 3.0, 5.0, 10.0]
    f19, f20 = _mp(printed19, K, X), _mp(printed20, K, X, eps)
    s18n, s18p = _mp(slopes["negative"], K, x), _mp(slopes["positive"], K, x)
    quad_n = [float(mpmath.quad(lambda s: s18n(K_, s), [1, v_])) for v_ in xs]
    quad_p = [float(mpmath.quad(lambda s: s18p(K_, s), [1 + eps_, 1.01, 1.1, v_])) for v_ in xs]
    r.close("rvcomp.theory.precession_angle is Eqs. 19 and 20",
            [*theory.precession_angle(np.array(xs), K_, "negative"),
             *theory.precession_angle(np.array(xs), K_, "positive", eps_)],
            [float(f19(K_, v_)) for v_ in xs] + [float(f20(K_, v_, eps_)) for v_ in xs],
            rtol=1e-13)
    r.close("mpmath ∫ Eq. 18 = Eqs. 19 and 20 (K = 1.68, ε = 0.001, X to 10)",
            quad_n + quad_p,
            [float(f19(K_, v_)) for v_ in xs] + [float(f20(K_, v_, eps_)) for v_ in xs],
            rtol=1e-12)
    # And against the exact motion: ψ(x) − ψ(x_start) along the CasADi slow ramp.
    theta0_ = math.radians(1.0)
    for mode, formula in (("negative", f19), ("positive", f20)):
        ramp = _slow_ramp(theta0_, mode)
        keep = ramp["xi"] > 0.05
        if mode == "negative":
            predicted = [float(formula(ramp["K"], v_)) for v_ in ramp["x"][keep]]
        else:
            predicted = [float(formula(ramp["K"], v_, ramp["x_start"] - 1))
                         for v_ in ramp["x"][keep]]
        r.close(f"{mode}: the exact precession angle of the CasADi slow ramp follows "
                f"Eq. {19 if mode == 'negative' else 20}",
                ramp["psi"][keep] - ramp["psi"][0], predicted, rtol=2e-3)


# --- Eqs. 22 and 23 ---------------------------------------------------------------------


@_derivation("eq23_dispersion_velocity", "Eq. 23 from Eqs. 17, 21, 22 and Ḡ = −2; its three forms",
             ("Eq. 17", "Eq. 21", "Eq. 22", "Eq. 23"))
def derive_eq23_dispersion_velocity(r: _Record) -> None:
    """Eq. 23: V = l p_r θ_0 G, so V̄− = −2 l p_r θ_0 = −I_x p θ_0/(m x_st) = −k_x² p θ_0/x_st.

    Eq. 17 is V = −(2i l H p_r² θ_0/(u sin γ)) J with J = ∫_1^x sqrt(x) e^{iΔψ} dx,
    and Eq. 22 defines G = −iK J; eliminating J with K = 2Hp_r/(u sin γ) leaves
    V = l p_r θ_0 G.
    """
    J = sp.Symbol("J")
    V17 = -2 * sp.I * l * H * pr**2 * theta0 / (u * sp.sin(gamma)) * J
    J_of_G = sp.solve(sp.Eq(G, -sp.I * K * J), J)[0]
    V = sp.cancel(V17.subs(J, J_of_G).subs(K, 2 * H * pr / (u * sp.sin(gamma))))
    r.step("Eq. 17 with J from Eq. 22 and K from Eq. 21", sp.Eq(sp.Symbol("V"), V))
    r.identity("V = l p_r θ_0 G", V - l * pr * theta0 * G, sp.expand)
    form1 = V.subs(G, -2)
    r.step("with Ḡ = −2 (Appendix A)", form1)
    form2 = form1.subs({l: I / (m * x_st), pr: mu * p / 2}).subs(mu, Ix / I)
    form3 = form2.subs(Ix, m * kx**2)
    r.identity("first form = −2 l p_r θ_0", form1 + 2 * l * pr * theta0)
    r.identity("second form: l = I/(m x_st), p_r = I_x p/(2I) give −I_x p θ_0/(m x_st)",
               form2 + Ix * p * theta0 / (m * x_st), sp.cancel)
    r.identity("third form: I_x = m k_x² gives −k_x² p θ_0/x_st",
               form3 + kx**2 * p * theta0 / x_st, sp.cancel)
    # Numerically: the paper's case.
    n = _paper_numbers()
    value = float(_np(form2, Ix, p, theta0, m, x_st)(n["I_x"], n["p"], n["theta_0"], n["m"],
                                                     n["x_st"]))
    r.close("paper's case: Eq. 23 = −2.90 ft/s (as printed, to its 3 digits)", value / FT, -2.90,
            atol=0.005)
    r.close("rvcomp.theory.dispersion_velocity_eq23 gives the same", value,
            theory.dispersion_velocity_eq23(n["I_x"], n["p"], n["theta_0"], n["m"], n["x_st"]),
            rtol=1e-12)
    first = float(_np(form1, l, pr, theta0)(n["I"] / (n["m"] * n["x_st"]), n["p_r"],
                                            n["theta_0"]))
    third = float(_np(form3, kx, p, theta0, x_st)(math.sqrt(n["I_x"] / n["m"]), n["p"],
                                                  n["theta_0"], n["x_st"]))
    r.close("the three forms agree numerically", [first, third], value, rtol=1e-12,
            what="forms")
    # Ḡ itself, from an independent mpmath quadrature of Eq. 22 (values at v'' = 0).
    g_bar, spread = _average_g(1.68)
    r.close(f"mpmath: the Appendix A average of Re G at K = 1.68 is the paper's −2.0 "
            f"(here {g_bar:.3f} ± {spread:.3f})", g_bar, -2.0, atol=0.05)
    uppers = np.array([0.7, 2.0, 5.0, 9.0])
    r.close("two independent quadratures of G: mpmath here, Gauss-Legendre in "
            "rvcomp.theory.dispersion_integral (K = 1.68)",
            theory.dispersion_integral(1.0 + uppers, 1.68),
            [_dispersion_integral(1.68, v_) for v_ in uppers], rtol=1e-9, atol=1e-12)
    theory_bar = theory.dispersion_integral_average(1.68, method="inflection", count=8).real
    r.close("rvcomp.theory's inflection-point average agrees with this one", theory_bar, g_bar,
            atol=1e-8)
    result = _paper_simulation()
    exact = result.mean_over_cycles(0, 3).real
    r.close("Eq. 23 is 12 % above the exact mean of v over the first three cycles, as the paper "
            "finds (−2.90 against −2.60 ft/s)", value / exact, 2.90 / 2.60, rtol=0.01)
    r.note(f"Exact simulation (paper's case, CVODES): mean v over the first three cycles "
           f"{exact / FT:.3f} ft/s (paper, Fig. 7: −2.60 ft/s); K = {result.K:.3f}.")


# --- Eqs. 24 to 26 ----------------------------------------------------------------------


@_derivation("eq24_26_lift_curve", "Eqs. 24-26: the lift-curve factor and its effect on Ḡ",
             ("Eq. 10", "Eq. 16", "Eq. 22", "Eq. 24", "Eq. 25", "Eq. 26"))
def derive_eq24_26_lift_curve(r: _Record) -> None:
    """Eqs. 24-26: C_L/C_N per unit angle = cos θ − C_A/C_Nα, θ = θ_0/sqrt(x), and Eq. 26.

    C_L = C_N cos θ − C_A sin θ with C_N = C_Nα sin θ; per unit angle
    (sin θ ≈ θ) and divided by C_Nα, cos θ − C_A/C_Nα (Eq. 24); Eqs. 10 and 16
    make θ = θ_0 x^(−1/2) (Eq. 25); with cos → 1 the factor is a constant and
    Ḡ = −2(1 − C_A/C_Nα) (Eq. 26).
    """
    factor24 = sp.cancel((C_Na * sp.sin(theta) * sp.cos(theta) - C_A * sp.sin(theta))
                         / (C_Na * sp.sin(theta)))
    r.step("C_L/(C_Nα sin θ)", factor24)
    r.identity("= cos θ − C_A/C_Nα (Eq. 24)", factor24 - (sp.cos(theta) - C_A / C_Na), sp.expand)
    theta_x = (theta0 * (1 + xi)**sp.Rational(-1, 4)).subs(xi, x**2 - 1)
    r.identity("Eq. 10 with Eq. 16: θ = θ_0/sqrt(x)", theta_x - theta0 / sp.sqrt(x), sp.powsimp)
    factor25 = factor24.subs(theta, theta_x)
    r.step("Eq. 25: the factor in the integrand of Eq. 22", factor25)
    eq26 = (-2 * l * pr * theta0 * factor25.subs(sp.cos(theta_x), 1)).subs(
        {l: I / (m * x_st), pr: Ix * p / (2 * I)})
    r.identity("with cos → 1: V̄− = −(I_x p θ_0/(m x_st))(1 − C_A/C_Nα) (Eq. 26)",
               eq26 + Ix * p * theta0 / (m * x_st) * (1 - C_A / C_Na), sp.expand)
    n = _paper_numbers()
    v26 = float(_np(eq26, Ix, p, theta0, m, x_st, C_A, C_Na)(
        n["I_x"], n["p"], n["theta_0"], n["m"], n["x_st"], n["C_A"], n["C_N_alpha"]))
    r.close("paper's case: Eq. 26 = −2.75 ft/s", v26 / FT, -2.75, atol=0.005)
    r.close("CasADi lift / (C_Nα q S sin θ) is the Eq. 24 factor",
            [float(aerodynamics.lift_coefficient_per_sin(math.cos(v_), n["C_N_alpha"], n["C_A"]))
             / n["C_N_alpha"] for v_ in (0.1, 0.35, 0.7)],
            [float(_np(factor24, theta, C_A, C_Na)(v_, n["C_A"], n["C_N_alpha"]))
             for v_ in (0.1, 0.35, 0.7)],
            rtol=1e-14)
    # Ḡ with the Eq. 25 factor in the integrand, by mpmath: the paper's −1.78 and −2.59 ft/s.
    amplitude = sp.sqrt(1 + y) * factor25.subs(x, 1 + y).subs(
        {theta0: n["theta_0"], C_A: n["C_A"], C_Na: n["C_N_alpha"]})
    g25, spread = _average_g(1.68, amplitude)
    r.close(f"mpmath: average of Re G with the Eq. 25 factor at K = 1.68 is the paper's −1.78 "
            f"(here {g25:.3f} ± {spread:.3f})", g25, -1.78, atol=0.01)
    result = _paper_simulation()
    g25_case, _ = _average_g(result.K, amplitude)
    v25 = n["I"] / (n["m"] * n["x_st"]) * n["p_r"] * n["theta_0"] * g25_case
    exact = result.mean_over_cycles(0, 3).real
    r.close(f"l p_r θ_0 Ḡ (Eq. 25 factor, case K = {result.K:.3f}) = {v25 / FT:.3f} ft/s matches "
            f"the exact mean of v, {exact / FT:.3f} ft/s (paper: −2.59 against −2.60)",
            v25, exact, rtol=0.01)


# --- Appendix A ---------------------------------------------------------------------------


def _psi_y():
    return K * (sp.log(1 + y / 2) - y)


@_derivation("appendix_a_real_part", "A1 from Eqs. 19 and 22; A3 as the real part of A1",
             ("Eq. 19", "Eq. 22", "Eq. A1", "Eq. A2", "Eq. A3"))
def derive_appendix_a_real_part(r: _Record) -> None:
    """A1-A3: G for negative precession; with y = x − 1, Re G = K ∫ sqrt(1+y) sin ψ dy.

    Δψ−(x) = K[ln(1 + x) − x + 1 − ln 2] (Eq. 19) is, with x = 1 + y,
    K[ln(1 + y/2) − y] = ψ(y); and Re(−i e^{iψ}) = sin ψ, Im(−i e^{iψ}) = −cos ψ.
    """
    dpsi19 = -K * (sp.log(2) - 1 + x - sp.log(1 + x))
    exponentA1 = K * (sp.log(1 + x) - x + 1 - sp.log(2))
    r.identity("the exponent of A1 is Δψ− of Eq. 19", dpsi19 - exponentA1, sp.expand)
    psi_of_y = sp.expand_log(exponentA1.subs(x, 1 + y), force=True)
    r.step("A2: x = 1 + y in the exponent", psi_of_y)
    r.identity("ψ(y) = K[ln(1 + y/2) − y]", psi_of_y - _psi_y(), _split_logs)
    psi_sym = sp.Symbol("psi", real=True)
    integrand = (-sp.I * K * sp.sqrt(x) * sp.exp(sp.I * psi_sym)).subs(x, 1 + y)
    parts = sp.expand_complex(integrand)
    real_part, imag_part = sp.re(parts), sp.im(parts)
    r.step("the integrand of A1 in y (dx = dy, limits 0 to Y): real and imaginary parts",
           (real_part, imag_part))
    r.identity("Re: K sqrt(1 + y) sin ψ (A3)", real_part - K * sp.sqrt(1 + y) * sp.sin(psi_sym))
    r.identity("Im: −K sqrt(1 + y) cos ψ", imag_part + K * sp.sqrt(1 + y) * sp.cos(psi_sym))
    # Numerically: the complex integral in x (A1) against the real integral in y (A3).
    K_ = 1.68
    f_a1 = _mp(-sp.I * K * sp.sqrt(x) * sp.exp(sp.I * exponentA1), K, x)
    f_a3 = _mp(K * sp.sqrt(1 + y) * sp.sin(_psi_y()), K, y)
    uppers = [0.5, 1.5, 3.0, 6.0]
    a1 = [complex(mpmath.quad(lambda s: f_a1(K_, s), mpmath.linspace(1, 1 + v_, 8)))
          for v_ in uppers]
    a3 = [float(mpmath.quad(lambda s: f_a3(K_, s), mpmath.linspace(0, v_, 8))) for v_ in uppers]
    r.close("mpmath: Re of the A1 integral = the A3 integral (K = 1.68, Y to 6)",
            [v_.real for v_ in a1], a3, rtol=1e-12)


@_derivation("appendix_a_inflection_points",
             "A4-A10: where v'' = 0; μ_n; the square root of the printed A10",
             ("Eq. A4", "Eq. A5", "Eq. A6", "Eq. A7", "Eq. A8", "Eq. A9", "Eq. A10"))
def derive_appendix_a_inflection_points(r: _Record) -> None:
    """A4-A10: tan ψ(y_n) = −f ψ'/f' = 2K(1 + y_n)²/(2 + y_n), so μ_n ≈ (2 + y_n)/(2K(1 + y_n)²).

    v' = f sin ψ with f = K sqrt(1 + y) (A4); v'' = 0 gives A5, which with
    ψ' = −K(1 + y)/(2 + y) is A6. With ψ(y_n) = −[(2n − 1)π/2 + μ_n] (A7),
    tan ψ(y_n) = cot μ_n (A8), so tan μ_n is the reciprocal of A6's right side
    (A9). The printed A10 puts sqrt(2 + y_n) where A9 has (2 + y_n).
    """
    f = K * sp.sqrt(1 + y)
    psi_ = _psi_y()
    v1 = f * sp.sin(psi_)
    v2 = sp.diff(v1, y)
    r.step("A4: v' = f sin ψ; v''", v2)
    tan_a5 = -f * sp.diff(psi_, y) / sp.diff(f, y)
    r.identity("v'' = f' cos ψ (tan ψ − A5's right side): A5",
               v2 - sp.diff(f, y) * sp.cos(psi_) * (sp.sin(psi_) / sp.cos(psi_) - tan_a5),
               sp.expand, sp.cancel)
    r.step("ψ'(y)", sp.factor(sp.diff(psi_, y)))
    r.identity("A6: −f ψ'/f' = 2K(1 + y)²/(2 + y)", tan_a5 - 2 * K * (1 + y)**2 / (2 + y),
               sp.cancel)
    n_, mu_n = sp.Symbol("n", integer=True, positive=True), sp.Symbol("mu_n", positive=True)
    # tan has period π, so one n stands for all; sympy 1.14 evaluates tan((2n − 1)π/2 + μ)
    # wrongly to tan(μ) for a symbolic integer n, hence concrete n here.
    tan_a7 = [sp.tan(-((2 * k - 1) * sp.pi / 2 + mu_n)) for k in range(1, 5)]
    r.step("A7 in tan ψ(y_n), n = 1 … 4", tan_a7)
    r.identity("A8: tan(−[(2n − 1)π/2 + μ_n]) = 1/tan μ_n (n = 1 … 4)",
               sum((v_ - 1 / sp.tan(mu_n))**2 for v_ in tan_a7), lambda e: e.rewrite(sp.tan),
               sp.cancel)
    tan_mu = sp.cancel(1 / tan_a5)
    r.step("A9: tan μ_n = 1/(A6's right side)", tan_mu)
    a9 = (2 + y) / (2 * K * (1 + y)**2)
    r.identity("A9: μ_n ≈ tan μ_n = (2 + y_n)/(2K(1 + y_n)²)", tan_mu - a9, sp.cancel)
    a10_printed = sp.sqrt(2 + y) / (2 * K * (1 + y)**2)
    r.identity("the printed A10 term is A9 times (2 + y_n)^(−1/2), not A9",
               a10_printed / a9 - 1 / sp.sqrt(2 + y), sp.cancel)
    # Numerically: exact inflection points of v (mpmath) at K = 20: μ_n = −ψ(y_n) − (2n−1)π/2.
    K_ = 20.0
    ys = _inflection_points(K_, 4, "v")
    mus = [float(-_psi_negative(K_, v_) - (2 * i + 1) * mpmath.pi / 2) for i, v_ in enumerate(ys)]
    a9_f, a10_f = _np(a9, K, y), _np(a10_printed, K, y)
    r.close("exact μ_n (mpmath, K = 20, n = 1-4) = arctan of A9's value",
            mus, [math.atan(a9_f(K_, v_)) for v_ in ys], rtol=1e-9)
    # μ_n ≈ tan μ_n = z drops z − arctan z: relative to μ_n, z²/3 − (4/45)z⁴ + …
    zs = np.array([a9_f(K_, v_) for v_ in ys])
    r.close("A9's μ_n ≈ tan μ_n errs by the next series term, z²/3 relative (z = A9's value)",
            (zs - np.array(mus)) / np.array(mus), zs**2 / 3, rtol=float(np.max(zs**2)))
    printed_error = max(abs(a10_f(K_, v_) / m_ - 1) for v_, m_ in zip(ys, mus))
    r.condition("the printed A10 form misses the exact μ_n by over 25 %", printed_error > 0.25,
                f"largest relative error of the printed form {printed_error:.3f}")
    r.discrepancy(
        "Eq. A10", "printed A10 has sqrt(2 + y_n) where A9 gives (2 + y_n)",
        -((2 * n_ - 1) * sp.pi / 2 + a10_printed.subs(y, sp.Symbol("y_n", positive=True))),
        -((2 * n_ - 1) * sp.pi / 2 + a9.subs(y, sp.Symbol("y_n", positive=True))), "derived",
        "A10 only substitutes A9 in A7; the exact inflection points of v (mpmath) give μ_n to "
        "1e-9 with A9's arctan and miss it by ~30 % with the square root.")


@_derivation("appendix_a_first_average", "A11-A14: y_1 = π/K, v(y_1) = −2, later half-cycles add 0",
             ("Eq. A3", "Eq. A10", "Eq. A11", "Eq. A12", "Eq. A13", "Eq. A14"))
def derive_appendix_a_first_average(r: _Record) -> None:
    """A11-A14 to first order in y: ψ ≈ −Ky/2, y_1 = π/K, v(y_1) = −2, Δv = 0 afterwards.

    The series of ln(1 + y/2) printed as A11 has its bracket's powers one too
    high; only its first term is used, so A12-A14 are unaffected.
    """
    u_ = sp.Symbol("u", positive=True)
    series = sp.series(sp.log(1 + u_), u_, 0, 4).removeO()
    bracket = sp.expand(series / u_)
    r.step("ln(1 + u) = u[…] with u = y/2, to order u³", sp.Eq(sp.log(1 + u_), u_ * bracket))
    printed_bracket = 1 - u_**2 / 2 + u_**3 / 3
    r.identity("the bracket is 1 − u/2 + u²/3", bracket - (1 - u_ / 2 + u_**2 / 3))
    first = sp.series(_psi_y(), y, 0, 2).removeO()
    r.step("ψ(y) to first order in y", first)
    r.identity("ψ ≈ −K y/2", first + K * y / 2, sp.expand)
    y1 = sp.solve(sp.Eq(first, -sp.pi / 2), y)[0]
    r.step("A12: ψ(y_1) = −π/2 (μ_1 neglected)", sp.Eq(sp.Symbol("y_1"), y1))
    r.identity("y_1 = π/K", y1 - sp.pi / K)
    v_y1 = sp.integrate(K * sp.sin(first), (y, 0, y1))
    r.step("A13: K ∫_0^{y_1} sin(−Ky/2) dy (sqrt(1 + y) ≈ 1)", v_y1)
    r.identity("v(y_1) = −2", v_y1 + 2)
    n_ = sp.Symbol("n", integer=True, positive=True)
    s_ = sp.Symbol("s")
    dv = -2 * sp.integrate(sp.sin(s_), (s_, (2 * n_ - 1) * sp.pi / 2, (2 * n_ + 1) * sp.pi / 2))
    r.step("A14: −2 ∫ sin s ds over a later half-cycle, s = Ky/2", dv)
    r.identity("A14 = 0 for every n", dv)
    # Numerically: the exact first inflection point and v there approach A12, A13 as K grows.
    ks = [5.0, 20.0, 100.0, 400.0]
    y1s = [_inflection_points(k_, 1, "v")[0] for k_ in ks]
    ratio = [k_ * v_ / math.pi for k_, v_ in zip(ks, y1s)]
    r.condition("exact K y_1/π → 1 as K grows (mpmath, K = 5, 20, 100, 400)",
                all(abs(a - 1) > abs(b - 1) for a, b in zip(ratio, ratio[1:]))
                and abs(ratio[-1] - 1) < 1e-2,
                "K y_1/π = " + ", ".join(f"{v_:.5f}" for v_ in ratio))
    v_exact = [_dispersion_integral(k_, v_).real for k_, v_ in zip(ks, y1s)]
    r.condition("exact v(y_1) → −2 as K grows",
                all(abs(a + 2) > abs(b + 2) for a, b in zip(v_exact, v_exact[1:]))
                and abs(v_exact[-1] + 2) < 1e-2,
                "v(y_1) = " + ", ".join(f"{v_:.5f}" for v_ in v_exact))
    r.discrepancy(
        "Eq. A11", "printed A11 series has its bracket's powers one too high",
        sp.Eq(sp.log(1 + u_), u_ * printed_bracket), sp.Eq(sp.log(1 + u_), u_ * bracket),
        "derived",
        "ln(1 + u) = u − u²/2 + u³/3 − …, so u[1 − u/2 + u²/3 − …] (u = y_n/2); only the first "
        "term enters A12-A14, which are unaffected.")


@_derivation("appendix_a_large_k", "A15: Ḡ = −2 + i·0 for large K",
             ("Eq. A1", "Eq. A3", "Eq. A13", "Eq. A15"))
def derive_appendix_a_large_k(r: _Record) -> None:
    """A15: the average of G tends to −2 (real) as K grows; its imaginary part to 0.

    Integrating by parts with dψ: K ∫ f sin ψ dy = [−K(f/ψ') cos ψ]_0^Y + R and
    −K ∫ f cos ψ dy = [−K(f/ψ') sin ψ]_0^Y + R', where R, R' carry an extra
    factor 1/K. −K f/ψ' = (2 + y)/sqrt(1 + y) is 2 at y = 0: the lower limit
    gives the constant −2 in v and 0 in w, the upper limit the oscillation
    about it. The inflection points of v and w pick out the constants as K
    grows (checked numerically).
    """
    f = sp.sqrt(1 + y)
    psi_ = _psi_y()
    amplitude = sp.cancel(-K * f / sp.diff(psi_, y))
    r.step("−K f/ψ' with f = sqrt(1 + y)", amplitude)
    r.identity("−K f/ψ' = (2 + y)/sqrt(1 + y), independent of K",
               amplitude - (2 + y) / sp.sqrt(1 + y), sp.cancel)
    boundary_v = amplitude * sp.cos(psi_)
    boundary_w = amplitude * sp.sin(psi_)
    remainder_v = K * sp.diff(f / sp.diff(psi_, y), y) * sp.cos(psi_)
    remainder_w = K * sp.diff(f / sp.diff(psi_, y), y) * sp.sin(psi_)
    r.identity("by parts (v): d/dy[(2+y)/sqrt(1+y) cos ψ] + R'(y) = K f sin ψ",
               sp.diff(boundary_v, y) + remainder_v - K * f * sp.sin(psi_), sp.expand, sp.cancel)
    r.identity("by parts (w): d/dy[(2+y)/sqrt(1+y) sin ψ] + R'_w(y) = −K f cos ψ",
               sp.diff(boundary_w, y) + remainder_w + K * f * sp.cos(psi_), sp.expand, sp.cancel)
    r.step("constant from the lower limit y = 0 (v, w)",
           (-boundary_v.subs(y, 0), -boundary_w.subs(y, 0)))
    r.identity("the lower limit gives −2 to v and 0 to w: Ḡ = −2",
               -boundary_v.subs(y, 0) + 2 + sp.I * boundary_w.subs(y, 0))
    r.identity("the remainders' amplitude K d/dy(f/ψ') = −d/dy[(2 + y)/sqrt(1 + y)] does not "
               "grow with K while cos ψ, sin ψ oscillate at rate ~K: R, R_w are O(1/K)",
               sp.cancel(K * sp.diff(f / sp.diff(psi_, y), y))
               + sp.diff((2 + y) / sp.sqrt(1 + y), y),
               sp.cancel)
    # Numerically (mpmath): v at its first inflection point and w at its first one, growing K.
    ks = [2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
    v_first = [_dispersion_integral(k_, _inflection_points(k_, 1, "v")[0]).real for k_ in ks]
    w_first = [_dispersion_integral(k_, _inflection_points(k_, 1, "w")[0]).imag for k_ in ks]
    r.condition("v(y_1) → −2 monotonically (K = 2 … 100)",
                all(abs(a + 2) > abs(b + 2) for a, b in zip(v_first, v_first[1:])),
                "v = " + ", ".join(f"{v_:.4f}" for v_ in v_first))
    r.condition("w at its first inflection point → 0 monotonically (K = 2 … 100)",
                all(abs(a) > abs(b) for a, b in zip(w_first, w_first[1:])),
                "w = " + ", ".join(f"{v_:.4f}" for v_ in w_first))
    scaled = ([k_ * abs(v_ + 2) for k_, v_ in zip(ks, v_first)]
              + [k_ * abs(w_) for k_, w_ in zip(ks, w_first)])
    r.condition("both deviations fall as 1/K (K·deviation bounded, between 0.5 and 3)",
                all(0.5 < s_ < 3.0 for s_ in scaled[2:6] + scaled[8:]),
                "K·|v + 2| = " + ", ".join(f"{s_:.3f}" for s_ in scaled[:6])
                + "; K·|w| = " + ", ".join(f"{s_:.3f}" for s_ in scaled[6:]))


# --- Appendix B ---------------------------------------------------------------------------


@_derivation("appendix_b_change_of_variable", "B6 from B5 by y = x − 1",
             ("Eq. A2", "Eq. B5", "Eq. B6"))
def derive_appendix_b_change_of_variable(r: _Record) -> None:
    """B6: x² − 1 = y(y + 2) and sqrt(x) = sqrt(1 + y) under x = 1 + y; the limits become 0, Y."""
    dpsi = sp.Symbol("psi", real=True)
    b5 = -sp.I * K * sp.sqrt(x) * sp.exp(-b * (x**2 - 1)) * sp.exp(sp.I * dpsi)
    b6 = b5.subs(x, 1 + y)
    r.step("B5's integrand with x = 1 + y (dx = dy; x = 1 is y = 0)", b6)
    r.identity("x² − 1 = y(y + 2)", ((1 + y)**2 - 1) - y * (y + 2), sp.expand)
    r.identity("the integrand is B6's", b6 - (-sp.I * K * sp.sqrt(1 + y) * sp.exp(-b * y * (y + 2))
                                             * sp.exp(sp.I * dpsi)),
               lambda e: sp.expand(e, power_exp=True))
    K_, b_ = 1.68, 0.05
    f_b5 = _mp(b5.subs(dpsi, -K * (sp.log(2) - 1 + x - sp.log(1 + x))), K, b, x)
    f_b6 = _mp(b6.subs(dpsi, _psi_y()), K, b, y)
    uppers = [1.0, 3.0, 6.0]
    r.close("mpmath: B5 and B6 integrals agree (K = 1.68, b = 0.05)",
            [complex(mpmath.quad(lambda s: f_b6(K_, b_, s), mpmath.linspace(0, v_, 8)))
             for v_ in uppers],
            [complex(mpmath.quad(lambda s: f_b5(K_, b_, s), mpmath.linspace(1, 1 + v_, 8)))
             for v_ in uppers],
            rtol=1e-12)


@_derivation("appendix_b_damping", "B3-B4: angle-of-attack convergence with damping; b",
             ("Eq. 10", "Eq. B1", "Eq. B2", "Eq. B3", "Eq. B4", "Eq. B5"))
def derive_appendix_b_damping(r: _Record) -> None:
    """B3-B4 from the linearised Eqs. 2-3 with the damping of B1-B2.

    In ζ = θ e^{iψ}, Eqs. 2-3 to first order in θ with M_θ̇/I = M_ψ̇/I = −ν are
    the real and imaginary parts of ζ̈ + (ν − iμp)ζ̇ + ω²ζ = 0. The imaginary
    part (Eq. 3) is θ̇(2ψ̇ − μp) + θψ̈ + νψ̇θ = 0: on a quasi-steady mode
    (Eq. 11, 2ψ̇ − μp = ±2p_r x) it gives d ln θ = −dx/(2x) − (ν/2)(1 ∓ 1/x) dt.
    The first term is Eq. 10, θ ∝ x^(−1/2) = (1 + ξ)^(−1/4): the printed
    (1 + ξ)^(−1/2) of B3 is a misprint. With ν = ν_1 ξ (ν ∝ ρ ∝ ξ) and
    Eq. 13, the damping term integrates to −b(x − 1)² for negative precession
    (−b(x − 1)(x + 3) for positive) with b exactly the printed B4; B3's
    exp[−b(x² − 1)] is the mean of the two, i.e. a damping rate ν/2 that
    ignores the spin.
    """
    th_f, ps_f = sp.Function("theta")(t), sp.Function("psi")(t)
    zeta = th_f * sp.exp(sp.I * ps_f)
    linear = sp.diff(zeta, t, 2) + (nu - sp.I * mu * p) * sp.diff(zeta, t) + omega**2 * zeta
    body = sp.expand(linear * sp.exp(-sp.I * ps_f))
    real_part = body.subs(sp.I, 0)
    imag_part = sp.expand((body - real_part) / sp.I)
    r.step("ζ̈ + (ν − iμp)ζ̇ + ω²ζ, ζ = θ e^{iψ}, divided by e^{iψ}: real and imaginary parts",
           (_dot_notation(real_part), _dot_notation(imag_part)))
    def first_order(expr):
        # θ → εθ, to first order in ε, then ε = 1.
        scaled = expr.subs(th_f, eps * th_f).doit()
        return sp.series(scaled, eps, 0, 2).removeO().subs(eps, 1)

    small2 = first_order(sp.diff(th_f, t, 2) + mu * p * ps_f.diff(t) * sp.sin(th_f)
                         - ps_f.diff(t)**2 * sp.sin(th_f) * sp.cos(th_f)
                         + omega**2 * sp.sin(th_f) + nu * th_f.diff(t))
    r.identity("real part = Eq. 2 with Eq. 5 and M_θ̇/I = −ν, to first order in θ",
               real_part - small2, sp.expand)
    small3 = first_order(sp.diff(ps_f.diff(t) * sp.sin(th_f), t)
                         + th_f.diff(t) * ps_f.diff(t) * sp.cos(th_f) - mu * p * th_f.diff(t)
                         + nu * ps_f.diff(t) * sp.sin(th_f))
    r.identity("imaginary part = Eq. 3 with M_ψ̇/I = −ν, to first order in θ",
               imag_part - small3, sp.expand)
    # The amplitude equation on a quasi-steady mode, in x.
    dlnth = sp.Symbol("dlntheta_dt")
    amplitude_eq = imag_part.subs(th_f.diff(t), dlnth * th_f).subs(
        ps_f.diff(t, 2), psiddot).subs(ps_f.diff(t), psidot)
    rate_of_log = sp.solve(amplitude_eq, dlnth)[0]
    r.step("d ln θ/dt from the imaginary part", rate_of_log)
    xdot = sp.Symbol("xdot")
    total = {}
    for mode in MODES:
        sign = SIGN[mode]
        rate11 = pr * (1 + sign * x)
        per_mode = sp.cancel(rate_of_log.subs({psiddot: sp.diff(rate11, x) * xdot,
                                               psidot: rate11, mu: 2 * pr / p}))
        undamped = sp.cancel(per_mode.subs(nu, 0) / xdot)
        damping = sp.cancel(per_mode - per_mode.subs(nu, 0))
        r.step(f"{mode}: d ln θ/dt on ψ̇ = p_r(1 {'+' if sign > 0 else '−'} x): "
               f"(d ln θ/dx) ẋ + damping", (undamped, damping))
        r.identity(f"{mode}: undamped d ln θ/dx = −1/(2x): θ ∝ x^(−1/2) = (1 + ξ)^(−1/4)",
                   undamped + 1 / (2 * x), sp.cancel)
        r.identity(f"{mode}: damping rate −(ν/2)(1 {'+' if sign > 0 else '−'} 1/x)",
                   damping + nu / 2 * (1 + sign / x), sp.cancel)
        total[mode] = damping
    # ν ∝ ρ ∝ ξ: ν = ν_1 ξ with ν_1 from B2 and ξ from ω² = C_Nα (ρu²/2) S x_st/I.
    rho_ = sp.Symbol("rho", positive=True)
    nu_b2 = rho_ * u * S / (2 * m) * (C_Na - m * d**2 / (2 * I) * C_md)
    rho_of_xi = sp.solve(sp.Eq(xi, C_Na * rho_ * u**2 / 2 * S * x_st / (I * pr**2)), rho_)[0]
    nu1 = sp.cancel(nu_b2.subs(rho_, rho_of_xi) / xi)
    r.step("B2 with ρ from ξ: ν = ν_1 ξ", sp.Eq(sp.Symbol("nu_1"), nu1))
    dt_dxi = H / (u * sp.sin(gamma) * xi)
    exponents = {}
    for mode in MODES:
        integrand = sp.cancel((total[mode].subs(nu, nu1 * xi) * dt_dxi).subs(xi, x**2 - 1)
                              * 2 * x)
        exponents[mode] = sp.factor(sp.integrate(integrand.subs(x, sp.Symbol("s", positive=True)),
                                                 (sp.Symbol("s", positive=True), 1, x)))
        r.step(f"{mode}: ∫ damping dt with Eq. 13, x from 1", exponents[mode])
    b_printed = pr**2 * I * H / (2 * u**2 * m * x_st * sp.sin(gamma)) * (
        1 - m * d**2 / (2 * I) * C_md / C_Na)
    r.identity("negative precession: the exponent is −b (x − 1)² with b the printed B4",
               exponents["negative"] + b_printed * (x - 1)**2, sp.expand)
    r.identity("positive precession: −b (x − 1)(x + 3), same b",
               exponents["positive"] + b_printed * (x - 1) * (x + 3), sp.expand)
    r.identity("B3's exponent −b(x² − 1) = −bξ is the mean of the two modes' exponents",
               (exponents["negative"] + exponents["positive"]) / 2 + b_printed * (x**2 - 1),
               sp.expand)
    r.identity("B3's two sides agree only with the exponent −1/4: (1 + ξ)^(−1/4) = x^(−1/2)",
               ((1 + xi)**sp.Rational(-1, 4)).subs(xi, x**2 - 1) - x**sp.Rational(-1, 2),
               sp.powsimp)
    # b for the paper's case with C_mq + C_mα̇ = −5 and H = 20 kft.
    n = _paper_numbers()
    b_value = float(_np(b_printed, pr, I, H, u, m, x_st, gamma, d, C_md, C_Na)(
        n["p_r"], n["I"], n["H"], n["u"], n["m"], n["x_st"], n["gamma"], n["d"], -5.0,
        n["C_N_alpha"]))
    r.close(f"B4 for the paper's case, C_mq + C_mα̇ = −5, H = 20 kft: b = {b_value:.4g} = the "
            "paper's 2.05e-4 (to its 3 digits)", b_value, 2.05e-4, atol=0.005e-4)
    r.close("rvcomp.theory.damping_exponent_b is the derived b",
            theory.damping_exponent_b(n["p_r"], n["I"], n["H"], n["u"], n["m"], n["x_st"],
                                      n["gamma"], n["d"], -5.0, n["C_N_alpha"]), b_value,
            rtol=1e-13)
    # Numerically against the CasADi model: linearised modal damping, and a slow-ramp
    # integration with ν = ν_1 ξ that tells the derived factor from the printed one.
    xis = np.array([0.3, 3.0, 30.0])
    nu_small = 1e-4
    eig = np.array([_mode_eigenvalues(v_, nu_small) for v_ in xis])
    xs_ = np.sqrt(1 + xis)
    r.close("linearised CasADi modes decay at −(ν/2)(1 ± 1/x)", eig.real.ravel(),
            np.column_stack([-(nu_small / 2) * (1 + 1 / xs_),
                             -(nu_small / 2) * (1 - 1 / xs_)]).ravel(),
            rtol=1e-6)
    b_ramp = 0.02
    theta0_ = math.radians(1.0)
    exponent_symbolic = {"negative": -b * (x - 1)**2, "positive": -b * (x - 1) * (x + 3)}
    for mode in MODES:
        ramp = _slow_ramp(theta0_, mode, b_ramp)
        predicted = theta0_ / np.sqrt(ramp["x"]) * _np(sp.exp(exponent_symbolic[mode]), b, x)(
            b_ramp, ramp["x"])
        r.close(f"{mode}: exact damped motion (CasADi slow ramp, b = {b_ramp}) follows "
                f"x^(−1/2) exp({sp.sstr(exponent_symbolic[mode])})", ramp["theta"], predicted,
                rtol=2e-3)
    ramp = _slow_ramp(theta0_, "negative", b_ramp)
    printed_factor = theta0_ / np.sqrt(ramp["x"]) * np.exp(-b_ramp * (ramp["x"]**2 - 1))
    miss = float(np.max(np.abs(ramp["theta"] / printed_factor - 1)))
    r.condition("the printed factor exp[−b(x² − 1)] misses the exact negative mode by over 10 % "
                "at x = 5", miss > 0.10, f"largest relative error {miss:.3f}")
    # The damping leaves Ḡ essentially unchanged for the paper's b (the paper's conclusion).
    amplitude_damped = sp.sqrt(1 + y) * sp.exp(-b_value * y**2)
    g0, _ = _average_g(1.68)
    gd, _ = _average_g(1.68, amplitude_damped)
    gp, _ = _average_g(1.68, sp.sqrt(1 + y) * sp.exp(-b_value * y * (y + 2)))
    r.close("with b = 2.05e-4, the damping changes Ḡ (K = 1.68) by under 1 % with either factor",
            [gd, gp], g0, rtol=0.01, what="factors")
    x_quarter = float(theory.quarter_cycle_x(1.68))
    loss_printed = 1 - math.exp(-b_value * (x_quarter**2 - 1))
    loss_derived = 1 - math.exp(-b_value * (x_quarter - 1)**2)
    r.condition("B6's damping term stays within 1 % of unity up to the deflection (x_1 of "
                "Eq. 29, K = 1.68), printed or derived", max(loss_printed, loss_derived) < 0.01,
                f"x_1 = {x_quarter:.3f}: 1 − exp[−b(x_1² − 1)] = {loss_printed:.2e}, "
                f"1 − exp[−b(x_1 − 1)²] = {loss_derived:.2e}")
    r.discrepancy(
        "Eq. B3", "printed B3 exponent (1 + ξ)^(−1/2) is a misprint for (1 + ξ)^(−1/4)",
        sp.Eq(sp.Symbol("theta_ratio"), (1 + xi)**sp.Rational(-1, 2) * sp.exp(-b * xi)),
        sp.Eq(sp.Symbol("theta_ratio"), (1 + xi)**sp.Rational(-1, 4) * sp.exp(-b * xi)),
        "derived",
        "the undamped limit must be Eq. 10, (1 + ξ)^(−1/4), which the amplitude equation "
        "derives, and B3's own right side x^(−1/2) equals (1 + ξ)^(−1/4).")
    r.discrepancy(
        "Eq. B3", "B3's damping factor exp(−bξ) is the spin-free mean; negative precession "
                  "damps as exp[−b(x − 1)²]",
        sp.exp(-b * (x**2 - 1)), sp.exp(-b * (x - 1)**2), "derived",
        "on the quasi-steady negative mode of Eqs. 2-3 with B1 the amplitude decays at "
        "(ν/2)(1 − 1/x), not ν/2 (linearised CasADi eigenvalues and a CasADi integration "
        "confirm it); b itself is B4's. exp(−bξ) overstates the exponent by (x + 1)/(x − 1), "
        "which does not change the paper's conclusion: with b = 2.05e-4 at the deflection "
        f"(x_1 = {x_quarter:.2f}) the factors differ from 1 by {loss_printed:.1e} (printed) and "
        f"{loss_derived:.1e} (derived).")


# --- Eqs. 27 to 31 ----------------------------------------------------------------------


@_derivation("eq27_31_cross_range", "Eqs. 27-31: the cross range and the deflection altitude",
             ("Eq. 5", "Eq. 12", "Eq. 16", "Eq. 19", "Eq. 21", "Eq. 23", "Eq. 27", "Eq. 28",
              "Eq. 29", "Eq. 30", "Eq. 31", "Table 1"))
def derive_eq27_31_cross_range(r: _Record) -> None:
    """Eqs. 27-31 from Eq. 23, the first quarter cycle and the exponential atmosphere.

    CR = V̄ t_1 with t_1 = h_1/(u sin γ) (Eq. 27). At the deflection,
    Δψ−(x_1) = −π/2 (Eq. 29 from Eq. 19) and x_1² − 1 = ξ_1 = ω_1²/p_r² with
    ω² = C_Nα (ρu²/2) S x_st/I, so ρ_1 = 2p_r² I (x_1² − 1)/(C_Nα u² S x_st):
    the printed Eq. 28 lacks the 2 of q = ρu²/2, and Eqs. 30-31 inherit it.
    """
    vbar = -Ix * p * theta0 / (m * x_st)
    cr = sp.Abs(vbar) * h1 / (u * sp.sin(gamma))
    r.step("Eq. 27: |V̄−| times the time h_1/(u sin γ) from h_1 to impact", cr)
    r.identity("Eq. 27's second form", cr - Ix * p * theta0 * h1 / (m * x_st * u * sp.sin(gamma)))
    r.note("Eq. 27's first form V̄− h_1/(u sin γ) is negative with V̄− of Eq. 23; its second "
           "form, the one used, is the magnitude.")
    # Eq. 29.
    quarter = sp.Eq(-K * (sp.log(2) - 1 + x1 - sp.log(1 + x1)), -sp.pi / 2)
    r.step("Eq. 19 at the first quarter cycle: Δψ−(x_1) = −π/2", quarter)
    eq29 = sp.log((x1 + 1) / 2) - x1 - (-sp.pi / (2 * K) - 1)
    r.identity("divided by K and rearranged: ln[(x_1 + 1)/2] − x_1 = −π/(2K) − 1 (Eq. 29)",
               (quarter.lhs - quarter.rhs) / K - eq29, _split_logs)
    # Eq. 28.
    rho_ = sp.Symbol("rho", positive=True)
    omega2 = C_Na * (rho_ * u**2 / 2) * S * x_st / I
    rho1_derived = sp.solve(sp.Eq(x1**2 - 1, omega2 / pr**2), rho_)[0]
    r.step("x_1² − 1 = ξ_1 = ω²/p_r², ω² = C_Nα (ρu²/2) S x_st / I, solved for ρ_1",
           sp.Eq(rho1, rho1_derived))
    rho1_printed = pr**2 * I * (x1**2 - 1) / (C_Na * u**2 * S * x_st)
    r.identity("the derived ρ_1 is twice the printed Eq. 28", rho1_derived / rho1_printed - 2,
               sp.cancel)
    # Eq. 30 and 31.
    h1_derived = h0 - H * sp.log(rho1_derived / rho0)
    r.step("Eq. 12, ρ = ρ_0 exp[(h_0 − h)/H], at ρ_1: h_1", sp.Eq(h1, h1_derived))
    h1_printed = h0 - H * sp.log(pr**2 * I * (x1**2 - 1) / (rho0 * C_Na * u**2 * S * x_st))
    r.identity("the printed Eq. 30 is the same with the printed ρ_1 (so it lacks the 2: "
               "h_1 printed − derived = H ln 2)",
               sp.expand_log(h1_printed - h1_derived, force=True) - H * sp.log(2), sp.expand)
    cr31 = (Ix * p * theta0 * h1_derived / (m * x_st * u * sp.sin(gamma))).subs(
        p, 2 * I * pr / Ix).subs(pr, K * u * sp.sin(gamma) / (2 * H))
    r.step("Eq. 27 with Eq. 30, p = 2Ip_r/I_x and p_r = K u sin γ/(2H)", cr31)
    cr31_printed = theta0 * I * K / (m * H * x_st) * (h0 - H * sp.log(
        K**2 * (x1**2 - 1) * I * sp.sin(gamma)**2 / (4 * rho0 * H**2 * C_Na * S * x_st)))
    r.identity("the printed Eq. 31's prefactor θ_0 I K/(m H x_st) is right",
               sp.expand(cr31).coeff(h0) - sp.expand(cr31_printed).coeff(h0), sp.cancel)
    cr31_derived = theta0 * I * K / (m * H * x_st) * (h0 - H * sp.log(
        K**2 * (x1**2 - 1) * I * sp.sin(gamma)**2 / (2 * rho0 * H**2 * C_Na * S * x_st)))
    r.identity("Eq. 31 derived: the log argument has 2, not 4, in its denominator",
               cr31 - cr31_derived, _split_logs)
    difference31 = sp.expand(sp.expand_log(cr31_printed - cr31, force=True))
    r.identity("the printed Eq. 31 exceeds the derived one by (θ_0 I K/(m x_st)) ln 2",
               difference31 - theta0 * I * K / (m * x_st) * sp.log(2), sp.expand)
    # Numerically.
    n = _paper_numbers()
    ks = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
    x1s = theory.quarter_cycle_x(ks)
    eq29_f = _np(eq29, x1, K)
    r.close("rvcomp.theory.quarter_cycle_x solves Eq. 29", eq29_f(x1s, ks), 0.0, atol=1e-12)
    rho1_f = _np(rho1_derived, pr, I, x1, C_Na, u, S, x_st)
    rho1s = rho1_f(n["p_r"], n["I"], x1s, n["C_N_alpha"], n["u"], n["S"], n["x_st"])
    omega2s = aerodynamics.pitch_frequency_squared(rho1s, n["u"], n["C_N_alpha"], n["S"], n["x_st"],
                                               n["I"])
    r.close("the CasADi-model ω² at the derived ρ_1 gives ξ = x_1² − 1 exactly",
            omega2s / n["p_r"]**2, x1s**2 - 1, rtol=1e-12)
    r.close("rvcomp.theory.deflection_density is the derived Eq. 28",
            theory.deflection_density(n["p_r"], n["I"], x1s, n["C_N_alpha"], n["u"], n["S"],
                                      n["x_st"]), rho1s, rtol=1e-12)
    # Table 1: CR/θ_0 from its own h_1 with Eq. 31's prefactor (H = 20 kft), within the
    # rounding of both printed columns (h_1 to 1 kft, CR/θ_0 to 3 digits).
    table_h1 = np.array([264.0, 255.0, 245.0, 234.0, 221.0]) * 1e3 * FT
    table_cr = np.array([56.9, 110.0, 212.0, 403.0, 763.0])
    prefactor = _np(sp.expand(cr31).coeff(h0) / theta0, I, K, m, H, x_st)(
        n["I"], ks, n["m"], n["H"], n["x_st"])
    rounding = prefactor * 0.5e3 + np.array([0.05, 0.5, 0.5, 0.5, 0.5])    # ft/rad
    r.close("Table 1: CR/θ_0 = (I K/(m H x_st)) h_1 from the tabulated h_1 (H = 20 kft)",
            prefactor * table_h1 / FT, table_cr, atol=rounding, what="rows")
    # The h_1 differences between rows do not depend on ρ_0 or on the factor 2.
    h1_f = _np(h1_derived.subs(pr, K * u * sp.sin(gamma) / (2 * H)), h0, H, K, I, x1, rho0, C_Na, u,
               gamma, S, x_st)
    h1s = h1_f(n["h_0"], n["H"], ks, n["I"], x1s, 1.0, n["C_N_alpha"], n["u"], n["gamma"], n["S"],
               n["x_st"])
    us76_rho0 = float(n["case"].atmosphere.density(n["h_0"]))
    r.close("rvcomp.theory.deflection_altitude (corrected Eq. 28) is the derived Eq. 30",
            theory.deflection_altitude(ks, us76_rho0, n["h_0"], n["H"], n["gamma"], n["I"],
                                       n["C_N_alpha"], n["S"], n["x_st"]),
            h1s + n["H"] * math.log(us76_rho0), rtol=1e-12, what="rows")
    r.close("rvcomp.theory.cross_range_per_unit_angle is Eq. 31's prefactor times h_1",
            theory.cross_range_per_unit_angle(ks, table_h1, n["H"], n["I"], n["m"], n["x_st"]),
            prefactor * table_h1, rtol=1e-13, what="rows")
    r.close("Table 1: the differences of h_1 between rows (independent of ρ_0), within 1 kft",
            np.diff(h1s) / (1e3 * FT), np.diff(table_h1) / (1e3 * FT), atol=1.0, what="rows")
    # What reference density the table implies, with either Eq. 28.
    implied = np.exp((table_h1 - h1s) / n["H"])      # h_1(ρ_0) = h_1(1) + H ln ρ_0
    implied_derived = float(np.exp(np.mean(np.log(implied))))
    us76 = us76_rho0
    r.note(f"Table 1's h_1 imply ρ_0 ≈ {implied_derived:.3g} kg/m³ at 300 kft with the factor 2, "
           f"{implied_derived / 2:.3g} kg/m³ with the printed Eq. 28; the US 1976 atmosphere has "
           f"{us76:.3g} kg/m³ there. ρ_0 is not stated, so Table 1 cannot settle the factor, "
           f"which q = ρu²/2 does.")
    r.discrepancy(
        "Eq. 28", "printed Eq. 28 lacks the factor 2 from q = ρu²/2 (Eqs. 30, 31 inherit it)",
        sp.Eq(rho1, rho1_printed), sp.Eq(rho1, rho1_derived), "derived",
        "ξ_1 = x_1² − 1 = ω_1²/p_r² with ω² = C_Nα q S x_st/I and q = ρu²/2 (Eq. 5, "
        "nomenclature); the CasADi model's ω² at the derived ρ_1 returns ξ_1 exactly, at the "
        "printed ρ_1 half of it. With the printed form h_1 comes out H ln 2 ≈ 13.9 kft too high "
        "for a given ρ_0.")
    r.discrepancy(
        "Eq. 30", "printed Eq. 30 inherits the missing 2 (h_1 too high by H ln 2)",
        sp.Eq(h1, h1_printed), sp.Eq(h1, h1_derived), "derived",
        "Eq. 30 is Eq. 12 solved at the ρ_1 of Eq. 28.")
    r.discrepancy(
        "Eq. 31", "printed Eq. 31 inherits the missing 2: the log argument should have 2, not 4, "
                  "in its denominator",
        cr31_printed, cr31_derived, "derived",
        "Eq. 31 is Eq. 27 with the h_1 of Eq. 30 and p_r = K u sin γ/(2H).")


# --- LaTeX --------------------------------------------------------------------------------

_LATEX_TEXT = {
    "θ": r"\theta", "ψ": r"\psi", "ξ": r"\xi", "ω": r"\omega", "μ": r"\mu", "ν": r"\nu",
    "ρ": r"\rho", "γ": r"\gamma", "ε": r"\varepsilon", "π": r"\pi", "Δ": r"\Delta",
    "α": r"\alpha", "ζ": r"\zeta", "τ": r"\tau", "∓": r"\mp", "±": r"\pm", "≈": r"\approx",
    "→": r"\to", "≠": r"\neq", "≤": r"\le", "≥": r"\ge", "×": r"\times", "·": r"\cdot",
    "∫": r"\int", "√": r"\surd", "∞": r"\infty", "−": "-", "∝": r"\propto", "≪": r"\ll",
    "≫": r"\gg", "…": r"\dots", "Ḡ": r"\bar{G}", "ẋ": r"\dot{x}", "²": "^2", "³": "^3",
    "⁴": "^4", "⁰": "^0", "¹": "^1", "₀": "_0", "₁": "_1", "′": "'",
}
_COMBINING = {"\u0307": r"\dot", "\u0308": r"\ddot", "\u0304": r"\bar"}
_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&",
            "#": r"\#", "%": r"\%", "_": r"\_", "^": r"\^{}", "~": r"\~{}"}
_MATH_SPECIAL = {"%": r"\%", "&": r"\&", "#": r"\#", "$": r"\$", "{": r"\{", "}": r"\}",
                 " ": r"\ ", "~": r"\sim "}


def _math_char(text: str, i: int) -> tuple[str | None, int]:
    """The math-mode LaTeX of the symbol at ``text[i]`` (with a combining accent), or None."""
    ch = text[i]
    accent = _COMBINING.get(text[i + 1]) if i + 1 < len(text) else None
    if accent:
        return f"{accent}{{{_LATEX_TEXT.get(ch, ch)}}}", i + 2
    if ch in _LATEX_TEXT:
        command = _LATEX_TEXT[ch]
        return command + (" " if command[-1].isalpha() else ""), i + 1
    return None, i


def _mathify(text: str) -> str:
    """``text`` as the body of a math group (inside a super- or subscript)."""
    out, i = [], 0
    while i < len(text):
        latex, j = _math_char(text, i)
        if latex is not None:
            out.append(latex)
            i = j
            continue
        ch = text[i]
        out.append(_MATH_SPECIAL.get(ch, ch if ord(ch) < 128 else "?"))
        i += 1
    return "".join(out)


def _is_symbol_before(text: str, i: int) -> bool:
    """Whether ``text[:i]`` ends in a one- or two-letter symbol (x_st, θ_0, C_A), not a word."""
    j = i
    while j > 0 and (text[j - 1].isalnum() or text[j - 1] in _COMBINING):
        j -= 1
    word = "".join(ch for ch in text[j:i] if ch not in _COMBINING)
    return 1 <= len(word) <= 2


def latex_text(text: str) -> str:
    """Plain text with the unicode mathematics of the step descriptions, as ASCII LaTeX.

    Greek letters and operators become math symbols, a combining dot an
    accent, ``_0``, ``_st`` or ``_ψ̇`` a subscript and ``^(…)`` a superscript;
    adjacent math pieces are merged into one ``$…$``.
    """
    segments: list[tuple[bool, str]] = []     # (is_math, latex)
    i = 0
    while i < len(text):
        ch = text[i]
        if ch in "_^" and i + 1 < len(text) and (ch == "^" or _is_symbol_before(text, i)):
            if ch == "^" and text[i + 1] == "(":
                depth, j = 0, i + 1
                while j < len(text):
                    depth += {"(": 1, ")": -1}.get(text[j], 0)
                    if depth == 0:
                        break
                    j += 1
                segments.append((True, "^{" + _mathify(text[i + 2:j]) + "}"))
                i = j + 1
                continue
            run = re.match("[A-Za-z0-9α-ω]{1,3}(?![A-Za-z0-9_\u0304\u0307\u0308])", text[i + 1:])
            if run:
                segments.append((True, f"{ch}{{{_mathify(run.group(0)).strip()}}}"))
                i += 1 + len(run.group(0))
                continue
            latex, j = _math_char(text, i + 1)
            if latex is not None:
                segments.append((True, f"{ch}{{{latex.strip()}}}"))
                i = j
                continue
        latex, j = _math_char(text, i)
        if latex is not None:
            segments.append((True, latex))
            i = j
            continue
        segments.append((False, _SPECIAL.get(ch, ch if ord(ch) < 128 else "?")))
        i += 1
    out: list[str] = []
    for k, (is_math, piece) in enumerate(segments):
        opens = is_math and (k == 0 or not segments[k - 1][0])
        closes = is_math and (k == len(segments) - 1 or not segments[k + 1][0])
        out.append(("$" if opens else "") + piece.rstrip() if closes else
                   ("$" if opens else "") + piece)
        if closes:
            out.append("$")
    return "".join(out)


def _escape(text: str) -> str:
    """Plain text for LaTeX with its special characters escaped (names, file names)."""
    return "".join(_SPECIAL.get(ch, ch) for ch in text)


def _latex_math(obj) -> str:
    if isinstance(obj, str):
        return r"\text{" + latex_text(obj) + "}"
    if isinstance(obj, (tuple, list)):
        return (r"\begin{gathered} " + r" \\ ".join(_latex_math(o) for o in obj)
                + r" \end{gathered}")
    return sp.latex(obj)


def latex_document(results) -> str:
    """The derivations' steps, checks and discrepancies as a standalone LaTeX document."""
    lines = [
        r"\documentclass[10pt]{article}",
        r"\usepackage{amsmath,amssymb}",
        r"\usepackage[margin=2cm]{geometry}",
        r"\allowdisplaybreaks",
        r"\sloppy",
        r"\title{rvcomp: symbolic verification of Platus, ``Re-entry Vehicle Dispersion from "
        r"Entry Angular Misalignment''}",
        r"\author{rvcomp verify}",
        r"\date{}",
        r"\begin{document}",
        r"\maketitle",
        latex_text(f"{sum(r_.verified for r_ in results)} of {len(results)} derivations verified; "
                   f"{sum(len(r_.discrepancies) for r_ in results)} differences from the printed "
                   "paper. Each step was computed by sympy; each check is symbolic (an identity "
                   "reduced to zero) or numeric (against the CasADi model, mpmath quadrature, the "
                   "exact simulation or the paper's numbers)."),
    ]
    for result in results:
        lines += [
            r"\section{" + latex_text(result.title) + "}",
            r"\noindent\textbf{" + _escape(result.name) + r"}: "
            + latex_text(", ".join(result.equations)) + r". \textbf{"
            + ("verified" if result.verified else "NOT verified") + r"}.",
            r"\begin{enumerate}",
        ]
        for step in result.steps:
            lines.append(r"\item " + latex_text(step.text))
            if step.expression is not None:
                lines.append(r"\[ " + _latex_math(step.expression) + r" \]")
        lines.append(r"\end{enumerate}")
        lines.append(r"\paragraph{Checks}")
        lines.append(r"\begin{itemize}")
        for check in result.checks:
            mark = "passed" if check.passed else "FAILED"
            lines.append(r"\item[" + mark + "] (" + check.kind + ") " + latex_text(check.text)
                         + r" \emph{" + latex_text(check.detail) + "}")
        lines.append(r"\end{itemize}")
        for disc in result.discrepancies:
            lines += [
                r"\paragraph{Printed paper, " + latex_text(disc.equation) + "} "
                + latex_text(disc.summary) + ".",
                r"Printed: \[ " + _latex_math(disc.printed) + r" \]",
                r"Derived: \[ " + _latex_math(disc.derived) + r" \]",
                r"Right: the " + disc.correct + " form. " + latex_text(disc.reason),
            ]
        for note in result.notes:
            lines.append(r"\paragraph{Note} " + latex_text(note))
    lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"
