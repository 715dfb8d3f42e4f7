"""The grip probe (a box squeezed between two plates) through the project's physics options: MuJoCo's default soft
contacts let it creep out whatever the squeeze; elliptic cones with a large impratio, or the noslip solver, hold it."""

import pytest
from omegaconf import OmegaConf

from maniptrans.config import SimConfig
from maniptrans.sim.grip_probe import slide_speed


def _sim(**changes) -> SimConfig:
    return OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(SimConfig), changes))


@pytest.mark.parametrize("force", [5.0, 20.0])
def test_mujocos_default_contacts_let_a_squeezed_box_creep_whatever_the_squeeze(force):
    assert slide_speed(_sim(cone="pyramidal", impratio=1.0, noslip_iterations=0), force) > 1.0  # cm/s


@pytest.mark.parametrize(
    "changes", [{"cone": "elliptic", "impratio": 10.0}, {"cone": "pyramidal", "impratio": 1.0, "noslip_iterations": 10}]
)
def test_elliptic_cones_or_the_noslip_solver_hold_it(changes):
    assert abs(slide_speed(_sim(**changes), 5.0)) < 0.1


def test_the_default_physics_holds_a_squeezed_box():
    assert abs(slide_speed(SimConfig(), 5.0)) < 0.1
