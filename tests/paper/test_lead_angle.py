"""The lead angle λ of the deflection over the misalignment plane: one definition (docs/frames.md:
from the plane ψ_0 to the deflection i V̄, positive toward increasing ψ), one function, and the
paper's report, the 3-D sweep and the closed form all printing it that way."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from rvcomp import paper
from rvcomp.targeting import OrientationSweep
from rvcomp.targeting.orientation import deflection_lead_angle, miss_lead_angle


def _by_hand(deflection: complex, orientation: float) -> float:
    """λ [deg] from the direction angles, wrapped into (−180, 180]."""
    lead = math.degrees(math.atan2(deflection.imag, deflection.real) - orientation)
    return lead - 360.0 * math.ceil((lead - 180.0) / 360.0)


@pytest.mark.parametrize("deflection, orientation, expected", [
    (1j, 0.0, 90.0),                   # a deflection to the right of a nose-up plane
    (-1j, 0.0, -90.0),                 # to the left: the paper's case
    (-1.0, math.radians(30), 150.0),
    (complex(-1, -1e-9), 0.0, -180.0 + math.degrees(1e-9)),
    (1.0, math.radians(-170), 170.0),
])
def test_lead_angle_from_the_plane_toward_increasing_psi(deflection, orientation, expected):
    assert _by_hand(deflection, orientation) == pytest.approx(expected, abs=1e-9)
    assert math.degrees(deflection_lead_angle(deflection, orientation)) == pytest.approx(
        expected, abs=1e-9)


def test_lead_angle_turns_with_the_plane():
    rng = np.random.default_rng(3)
    for deflection, orientation, turn in zip(rng.normal(size=20) + 1j * rng.normal(size=20),
                                             rng.uniform(-4, 4, 20), rng.uniform(-4, 4, 20),
                                             strict=True):
        turned = deflection * np.exp(1j * turn)
        assert math.degrees(deflection_lead_angle(turned, orientation + turn)) == \
            pytest.approx(_by_hand(complex(deflection), orientation), abs=1e-9)


def test_the_report_prints_the_lead_of_i_v_bar(rep):
    # The physical deflection is i V̄ (frames: V = −i ΔV_phys); with ψ_0 = 0 its direction is
    # atan2(v̄, −w̄): −92.9 deg for the simulation's V̄ = (−2.599 + 0.130 i) ft/s.
    v_bar = rep.result.dispersion_velocity
    expected = math.degrees(math.atan2(v_bar.real, -v_bar.imag))
    assert expected == pytest.approx(-92.86, abs=0.01)
    lead = rep.deflection_plane["lead_simulation_rad"]
    assert math.degrees(lead) == pytest.approx(expected, abs=1e-9)
    assert rep.number("lead angle λ").rvcomp == pytest.approx(lead, abs=0)
    assert math.degrees(rep.deflection_plane["lead_eq23_rad"]) == pytest.approx(-90.0, abs=1e-9)
    text = paper.report_markdown(rep)
    assert (f"{math.degrees(lead):+.1f} deg in the simulation, "
            f"{math.degrees(rep.deflection_plane['lead_closed_form_rad']):+.1f} deg from the "
            "corrected closed-form Ḡ, -90.0 deg from Eq. 23") in text


@pytest.mark.parametrize("lead_deg", [-84.1, 90.0, 179.0])
def test_the_sweeps_lead_is_the_phase_of_its_first_harmonic(lead_deg):
    # Misses built as the closed form's: the cross-plane deflection A e^{i(ψ_0 + λ)} mapped to
    # the ground (downrange × 1/sin γ), with a plane-independent drag term and a 2nd harmonic.
    gamma, psi = math.radians(30), np.linspace(0, 2 * math.pi, 36, endpoint=False)
    deflection = 20.0 * np.exp(1j * (psi + math.radians(lead_deg))) + 3.0 * np.exp(2j * psi)
    miss = np.column_stack([deflection.real / math.sin(gamma) - 5.6, deflection.imag])
    case = SimpleNamespace(entry=SimpleNamespace(flight_path_angle=gamma))
    sweep = OrientationSweep(case, psi, miss, None, miss.mean(axis=0))
    assert math.degrees(sweep.deflection_lead()) == pytest.approx(lead_deg, abs=1e-9)
    assert miss_lead_angle(miss, psi, gamma) == sweep.deflection_lead()
