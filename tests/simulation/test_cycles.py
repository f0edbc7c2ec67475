"""Precession cycles against a plain per-cycle loop (np.trapezoid over each cycle's points)."""

import numpy as np
import pytest

from rvcomp.simulation.cycles import precession_cycles


def _loop_cycles(time_, altitude, psi, v, w):
    """The definition, cycle by cycle: ends where |ψ − ψ(0)| first reaches 2πk."""
    turned = psi - psi[0]
    direction = np.sign(turned[-1])
    progress = direction * turned
    columns = np.vstack([progress, v, w, time_, altitude])
    cycles, start_j, start = [], 0, columns[:, 0]
    k = 1
    while np.any(progress >= 2 * np.pi * k):
        j = int(np.flatnonzero(progress >= 2 * np.pi * k)[0])
        frac = (2 * np.pi * k - progress[j - 1]) / (progress[j] - progress[j - 1])
        end = columns[:, j - 1] + frac * (columns[:, j] - columns[:, j - 1])
        seg = np.column_stack([start, columns[:, start_j + 1:j], end])
        dpsi = seg[0, -1] - seg[0, 0]
        cycles.append((start[4], end[4], start[3], end[3],
                       np.trapezoid(seg[1], seg[0]) / dpsi, np.trapezoid(seg[2], seg[0]) / dpsi))
        start_j, start, k = j, end, k + 1
    return cycles


@pytest.mark.parametrize("seed", range(40))
def test_cycles_match_the_per_cycle_definition(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 400))
    # ψ wandering back and forth (a cycle ends at the first crossing), steps up to ~2π.
    psi = np.concatenate([[0.0], np.cumsum(rng.normal(0.4, 1.0, n - 1))])
    v, w = rng.normal(size=n), rng.normal(size=n)
    time_ = np.arange(n) * 0.01
    altitude = 90e3 - 10.0 * np.arange(n)
    expected = _loop_cycles(time_, altitude, psi, v, w)
    got = precession_cycles(time_, altitude, psi, v, w)
    assert len(got) == len(expected)
    for c, (h0, h1, t0, t1, mean_v, mean_w) in zip(got, expected, strict=True):
        assert (c.altitude_start, c.altitude_end, c.time_start, c.time_end) == (h0, h1, t0, t1)
        # Only the order of the trapezoid sums differs: measured at most 1.5e-16 of the
        # largest |V| over these draws (7e-14 relative on simulated paper-case cycles,
        # where V oscillates about its mean); 1e-14 leaves a 60x margin.
        scale = max(np.abs(v).max(), np.abs(w).max())
        assert c.mean_v == pytest.approx(mean_v, abs=1e-14 * scale)
        assert c.mean_w == pytest.approx(mean_w, abs=1e-14 * scale)


def test_no_turn_and_no_complete_cycle():
    n = 50
    flat = np.zeros(n)
    args = (np.arange(n) * 1.0, -np.arange(n) * 1.0)
    assert precession_cycles(*args, flat, flat, flat) == []
    assert precession_cycles(*args, np.linspace(0, 6.0, n), flat, flat) == []
    assert len(precession_cycles(*args, -np.linspace(0, 13.0, n), flat + 1, flat)) == 2


def test_unwrap_is_numpys_bit_for_bit():
    from rvcomp.simulation.cycles import _unwrap

    rng = np.random.default_rng(3)
    for trial in range(300):
        n = int(rng.integers(2, 400))
        angle = np.angle(np.exp(1j * np.cumsum(rng.normal(0.0, rng.choice([0.3, 1.5, 3.0]), n))))
        if n > 3 and trial % 3 == 0:        # steps of exactly ±π, numpy's ambiguous case
            angle[1], angle[2] = angle[0] + np.pi, angle[0]
        np.testing.assert_array_equal(_unwrap(angle), np.unwrap(angle))
