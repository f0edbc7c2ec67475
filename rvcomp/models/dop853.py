"""An adaptive DOP853 integrator compiled with the model: impact points without CVODES.

The integrations that need no sensitivities (impact points, Monte Carlo
samples, the re-simulations that check a compensation) are cheaper with an
explicit Runge-Kutta method than with CVODES, whose overhead per step (about
2 µs for 14 states, measured) exceeds the cost of the right-hand side. This
module generates one C file holding CasADi's code for the right-hand side
``(x, p, t) -> dx/dt`` of a model and, after it, the DOP853 method of Hairer,
Nørsett and Wanner (the explicit 8(5,3) Dormand-Prince pair, 12 stages, the
last stage of a step is the first of the next) with Hairer's step-size
control (``dop853.f``: safety 0.9, step ratio within [1/6, 3], no increase
right after a rejection, his initial-step guess ``HINIT``) and error norm (the
5th-order estimate corrected by the 3rd-order one, on atol + rtol max(|y_n|,
|y_{n+1}|)). The file is compiled once per user (:mod:`rvcomp.models.jit`)
and loaded as a ``casadi.Function`` with the interface of a CasADi
integrator (``x0``, ``p`` -> ``xf``), so it maps over columns
(``Function.map``, serial or threaded) like any other.

The method has no sensitivities: Functions that need derivatives keep
CVODES (:class:`~rvcomp.models.integration.IntegratorSettings` ``adams`` or
``bdf``). The model stays single-source: the right-hand side is CasADi's
generated code of the same SX graph CVODES integrates.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from .jit import generate_source, load_functions

__all__ = ["DOP853_STATUS", "dop853_source", "dop853_function"]

#: The codes a failed DOP853 integration returns (CasADi reports a failed evaluation).
DOP853_STATUS = {1: "the step budget (max_steps) was exhausted",
                 2: "the step size underflowed",
                 3: "a state or the error estimate is not finite"}

# Hairer's DOP853 tableau (as in scipy.integrate's dop853_coefficients): nodes, the stage
# coefficients below the diagonal, the 8th-order weights and the 5th- and 3rd-order error
# weights (whose 13th entry, on the first stage of the next step, is zero).
_C = (0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726,
      0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6,
      0.8571428571428571, 1.0)
_B = (0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003,
      -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034,
      0.04471061572777259)
_E3 = (-0.18980075407240762, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003,
       -5.801203960010585, -0.4226823213237919, -0.1521609496625161, 0.20136540080403034,
       0.02265179219836082)
_E5 = (0.01312004499419488, 0.0, 0.0, 0.0, 0.0, -1.2251564463762044, -0.4957589496572502,
       1.6643771824549864, -0.35032884874997366, 0.3341791187130175, 0.08192320648511571,
       -0.022355307863886294)
_A = (
    (),
    (0.05260015195876773,),
    (0.0197250569845379, 0.0591751709536137),
    (0.02958758547680685, 0.0, 0.08876275643042054),
    (0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792),
    (0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242),
    (0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125),
    (0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328,
     -0.015319437748624402, 0.008273789163814023),
    (0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726,
     27.59209969944671, 20.154067550477894, -43.48988418106996),
    (0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843,
     21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627),
    (-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295,
     -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523,
     -3.0467644718982196),
    (2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625,
     -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063,
     12.360567175794303, 0.6433927460157636),
)

_DRIVER = r"""
/* ---- DOP853 over t in [0, t_out[last]] on @NX@ states: see rvcomp/models/dop853.py ---- */
#define DP_NX @NX@
#define DP_NP @NP@
#define DP_NOUT @NOUT@
#define DP_STAGES 12
static const casadi_real dp_c[DP_STAGES] = {@C@};
static const casadi_real dp_b[DP_STAGES] = {@B@};
static const casadi_real dp_e3[DP_STAGES] = {@E3@};
static const casadi_real dp_e5[DP_STAGES] = {@E5@};
static const casadi_real dp_a[DP_STAGES][DP_STAGES] = {@A@};
static const casadi_real dp_t_out[DP_NOUT] = {@TOUT@};
static const casadi_int dp_s_x0[3] = {DP_NX, 1, 1};
static const casadi_int dp_s_p[3] = {DP_NP, 1, 1};
static const casadi_int dp_s_options[3] = {3, 1, 1};
static const casadi_int dp_s_xf[3] = {DP_NX, DP_NOUT, 1};
static const casadi_int dp_s_stats[3] = {4, 1, 1};

