"""Batched keypoint IK: human keypoints -> robot wrist (root) pose + joint angles, every frame at once."""

from maniptrans.retarget.cache import CACHE_VERSION, cache_key, cache_path, retarget_cache_dir
from maniptrans.retarget.ik import KeypointProblem, keypoint_weights, retarget_keypoints
from maniptrans.retarget.result import RetargetResult, kinematic_floor
from maniptrans.retarget.sequence import retarget_hand, retarget_sequence
from maniptrans.retarget.settings import TIP_WEIGHTS, RetargetSettings

__all__ = [
    "CACHE_VERSION",
    "TIP_WEIGHTS",
    "KeypointProblem",
    "RetargetResult",
    "RetargetSettings",
    "cache_key",
    "cache_path",
    "keypoint_weights",
    "kinematic_floor",
    "retarget_cache_dir",
    "retarget_hand",
    "retarget_keypoints",
    "retarget_sequence",
]
