"""The closed-form theory of the paper, as vectorised functions of plain numbers.

Every function takes and returns SI quantities (numpy arrays broadcast), and
cites the equation it evaluates. Functions whose name starts with ``case_``
take a :class:`~rvcomp.case.Case` instead and evaluate the same physics for
it. The submodules follow the paper's sections:

- :mod:`~rvcomp.theory.parameters`: p_r, ξ, x, l and K (nomenclature, Eqs. 14, 16, 21);
- :mod:`~rvcomp.theory.quasi_steady`: precession rate and angle of attack of the
  quasi-steady modes (Eqs. 8-11, B3);
- :mod:`~rvcomp.theory.precession`: the precession angle against x and its
  inverse (Eqs. 18-20, 29);
- :mod:`~rvcomp.theory.dispersion`: the dispersion velocity and the dispersion
  integral G with its averages (Eqs. 15-17, 22-26, Appendix A);
- :mod:`~rvcomp.theory.damping`: b and the damping of the convergence (Appendix B);
- :mod:`~rvcomp.theory.cross_range`: deflection density and altitude, cross range
  and Table 1 (Eqs. 27-31);
- :mod:`~rvcomp.theory.case`: the same closed forms evaluated for a case;
- :mod:`~rvcomp.theory.ground_miss`: the ground miss of Eq. 27 with the h_1 of
  Eq. 30, in the frame of the 3-D trajectory.

:func:`pitch_frequency_squared` (Eq. 5) and :func:`damping_rate` (Eq. B2) live
in :mod:`rvcomp.models.aerodynamics` and are re-exported here.
"""

from ..models.aerodynamics import damping_rate, pitch_frequency_squared
from .case import (
    altitude_of_density,
    case_damping_exponent_b,
    case_deflection_altitude,
    case_deflection_band,
    case_dispersion_integral_average,
    case_dispersion_velocity_corrected,
    case_dispersion_velocity_eq23,
    case_dispersion_velocity_eq26,
    case_entry_x,
    case_k_parameter,
    case_reduced_roll_rate,
    case_table1,
    fitted_scale_height,
)
from .cross_range import (
    EQ28_FORMS,
    cross_range,
    cross_range_per_unit_angle,
    deflection_altitude,
    deflection_density,
    deflection_density_k,
    deflection_lead_angle,
    reference_density_from_deflection_altitude,
    table1,
)
from .damping import damping_exponent, damping_exponent_b, damping_factor
from .dispersion import (
    AVERAGE_METHODS,
    dispersion_integral,
    dispersion_integral_average,
    dispersion_integral_cycle_means,
    dispersion_integral_inflection_points,
    dispersion_velocity_eq23,
    dispersion_velocity_eq26,
    dispersion_velocity_from_integral,
    lift_curve_factor,
)
from .ground_miss import ClosedFormMiss, closed_form_miss
from .parameters import (
    MODES,
    characteristic_length,
    k_parameter,
    reduced_roll_rate,
    x_variable,
    xi_parameter,
)
from .precession import (
    DEFAULT_EPSILON,
    precession_angle,
    precession_angle_derivative,
    quarter_cycle_x,
    x_of_precession_angle,
)
from .quasi_steady import (
    angle_of_attack_damped,
    angle_of_attack_exact,
    angle_of_attack_small_angle,
    precession_rate_exact,
    precession_rate_small_angle,
)

__all__ = [
    # parameters
    "MODES", "reduced_roll_rate", "xi_parameter", "x_variable", "characteristic_length",
    "k_parameter", "pitch_frequency_squared", "damping_rate",
    # quasi_steady
    "precession_rate_exact", "precession_rate_small_angle", "angle_of_attack_exact",
    "angle_of_attack_small_angle", "angle_of_attack_damped",
    # precession
    "DEFAULT_EPSILON", "precession_angle_derivative", "precession_angle",
    "x_of_precession_angle", "quarter_cycle_x",
    # dispersion
    "AVERAGE_METHODS", "dispersion_velocity_eq23", "dispersion_velocity_eq26",
    "dispersion_velocity_from_integral", "lift_curve_factor", "dispersion_integral",
    "dispersion_integral_inflection_points", "dispersion_integral_cycle_means",
    "dispersion_integral_average",
    # damping
    "damping_exponent_b", "damping_exponent", "damping_factor",
    # cross_range
    "EQ28_FORMS", "deflection_density", "deflection_density_k", "deflection_altitude",
    "reference_density_from_deflection_altitude", "cross_range", "cross_range_per_unit_angle",
    "deflection_lead_angle",
    "table1",
    # case
    "fitted_scale_height", "altitude_of_density", "case_reduced_roll_rate", "case_entry_x",
    "case_deflection_band", "case_k_parameter", "case_dispersion_velocity_eq23",
    "case_dispersion_velocity_eq26", "case_damping_exponent_b",
    "case_dispersion_integral_average", "case_dispersion_velocity_corrected",
    "case_deflection_altitude", "case_table1",
    "ClosedFormMiss", "closed_form_miss",
]
