"""benchmarks/free_tracking.py: a hand tracked alone (its object removed), scored against the retargeted pose."""

import pytest

from maniptrans.embodiments import load_embodiment
from maniptrans.eval.baselines import RetargetOnlyPolicy
from maniptrans.retarget import retarget_sequence
from tests.benchmark_scripts import load_benchmark
from tests.sequences import fk_sequence


@pytest.fixture(scope="module")
def free_tracking():
    return load_benchmark("free_tracking")


def test_a_pd_replay_of_a_reachable_motion_stays_on_the_retargeted_pose(free_tracking):
    emb = load_embodiment("inspire")
    seq = free_tracking.hand_alone(fk_sequence(("right",), T=40, with_object=True, embodiment="inspire"), "right")
    assert seq.object_names == [] and seq.num_frames == 40
    retargeted = retarget_sequence(seq, emb, None, sides=["right"])["right"]
    r = free_tracking.track(emb, seq, "right", RetargetOnlyPolicy, retargeted)
    assert r["frames"] == 40  # no termination
    assert r["floor"] < 0.5  # the robot's own motion: the kinematic fit reaches it (cm)
    # measured 0.14 cm, 0.7 deg, 0.025 rad and E_ft 0.32 cm over a floor of 0.12
    assert r["root_cm"] < 0.5 and r["rot_deg"] < 3.0 and r["joint_rad"] < 0.08
    assert r["E_ft"] < r["floor"] + 0.5