/* f = rhs(x, p, t) through CasADi's generated code, with its work arrays. */
static int dp_rhs(casadi_real t, const casadi_real* x, const casadi_real* p, casadi_real* f,
                  const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w) {
  arg[0] = x;
  arg[1] = p;
  arg[2] = &t;
  res[0] = f;
  return @RHS@(arg, res, iw, w, 0);
}

/* Hairer's HINIT: a first step from the sizes of y, f and an estimate of f'. */
static casadi_real dp_initial_step(casadi_real dp_rtol, casadi_real dp_atol, casadi_real t,
                                   const casadi_real* y, const casadi_real* f0,
                                   const casadi_real* p, casadi_real h_max, casadi_real* work,
                                   casadi_real* f1, const casadi_real** arg, casadi_real** res,
                                   casadi_int* iw, casadi_real* w, int* flag) {
  casadi_real dnf = 0, dny = 0, der2 = 0, h, h1, der12, sk;
  int i;
  for (i = 0; i < DP_NX; ++i) {
    sk = dp_atol + dp_rtol * fabs(y[i]);
    dnf += (f0[i] / sk) * (f0[i] / sk);
    dny += (y[i] / sk) * (y[i] / sk);
  }
  h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * sqrt(dny / dnf);
  if (h > h_max) h = h_max;
  for (i = 0; i < DP_NX; ++i) work[i] = y[i] + h * f0[i];
  *flag = dp_rhs(t + h, work, p, f1, arg, res, iw, w);
  for (i = 0; i < DP_NX; ++i) {
    sk = dp_atol + dp_rtol * fabs(y[i]);
    der2 += ((f1[i] - f0[i]) / sk) * ((f1[i] - f0[i]) / sk);
  }
  der2 = sqrt(der2) / h;
  der12 = fabs(der2) > sqrt(dnf) ? fabs(der2) : sqrt(dnf);
  h1 = der12 <= 1e-15 ? (h * 1e-3 > 1e-6 ? h * 1e-3 : 1e-6) : pow(0.01 / der12, 1.0 / 8.0);
  if (h1 > 100 * h) h1 = 100 * h;
  return h1 < h_max ? h1 : h_max;
}

/* Hairer's error norm of one step: <= 1 accepts it. */
static casadi_real dp_error(casadi_real dp_rtol, casadi_real dp_atol, const casadi_real* y,
                            const casadi_real* y_new, casadi_real k[][DP_NX], casadi_real h) {
  casadi_real err5 = 0, err3 = 0, e5, e3, sk, a, b;
  int i, s;
  for (i = 0; i < DP_NX; ++i) {
    a = fabs(y[i]);
    b = fabs(y_new[i]);
    sk = dp_atol + dp_rtol * (a > b ? a : b);
    e5 = 0;
    e3 = 0;
    for (s = 0; s < DP_STAGES; ++s) {
      e5 += dp_e5[s] * k[s][i];
      e3 += dp_e3[s] * k[s][i];
    }
    err5 += (e5 / sk) * (e5 / sk);
    err3 += (e3 / sk) * (e3 / sk);
  }
  if (err5 == 0 && err3 == 0) return 0;
  return fabs(h) * err5 / sqrt(DP_NX * (err5 + 0.01 * err3));
}

