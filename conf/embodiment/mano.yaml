# Articulated MANO hand (mean shape): 22 joints, capsule bones, built by maniptrans.embodiments.mano_hand.
defaults:
  - embodiment_schema
  - _self_

name: mano
description: articulated MANO hand, mean shape, 22 joints (fingers 1y 1z 2 3; thumb 1x 1y 1z 2y 2z 3)
# the (shifted) human wrist keypoint sits 25% of wrist->middle MCP behind the MANO root joint
right:
  urdf: embodiments/mano/right.urdf
  wrist_translation: [0.023665, 0.00037, 0.000839]
left:
  urdf: embodiments/mano/left.urdf
  mirror_offsets: x   # the left hand is the right one mirrored in x
  wrist_translation: [-0.023665, 0.00037, 0.000839]
root_body: wrist
joints: [index_1y, index_1z, index_2, index_3, middle_1y, middle_1z, middle_2, middle_3,
         ring_1y, ring_1z, ring_2, ring_3, pinky_1y, pinky_1z, pinky_2, pinky_3,
         thumb_1x, thumb_1y, thumb_1z, thumb_2y, thumb_2z, thumb_3]
keypoints:
  # ManipTrans' wrist keypoint: MANO joint 0 moved 25% of (middle_proximal - wrist) away from the fingers
  wrist: [{body: wrist, offset: [0.023665, 0.00037, 0.000839]}]
  thumb_proximal: [{body: thumb_proximal}]
  thumb_intermediate: [{body: thumb_intermediate}]
  thumb_distal: [{body: thumb_distal}]
  thumb_tip: [{body: thumb_tip}]
  index_proximal: [{body: index_proximal}]
  index_intermediate: [{body: index_intermediate}]
  index_distal: [{body: index_distal}]
  index_tip: [{body: index_tip}]
  middle_proximal: [{body: middle_proximal}]
  middle_intermediate: [{body: middle_intermediate}]
  middle_distal: [{body: middle_distal}]
  middle_tip: [{body: middle_tip}]
  ring_proximal: [{body: ring_proximal}]
  ring_intermediate: [{body: ring_intermediate}]
  ring_distal: [{body: ring_distal}]
  ring_tip: [{body: ring_tip}]
  pinky_proximal: [{body: pinky_proximal}]
  pinky_intermediate: [{body: pinky_intermediate}]
  pinky_distal: [{body: pinky_distal}]
  pinky_tip: [{body: pinky_tip}]
fingertips:
  thumb: {body: thumb_tip}
  index: {body: index_tip}
  middle: {body: middle_tip}
  ring: {body: ring_tip}
  pinky: {body: pinky_tip}
contact_bodies: [thumb_distal, index_distal, middle_distal, ring_distal, pinky_distal]
self_collision: false
