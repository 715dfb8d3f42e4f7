# 21-keypoint hand tracks (OpenPose/MediaPipe or MANO order) from .npy/.pkl/.npz files; no objects.
defaults:
  - keypoints_schema
  - _self_