CASADI_SYMBOL_EXPORT int @NAME@(const casadi_real** arg, casadi_real** res, casadi_int* iw,
                                casadi_real* w, int mem) {
  /* Work: y, y_new, stage argument, 12 stages + the first of the next step, p. */
  casadi_real *y = w, *y_new = y + DP_NX, *work = y_new + DP_NX;
  casadi_real (*k)[DP_NX] = (casadi_real (*)[DP_NX]) (work + DP_NX);
  casadi_real *p = work + DP_NX + (DP_STAGES + 1) * DP_NX, *rw = p + DP_NP;
  const casadi_real** rarg = arg + 3;
  casadi_real** rres = res + 2;
  /* Options: rtol, atol, step budget. */
  casadi_real dp_rtol = arg[2] ? arg[2][0] : 1e-7, dp_atol = arg[2] ? arg[2][1] : 1e-7;
  long long int dp_max_steps = arg[2] ? (long long int) arg[2][2] : 1000000;
  casadi_real *xf = res[0], *stats = res[1];
  casadi_real t = 0, h, t_end, err, fac11, fac, h_new, acc;
  long long int accepted = 0, rejected = 0, evaluations = 0;
  int i, j, s, out, last, just_rejected = 0, status = 0, flag = 0;
  for (i = 0; i < DP_NX; ++i) y[i] = arg[0] ? arg[0][i] : 0;
  for (i = 0; i < DP_NP; ++i) p[i] = arg[1] ? arg[1][i] : 0;
  flag = dp_rhs(t, y, p, k[0], rarg, rres, iw, rw);
  h = dp_initial_step(dp_rtol, dp_atol, t, y, k[0], p, dp_t_out[DP_NOUT - 1], work, k[1],
                      rarg, rres, iw, rw, &flag);
  evaluations = 2;
  for (out = 0; out < DP_NOUT && !status; ++out) {
    t_end = dp_t_out[out];
    while (t < t_end) {
      if (flag) { status = 3; break; }
      if (accepted + rejected >= dp_max_steps) { status = 1; break; }
      if (0.1 * fabs(h) <= fabs(t) * 2.220446049250313e-16) { status = 2; break; }
      last = t + 1.01 * h >= t_end;
      if (last) h = t_end - t;
      for (s = 1; s < DP_STAGES; ++s) {
        for (i = 0; i < DP_NX; ++i) {
          acc = 0;
          for (j = 0; j < s; ++j) acc += dp_a[s][j] * k[j][i];
          work[i] = y[i] + h * acc;
        }
        flag |= dp_rhs(t + dp_c[s] * h, work, p, k[s], rarg, rres, iw, rw);
      }
      for (i = 0; i < DP_NX; ++i) {
        acc = 0;
        for (j = 0; j < DP_STAGES; ++j) acc += dp_b[j] * k[j][i];
        y_new[i] = y[i] + h * acc;
      }
      evaluations += DP_STAGES - 1;
      err = dp_error(dp_rtol, dp_atol, y, y_new, k, h);
      fac11 = pow(err, 0.125);
      fac = fac11 / 0.9;
      if (fac < 1.0 / 6.0) fac = 1.0 / 6.0;
      if (fac > 1.0 / 0.333) fac = 1.0 / 0.333;
      if (err <= 1.0) {
        ++accepted;
        flag |= dp_rhs(t + h, y_new, p, k[0], rarg, rres, iw, rw);
        ++evaluations;
        t = last ? t_end : t + h;
        for (i = 0; i < DP_NX; ++i) y[i] = y_new[i];
        h_new = h / fac;
        if (just_rejected && h_new > h) h_new = h;
        just_rejected = 0;
        h = h_new;
      } else {
        ++rejected;
        just_rejected = 1;
        h = h / (fac11 / 0.9 < 1.0 / 0.333 ? fac11 / 0.9 : 1.0 / 0.333);
        if (!(h > 0) || !isfinite(h)) { status = 3; break; }
      }
    }
    for (i = 0; i < DP_NX; ++i) if (!isfinite(y[i])) status = 3;
    if (xf) for (i = 0; i < DP_NX; ++i) xf[out * DP_NX + i] = y[i];
  }
  if (stats) {
    stats[0] = (casadi_real) evaluations;
    stats[1] = (casadi_real) accepted;
    stats[2] = (casadi_real) rejected;
    stats[3] = (casadi_real) status;
  }
  return status;
}

