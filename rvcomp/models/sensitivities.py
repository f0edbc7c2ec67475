"""Impact points and their forward sensitivities from one CVODES pass, for Newton-type solvers.

CasADi differentiates an integrator by a second integration that carries the
states and their sensitivities together; a Function with both the impact and
its Jacobian therefore integrates twice (the plain trajectory, then the
augmented one), and an NLP solver that asks for the constraints and then for
their Jacobian at the same point integrates three times. Here the augmented
CVODES integrator is called directly, so one integration gives the impact
and its derivatives (:func:`impact_sensitivity_function`), and
:class:`SharedSensitivityImpact` is a CasADi Function of the impact whose
every evaluation also computes the sensitivities to a few named parameters
in that same pass and keeps them: the Jacobian IPOPT asks for next, at the
same point, costs no integration.
"""

from __future__ import annotations

import threading

import casadi as ca
import numpy as np

from ..caching import built_once
from .integration import IntegratorSettings
from .trajectory import (
    STATE_SCALE,
    STATES,
    TRAJECTORY_PARAMETERS,
    parameter_index,
    trajectory_integrator,
    trajectory_model,
)

__all__ = ["impact_sensitivity_function", "SharedSensitivityImpact",
           "shared_sensitivity_impact"]


@built_once(maxsize=64)
def impact_sensitivity_function(earth: str, atmosphere: str, settings: IntegratorSettings,
                                directions: int) -> ca.Function:
    """``(p, dp) -> (impact, d impact · dp)`` with one augmented CVODES integration.

    Parameters
    ----------
    earth, atmosphere : str
        Model structure (:func:`rvcomp.models.trajectory.trajectory_model`).
    settings : IntegratorSettings
        A CVODES method (``"adams"`` or ``"bdf"``).
    directions : int
        Number of directions (columns of ``dp``), ≥ 1.

    Returns
    -------
    casadi.Function
        Inputs ``p`` (:data:`~rvcomp.models.trajectory.TRAJECTORY_PARAMETERS`, SI) and
        ``dp`` (len(p), directions); outputs ``impact`` (downrange,
        crossrange) [m] and ``derivative`` (2, directions) [m per unit of
        the direction].
    """
    if settings.method == "dop853":
        raise ValueError("the dop853 method has no sensitivities; use 'adams' or 'bdf'")
    model = trajectory_model(earth, atmosphere)
    plain = trajectory_integrator(earth, atmosphere, settings, 2)
    augmented = plain.forward(directions).get_function(f"fsens{directions}_{plain.name()}")
    n_states, n_parameters = len(STATES), len(TRAJECTORY_PARAMETERS)
    scale = ca.DM(STATE_SCALE)

    # The chain rule through the entry state and the ground point, in SX.
    ps, dps = ca.SX.sym("p", n_parameters), ca.SX.sym("dp", n_parameters, directions)
    x0 = model.entry_state(ps) / scale
    entry = ca.Function("entry_with_directions", [ps, dps], [x0, ca.jtimes(x0, ps, dps)])
    xs, dxs = ca.SX.sym("xf", n_states), ca.SX.sym("dxf", n_states, directions)
    ground = model.ground_point(scale * xs, ps)
    ground_derivative = ca.jtimes(ground, ca.vertcat(xs, ps), ca.vertcat(dxs, dps))
    landing = ca.Function("ground_with_directions", [xs, dxs, ps, dps],
                          [ground, ground_derivative])

    p, dp = ca.MX.sym("p", n_parameters), ca.MX.sym("dp", n_parameters, directions)
    x0, dx0 = entry(p, dp)
    # The augmented integrator's columns: the nominal states, then one column per direction.
    xf = augmented(x0=ca.horzcat(x0, dx0), p=ca.horzcat(p, dp))["xf"]
    impact, derivative = landing(xf[:, 0], xf[:, 1:], p, dp)
    return ca.Function("impact_sensitivity", [p, dp], [impact, derivative], ["p", "dp"],
                       ["impact", "derivative"])


