"""The miss as the misalignment plane turns through 360 deg, exact and closed form."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..case.targeting import TargetingSettings, case_targeting_settings
from ..errors import CaseError
from ..models.integration import call_cvodes
from ..models.structure import model_structure
from ..models.trajectory import (
    mapped_miss_function,
    parameter_index,
    refuse_ascent,
    trajectory_parameters,
)
from ..results import ResultMixin
from ..simulation.trajectory import resolve_ground_frame
from ..theory.cross_range import deflection_lead_angle
from ..theory.ground_miss import closed_form_miss

# deflection_lead_angle is defined with the cross-plane geometry (rvcomp.theory.cross_range).
__all__ = ["OrientationSweep", "deflection_lead_angle", "miss_lead_angle", "orientation_sweep"]


def miss_lead_angle(miss, orientations, flight_path_angle: float) -> float:
    """The lead angle λ [rad] of ground misses over their planes, from a turn of the plane.

    The miss mapped back to the cross plane (downrange × sin γ, crossrange:
    the closed form's ground miss is then i V̄ e^{iψ_0} times a positive
    factor) has a first harmonic c e^{iψ_0} in ψ_0; λ is the lead of
    c e^{iψ_0} over ψ_0 (:func:`deflection_lead_angle`), whatever ψ_0. A
    plane-independent part (the extra drag) drops out of the harmonic.

    Parameters
    ----------
    miss : array_like, shape (N, 2)
        (downrange, crossrange) of each plane [m].
    orientations : array_like, shape (N,)
        ψ_0 of each plane, evenly spread over 360 deg [rad].
    flight_path_angle : float
        γ [rad].

    Returns
    -------
    float
        λ in (−π, π] [rad].
    """
    miss = np.asarray(miss, dtype=float)
    cross_plane = miss[:, 0] * math.sin(flight_path_angle) + 1j * miss[:, 1]
    harmonic = complex(np.mean(cross_plane * np.exp(-1j * np.asarray(orientations))))
    return deflection_lead_angle(harmonic, 0.0)


@dataclass(frozen=True, repr=False)
class OrientationSweep(ResultMixin):
    """The miss as the misalignment plane turns (SI).

    ``summary(units)`` gives its range of |miss|, lead angle and mean part
    (:func:`rvcomp.reports.targeting.orientation_sweep_report`), ``to_dict()``
    what ``rvcomp compensate --plot --json`` writes of it, ``to_dataframe()``
    one row per plane.

    Attributes
    ----------
    case : Case
    orientations : ndarray
        ψ_0 [rad].
    miss : ndarray, shape (N, 2)
        Simulated miss (downrange, crossrange) [m].
    closed_form : ndarray, shape (N, 2) or None
        The closed-form prediction (zero-coning entries).
    plane_independent_part : ndarray
        The mean of the miss over the plane [m]: the extra drag of the
        misaligned vehicle shortens the range whatever the plane.
    """

    case: object
    orientations: np.ndarray
    miss: np.ndarray
    closed_form: np.ndarray | None
    plane_independent_part: np.ndarray

    def closed_form_at(self, orientations) -> np.ndarray:
        """The closed-form miss (N, 2) [m] at any planes ψ_0 [rad], e.g. a fine grid to draw."""
        if self.closed_form is None:
            raise CaseError("entry.motion", self.case.entry.motion,
                            "the closed form is for 'zero-coning' entries")
        return np.array([closed_form_miss(self.case, psi).vector
                         for psi in np.atleast_1d(orientations)])

    _repr_fields = ("orientations", "miss", "closed_form", "plane_independent_part")

    def __repr__(self) -> str:
        return f"{ResultMixin.__repr__(self)[:-1]}, case={self.case.name!r})"

    def _report(self, units) -> str:
        from ..reports.targeting import orientation_sweep_report

        return orientation_sweep_report(self, units)

    def to_dict(self) -> dict:
        """The sweep in SI: ``orientations_rad``, ``miss_m``, ``closed_form_miss_m``, ...

        The keys of ``rvcomp compensate --plot --json``'s ``orientation_sweep``;
        ``closed_form`` is written ``closed_form_miss_m`` (a miss, as the
        compensation's own ``closed_form_miss_m``).
        """
        return {"orientations_rad": self.orientations, "miss_m": self.miss,
                "closed_form_miss_m": self.closed_form,
                "deflection_lead_rad": self.deflection_lead(),
                "plane_independent_miss_m": self.plane_independent_part}

    def to_dataframe(self):
        """One row per plane ψ_0: ``orientation_rad``, the 3-D miss and the closed form [m]."""
        import pandas as pd

        data = {"orientation_rad": self.orientations, "miss_downrange_m": self.miss[:, 0],
                "miss_crossrange_m": self.miss[:, 1]}
        if self.closed_form is not None:
            data.update({"closed_form_miss_downrange_m": self.closed_form[:, 0],
                         "closed_form_miss_crossrange_m": self.closed_form[:, 1]})
        return pd.DataFrame(data)

    def deflection_lead(self) -> float:
        """The lead angle λ [rad] of the 3-D deflection over the plane (docs/frames.md).

        :func:`miss_lead_angle` of the simulated misses: −84 deg for the
        paper's case, against the closed form's −90 deg.
        """
        return miss_lead_angle(self.miss, self.orientations, self.case.entry.flight_path_angle)


def orientation_sweep(case, settings: TargetingSettings | None = None, points: int = 36,
                      workers: int = 1) -> OrientationSweep:
    """The miss for ``points`` misalignment planes evenly spread over 360 deg.

    The trajectories run as one ``Function.map(points, "thread", workers)`` call
    (serial by default). On wgs84 the misses are measured in the ground frame at
    the target, or at the nominal impact without one.

    Parameters
    ----------
    case : Case
        The case; its misalignment orientation is replaced.
    settings : TargetingSettings, optional
        Earth model, integrator and impact altitude; default the case's.
    points : int
        Number of planes, ≥ 4.
    workers : int
        Threads of ``Function.map``: 1 (the default) maps serially; more threads
        were measured no faster on two cores (worker processes are the parallel path).

    Returns
    -------
    OrientationSweep
        The misses [m] per plane [rad], with the closed form for a
        ``"zero-coning"`` entry.
    """
    settings = settings or case_targeting_settings(case)
    if points < 4:
        raise CaseError("points", points, "must be at least 4")
    orientations = np.linspace(0.0, 2.0 * math.pi, points, endpoint=False)
    earth = resolve_ground_frame(case, settings.earth, settings.reference_integrator,
                                 impact_altitude=settings.impact_altitude,
                                 target=settings.target_geodetic)
    base = trajectory_parameters(case, earth, impact_altitude=settings.impact_altitude)
    columns = np.repeat(base[:, None], points, axis=1)
    columns[parameter_index("misalignment_orientation")] = orientations
    mapped = mapped_miss_function(model_structure(case, earth), None, settings.integrator,
                                  points, workers)
    out = call_cvodes(mapped, (columns,), f"orientation_sweep({case.name})")
    refuse_ascent(out[3], f"orientation_sweep({case.name})")
    misses = np.asarray(out[0], dtype=float).T
    closed = (np.array([closed_form_miss(case, psi).vector for psi in orientations])
              if case.entry.motion == "zero-coning" else None)
    return OrientationSweep(case, orientations, misses, closed, misses.mean(axis=0))
