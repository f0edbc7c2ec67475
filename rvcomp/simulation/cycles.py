"""Precession cycles of an exact solution: the per-cycle means, the net dispersion, h_1.

The one home of the quantities every exact solution is summarised by, whatever
model produced it (:func:`rvcomp.simulate`, the studies' batches, the paper's
figures): the unwrapped precession angle, the complete precession cycles and
their lift-angle means (1/Δψ)∮V dψ, the net dispersion velocity over all
complete cycles, and the altitude where the lift vector has turned through a
quarter cycle (the exact counterpart of the h_1 of Eqs. 29-30).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Cycle", "output_altitudes", "unwrapped_precession", "precession_angle",
           "precession_cycles", "net_dispersion_velocity", "turn_altitude"]


@dataclass(frozen=True)
class Cycle:
    """One complete precession cycle of the lift vector.

    Attributes
    ----------
    altitude_start, altitude_end : float
        Altitudes [m] where the cycle begins and ends.
    time_start, time_end : float
        Times [s] since entry.
    mean_v, mean_w : float
        (1/Δψ)∫ V dψ over the cycle, real and imaginary parts [m/s].
    """

    altitude_start: float
    altitude_end: float
    time_start: float
    time_end: float
    mean_v: float
    mean_w: float



def output_altitudes(case) -> np.ndarray:
    """The altitudes [m] of the output grid of a straight-path solution of ``case``.

    The models integrate over σ = (h_0 − h)/(h_0 − h_stop) ∈ [0, 1] with
    ``case.simulation.output_points`` uniform outputs, both ends included.

    Parameters
    ----------
    case : Case
        The case; its entry altitude, stop altitude and output points are used.

    Returns
    -------
    ndarray
        h [m] at each output point, from entry down.
    """
    opts = case.simulation
    sigma = np.linspace(0.0, 1.0, opts.output_points)
    return case.entry.altitude - sigma * (case.entry.altitude - opts.stop_altitude)


def unwrapped_precession(zeta: np.ndarray, psi0: float) -> tuple[np.ndarray, np.ndarray]:
    """Continuous precession angle ψ [rad] from samples of ζ = sin θ e^{iψ}.

    Parameters
    ----------
    zeta : ndarray of complex
        The complex angle of attack along the solution.
    psi0 : float
        ψ(0) [rad]; the result starts there exactly.

    Returns
    -------
    psi : ndarray
        ψ unwrapped [rad]; where ζ = 0 it holds the last defined angle.
    defined : ndarray of bool
        Where ζ ≠ 0, so that ψ is defined.
    """
    defined = np.abs(zeta) > 0
    if not np.any(defined):
        return np.full(zeta.shape, psi0), defined
    angle = np.angle(zeta)
    if defined.all():
        filled = angle
    else:
        # Carry the last defined angle across samples where ζ vanishes.
        filled = np.where(defined, angle, np.nan)
        idx = np.where(defined, np.arange(zeta.size), 0)
        np.maximum.accumulate(idx, out=idx)
        first = int(np.argmax(defined))
        filled = filled[idx]
        filled[:first] = angle[first]
    psi = _unwrap(filled)
    return psi + (psi0 - psi[0]), defined


def _unwrap(angle: np.ndarray) -> np.ndarray:
    """``numpy.unwrap(angle)``, bit for bit, its correction computed only where angle jumps.

    numpy's arithmetic (period 2π, jumps of at least π corrected, a jump of
    exactly π kept in the direction of the step), but the modulo only on the
    few steps that cross the branch cut of ``numpy.angle`` instead of all 4000.
    """
    step = np.diff(angle)
    correction = np.zeros_like(step)
    jumps = np.flatnonzero(~(np.abs(step) < np.pi))
    if jumps.size:
        jump = step[jumps]
        wrapped = np.mod(jump + np.pi, 2 * np.pi) + -np.pi
        wrapped[(wrapped == -np.pi) & (jump > 0)] = np.pi
        correction[jumps] = wrapped - jump
    unwrapped = np.array(angle, dtype=float, copy=True)
    unwrapped[1:] = angle[1:] + correction.cumsum()
    return unwrapped


def precession_cycles(time_, altitude, psi, v, w) -> list[Cycle]:
    """Split the solution into complete precession cycles and average V over each.

    A cycle ends when the accumulated precession angle |ψ − ψ(0)| first
    reaches the next multiple of 2π in the direction of the net precession.
    The mean of V over a cycle is (1/Δψ)∫V dψ by the trapezoidal rule on the
    output grid, with the cycle ends interpolated linearly between samples.

    Parameters
    ----------
    time_ : ndarray
        t [s] at the output points.
    altitude : ndarray
        h [m].
    psi : ndarray
        ψ unwrapped [rad] (:func:`unwrapped_precession`).
    v, w : ndarray
        The transverse velocity components [m/s].

    Returns
    -------
    list of Cycle
        The complete cycles in order, each with its mean v and w [m/s]; empty
        if ψ does not turn.
    """
    turned = psi - psi[0]
    direction = np.sign(turned[-1])
    if direction == 0:
        return []
    progress = direction * turned
    columns = np.vstack([progress, v, w, time_, altitude])
    # The first sample where the progress reaches 2πk is the first where its running
    # maximum does, and the running maximum is sorted: one search for all the cycle ends.
    reached = np.maximum.accumulate(progress)
    targets = 2 * np.pi * np.arange(1, int(reached[-1] // (2 * np.pi)) + 1)
    if targets.size == 0:
        return []
    j = np.searchsorted(reached, targets, side="left")
    frac = (targets - progress[j - 1]) / (progress[j] - progress[j - 1])
    ends = columns[:, j - 1] + frac * (columns[:, j] - columns[:, j - 1])
    starts = np.column_stack([columns[:, 0], ends[:, :-1]])
    # Cycle k runs from its start (the previous end, interpolated) through the samples
    # first_k .. j_k - 1 to its end, first_k the sample after the previous end's sample
    # (the first sample for the first cycle): the trapezoidal rule in ψ over those points.
    first = np.concatenate([[1], j[:-1] + 1])
    last = j - 1
    means = [_cycle_integrals(progress, y, starts[0], starts[row], ends[0], ends[row],
                              first, last) / (ends[0] - starts[0]) for row, y in ((1, v), (2, w))]
    return [Cycle(altitude_start=float(a0), altitude_end=float(a1), time_start=float(t0),
                  time_end=float(t1), mean_v=float(mv), mean_w=float(mw))
            for a0, a1, t0, t1, mv, mw in zip(starts[4], ends[4], starts[3], ends[3], *means,
                                              strict=True)]


def _cycle_integrals(x, y, x_start, y_start, x_end, y_end, first, last) -> np.ndarray:
    """∫ y dx by the trapezoidal rule over each cycle's points (start, samples, end).

    The samples of cycle k are ``first[k]`` .. ``last[k]`` (none when first > last).
    """
    panels = np.diff(x) * (y[1:] + y[:-1]) / 2.0      # sample i to sample i + 1
    inside = np.zeros(first.size)
    # Whole panels between the samples first .. last: panels first .. last - 1.
    full = first < last
    if np.any(full):
        bounds = np.column_stack([first[full], last[full]]).ravel()
        inside[full] = np.add.reduceat(panels, bounds)[::2]
    has_samples = first <= last
    safe_first = np.where(has_samples, first, 0)
    safe_last = np.where(has_samples, last, 0)
    opening = (x[safe_first] - x_start) * (y[safe_first] + y_start) / 2.0
    closing = (x_end - x[safe_last]) * (y_end + y[safe_last]) / 2.0
    direct = (x_end - x_start) * (y_end + y_start) / 2.0
    return np.where(has_samples, opening + inside + closing, direct)


def precession_angle(states: np.ndarray, formulation: str, psi0: float) -> np.ndarray:
    """ψ unwrapped [rad] along a straight-path solution, in either formulation.

    Parameters
    ----------
    states : ndarray
        Physical states of :mod:`rvcomp.models.straight_path`, one column per
        output point.
    formulation : {"complex", "euler"}
        Their formulation (:data:`rvcomp.models.straight_path.STATES`).
    psi0 : float
        ψ(0) [rad].

    Returns
    -------
    ndarray
        ψ [rad] at each output point.
    """
    from ..models.straight_path import state_index

    if formulation == "complex":
        zeta = (states[state_index("complex", "zeta_re")]
                + 1j * states[state_index("complex", "zeta_im")])
        return unwrapped_precession(zeta, psi0)[0]
    return states[state_index("euler", "psi")]


def net_dispersion_velocity(cycles, v: np.ndarray, w: np.ndarray) -> complex:
    """The net dispersion velocity [m/s]: the mean of V over all complete cycles.

    Where the solution holds no complete cycle (ψ turns less than 2π, or not at
    all), the deflection is not yet averaged and the final V is returned.

    Parameters
    ----------
    cycles : list of Cycle
        The complete cycles (:func:`precession_cycles`).
    v, w : ndarray
        The transverse velocity components [m/s] along the solution.

    Returns
    -------
    complex
        v̄ + i w̄ [m/s].
    """
    if cycles:
        return complex(np.mean([c.mean_v for c in cycles]), np.mean([c.mean_w for c in cycles]))
    return complex(v[-1], w[-1])


def turn_altitude(altitude: np.ndarray, psi: np.ndarray, angle: float = math.pi / 2) -> float:
    """The altitude [m] where the lift vector has first turned through ``angle``.

    With ``angle`` = π/2 this is the exact counterpart of the h_1 of Eqs.
    29-30: |ψ − ψ(0)| first reaches π/2, interpolated linearly between output
    points.

    Parameters
    ----------
    altitude : ndarray
        h [m] at the output points, from entry down.
    psi : ndarray
        ψ unwrapped [rad] at the same points.
    angle : float
        Precession angle turned since entry [rad].

    Returns
    -------
    float
        The altitude [m]; NaN if ψ never turns that far.
    """
    turned = np.abs(psi - psi[0])
    above = np.nonzero(turned >= angle)[0]
    if above.size == 0:
        return math.nan
    j = int(above[0])
    frac = (angle - turned[j - 1]) / (turned[j] - turned[j - 1])
    return float(altitude[j - 1] + frac * (altitude[j] - altitude[j - 1]))
