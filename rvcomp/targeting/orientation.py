"""The miss as the misalignment plane turns through 360 deg, exact and closed form."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..case.targeting import TargetingSettings, case_targeting_settings
from ..errors import CaseError
from ..models import parameters
from ..models.integration import call_cvodes
from ..models.trajectory import (
    mapped_miss_function,
    parameter_index,
    refuse_ascent,
    trajectory_parameters,
)
from ..theory.ground_miss import closed_form_miss

__all__ = ["OrientationSweep", "orientation_sweep"]


@dataclass(frozen=True)
class OrientationSweep:
    """The miss as the misalignment plane turns (SI).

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

    def deflection_lead(self) -> float:
        """By how much the deflection leads the misalignment plane [rad], from the sweep.

        The first harmonic of the miss in ψ_0, mapped back to the cross plane
        (downrange × sin γ, crossrange), has a phase φ − ψ_0 that is the lead;
        the negative value means leading in the sense of decreasing ψ (the
        negative precession for p > 0).
        """
        gamma = self.case.entry.flight_path_angle
        cross_plane = self.miss[:, 0] * math.sin(gamma) + 1j * self.miss[:, 1]
        harmonic = np.mean(cross_plane * np.exp(-1j * self.orientations))
        return float(np.angle(harmonic))


def orientation_sweep(case, settings: TargetingSettings | None = None, points: int = 36,
                      workers: int = 2) -> OrientationSweep:
    """The miss for ``points`` misalignment planes evenly spread over 360 deg.

    The trajectories run as one ``Function.map(points, "thread", workers)`` call.

    Parameters
    ----------
    case : Case
        The case; its misalignment orientation is replaced.
    settings : TargetingSettings, optional
        Earth model, integrator and impact altitude; default the case's.
    points : int
        Number of planes, ≥ 4.
    workers : int
        Threads.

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
    base = trajectory_parameters(case, settings.earth, impact_altitude=settings.impact_altitude)
    columns = np.repeat(base[:, None], points, axis=1)
    columns[parameter_index("misalignment_orientation")] = orientations
    mapped = mapped_miss_function(settings.earth.model, parameters.atmosphere_kind(case.atmosphere),
                                  settings.integrator, points, workers)
    out = call_cvodes(mapped, (columns,), f"orientation_sweep({case.name})")
    refuse_ascent(out[3], f"orientation_sweep({case.name})")
    misses = np.asarray(out[0], dtype=float).T
    closed = (np.array([closed_form_miss(case, psi).vector for psi in orientations])
              if case.entry.motion == "zero-coning" else None)
    return OrientationSweep(case, orientations, misses, closed, misses.mean(axis=0))