class SharedSensitivityImpact(ca.Callback):
    """The impact point as a CasADi Function that computes its Jacobian while it evaluates.

    Evaluating it at p integrates once, with CVODES forward sensitivities in
    the directions of the parameters ``wrt``, and keeps p, the impact and
    d impact / d p[wrt]. Its forward derivatives (what CasADi's Jacobians and
    IPOPT's ``jac_g`` use) at the kept p, in directions that move only the
    parameters ``wrt``, are products with the kept Jacobian; at any other p
    or in any other direction they are integrated (one augmented pass).

    Parameters
    ----------
    name : str
        Name of the Function.
    earth, atmosphere : str
        Model structure.
    settings : IntegratorSettings
        A CVODES method.
    wrt : tuple of str
        Names from :data:`~rvcomp.models.trajectory.TRAJECTORY_PARAMETERS`.
    """

    def __init__(self, name: str, earth: str, atmosphere: str, settings: IntegratorSettings,
                 wrt: tuple):
        ca.Callback.__init__(self)
        self._structure = (earth, atmosphere, settings)
        self._rows = [parameter_index(n) for n in wrt]
        self._seeds = np.zeros((len(TRAJECTORY_PARAMETERS), len(wrt)))
        self._seeds[self._rows, range(len(wrt))] = 1.0
        self._lock = threading.Lock()
        self._kept = None
        self._derivatives = {}
        #: Integrations run: with sensitivities, and in directions outside ``wrt``.
        self.integrations = {"shared": 0, "other": 0}
        self.construct(name, {})

    # --- the Function's signature (CasADi's Callback interface) ---------------------
    def get_n_in(self):
        """One input, the parameter vector."""
        return 1

    def get_n_out(self):
        """One output, the impact point."""
        return 1

    def get_name_in(self, i):
        """``"p"``."""
        return "p"

    def get_name_out(self, i):
        """``"impact"``."""
        return "impact"

    def get_sparsity_in(self, i):
        """Dense, len(TRAJECTORY_PARAMETERS) x 1."""
        return ca.Sparsity.dense(len(TRAJECTORY_PARAMETERS), 1)

    def get_sparsity_out(self, i):
        """Dense, 2 x 1 (downrange, crossrange)."""
        return ca.Sparsity.dense(2, 1)

    # --- evaluation -----------------------------------------------------------------
    def _at(self, p: np.ndarray):
        """(impact, d impact / d p[wrt]) at p, integrated unless p is the kept point."""
        with self._lock:
            kept = self._kept
        if kept is not None and np.array_equal(kept[0], p):
            return kept[1], kept[2]
        function = impact_sensitivity_function(*self._structure, len(self._rows))
        impact, jacobian = (np.asarray(v, dtype=float) for v in function(p, self._seeds))
        with self._lock:
            self._kept = (p.copy(), impact.ravel(), jacobian)
            self.integrations["shared"] += 1
        return impact.ravel(), jacobian

    def eval(self, arg):
        """The impact at ``arg[0]`` (and, kept, its Jacobian)."""
        impact, _ = self._at(np.asarray(arg[0], dtype=float).ravel())
        return [ca.DM(impact)]

    def directional(self, p: np.ndarray, dp: np.ndarray) -> np.ndarray:
        """Directional derivatives of the impact.

        Parameters
        ----------
        p : ndarray
            Parameter vector (SI).
        dp : ndarray, shape (len(p), n)
            Directions.

        Returns
        -------
        ndarray, shape (2, n)
            d impact · dp [m per unit of each direction].
        """
        outside = np.delete(dp, self._rows, axis=0)
        if not np.any(outside):
            _, jacobian = self._at(p)
            return jacobian @ dp[self._rows]
        function = impact_sensitivity_function(*self._structure, dp.shape[1])
        with self._lock:
            self.integrations["other"] += 1
        return np.asarray(function(p, dp)[1], dtype=float)

    def has_forward(self, nfwd):
        """Forward derivatives exist in any number of directions."""
        return True

    def get_forward(self, nfwd, name, inames, onames, opts):
        """The forward derivative Function CasADi asks for.

        Parameters
        ----------
        nfwd : int
            Number of directions.
        name : str
            Its name.
        inames, onames : list of str
            Input and output names CasADi expects (the defaults are used).
        opts : dict
            Its options.

        Returns
        -------
        casadi.Function
            ``(p, impact, dp) -> d impact · dp``.
        """
        derivative = _ForwardDerivative(name, self, nfwd, opts)
        self._derivatives[nfwd] = derivative  # CasADi does not keep Python callbacks alive
        return derivative


class _ForwardDerivative(ca.Callback):
    """``(p, impact, dp) -> d impact · dp`` of a :class:`SharedSensitivityImpact`."""

    def __init__(self, name, owner, directions, opts):
        ca.Callback.__init__(self)
        self._owner = owner
        self._directions = directions
        self.construct(name, opts)

    def get_n_in(self):
        """p, the impact (unused) and the directions."""
        return 3

    def get_n_out(self):
        """The directional derivatives."""
        return 1

    def get_sparsity_in(self, i):
        """Dense: (n_p, 1), (2, 1), (n_p, directions)."""
        n = len(TRAJECTORY_PARAMETERS)
        return [ca.Sparsity.dense(n, 1), ca.Sparsity.dense(2, 1),
                ca.Sparsity.dense(n, self._directions)][i]

    def get_sparsity_out(self, i):
        """Dense, (2, directions)."""
        return ca.Sparsity.dense(2, self._directions)

    def eval(self, arg):
        """D impact · dp."""
        p = np.asarray(arg[0], dtype=float).ravel()
        dp = np.asarray(arg[2], dtype=float).reshape(len(TRAJECTORY_PARAMETERS),
                                                      self._directions)
        return [ca.DM(self._owner.directional(p, dp))]


@built_once(maxsize=32)
def shared_sensitivity_impact(earth: str, atmosphere: str, settings: IntegratorSettings,
                              wrt: tuple) -> SharedSensitivityImpact:
    """The cached :class:`SharedSensitivityImpact` of a structure.

    Parameters
    ----------
    earth, atmosphere : str
        Model structure.
    settings : IntegratorSettings
        A CVODES method.
    wrt : tuple of str
        The parameters whose sensitivities each evaluation computes.

    Returns
    -------
    SharedSensitivityImpact
    """
    return SharedSensitivityImpact(f"shared_impact_{earth}_{atmosphere}", earth, atmosphere,
                                   settings, tuple(wrt))