CASADI_SYMBOL_EXPORT casadi_int @NAME@_n_in(void) { return 3; }
CASADI_SYMBOL_EXPORT casadi_int @NAME@_n_out(void) { return 2; }
CASADI_SYMBOL_EXPORT const char* @NAME@_name_in(casadi_int i) {
  return i == 0 ? "x0" : i == 1 ? "p" : i == 2 ? "options" : 0;
}
CASADI_SYMBOL_EXPORT const char* @NAME@_name_out(casadi_int i) {
  return i == 0 ? "xf" : i == 1 ? "stats" : 0;
}
CASADI_SYMBOL_EXPORT const casadi_int* @NAME@_sparsity_in(casadi_int i) {
  return i == 0 ? dp_s_x0 : i == 1 ? dp_s_p : i == 2 ? dp_s_options : 0;
}
CASADI_SYMBOL_EXPORT const casadi_int* @NAME@_sparsity_out(casadi_int i) {
  return i == 0 ? dp_s_xf : i == 1 ? dp_s_stats : 0;
}
CASADI_SYMBOL_EXPORT int @NAME@_work(casadi_int* sz_arg, casadi_int* sz_res, casadi_int* sz_iw,
                                     casadi_int* sz_w) {
  if (sz_arg) *sz_arg = 3 + @RHS_ARG@;
  if (sz_res) *sz_res = 2 + @RHS_RES@;
  if (sz_iw) *sz_iw = @RHS_IW@;
  if (sz_w) *sz_w = (3 + DP_STAGES + 1) * DP_NX + DP_NP + @RHS_W@;
  return 0;
}
"""


def _numbers(values) -> str:
    return ", ".join(repr(float(v)) for v in values)


def dop853_source(name: str, rhs: ca.Function, t_out) -> str:
    """C source of a DOP853 integration of ``rhs`` from t = 0 to the outputs ``t_out``.

    Parameters
    ----------
    name : str
        The exported Function's name (a C identifier).
    rhs : casadi.Function
        ``(x[n], p[m], t) -> dx/dt[n]``, dense.
    t_out : sequence of float
        Increasing output times, all > 0; the last is the end.

    Returns
    -------
    str
        The generated right-hand side followed by the driver.
    """
    t_out = np.asarray(t_out, dtype=float).ravel()
    if t_out.size < 1 or np.any(t_out <= 0) or np.any(np.diff(t_out) <= 0):
        raise ValueError("t_out must be increasing and positive")
    nx, npar = rhs.nnz_in(0), rhs.nnz_in(1)
    rows = ", ".join("{" + _numbers(list(row) + [0.0] * (12 - len(row))) + "}" for row in _A)
    replacements = {
        "@NAME@": name, "@RHS@": rhs.name(), "@NX@": str(nx), "@NP@": str(npar),
        "@NOUT@": str(t_out.size), "@C@": _numbers(_C), "@B@": _numbers(_B),
        "@E3@": _numbers(_E3), "@E5@": _numbers(_E5), "@A@": rows,
        "@TOUT@": _numbers(t_out), "@RHS_ARG@": str(rhs.sz_arg()),
        "@RHS_RES@": str(rhs.sz_res()), "@RHS_IW@": str(rhs.sz_iw()),
        "@RHS_W@": str(rhs.sz_w()),
    }
    driver = _DRIVER
    for placeholder, value in replacements.items():
        driver = driver.replace(placeholder, value)
    return generate_source([rhs], name) + driver


def dop853_function(name: str, rhs: ca.Function, t_out):
    """The compiled DOP853 integration of ``rhs``, or None where nothing can be compiled.

    Parameters
    ----------
    name : str
        Name of the Function (a C identifier).
    rhs : casadi.Function
        ``(x, p, t) -> dx/dt``.
    t_out : sequence of float
        Output times (> 0, increasing).

    Returns
    -------
    casadi.Function or None
        ``(x0, p, options) -> (xf, stats)``: ``options`` = (rtol, atol, step
        budget); ``xf`` one column per output time; ``stats`` =
        (right-hand-side evaluations, accepted steps, rejected steps,
        status). A failed integration (:data:`DOP853_STATUS`) makes the call
        raise, like a failed CVODES integration.
    """
    if rhs.n_in() != 3 or rhs.n_out() != 1 or rhs.nnz_out(0) != rhs.nnz_in(0):
        raise ValueError("rhs must be (x, p, t) -> dx/dt")
    source = dop853_source(name, rhs, t_out)
    functions = load_functions(source, name, [name])
    return None if functions is None else functions[name]
