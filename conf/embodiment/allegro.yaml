# Allegro hand V4: 16 joints, four fingers; the human ring AND pinky map to the ring finger.
defaults:
  - embodiment_schema
  - _self_

name: allegro
description: Allegro hand, 16 joints, four fingers (about 2x human size); kinematics of dex-urdf's model
right:
  urdf: embodiments/allegro/right.urdf
  # ManipTrans: robot base = MANO wrist @ Rx(pi/2) Ry(-pi/2); the human wrist is 9.5 cm behind base_link
  wrist_rotation: [{axis: x, deg: 90}, {axis: y, deg: -90}]
  wrist_translation: [0.0, 0.0, -0.095]
left:
  urdf: embodiments/allegro/left.urdf
  # ManipTrans: robot base = MANO wrist @ Rz(-pi/2) Rx(-pi/2)
  wrist_rotation: [{axis: z, deg: -90}, {axis: x, deg: -90}]
  wrist_translation: [0.0, 0.0, -0.095]
  # the left model numbers its fingers the other way round: index = links 8-11, ring = links 0-3
  body_map: {link_0.0: link_8.0, link_1.0: link_9.0, link_2.0: link_10.0, link_3.0: link_11.0,
             link_3.0_tip: link_11.0_tip, link_8.0: link_0.0, link_9.0: link_1.0, link_10.0: link_2.0,
             link_11.0: link_3.0, link_11.0_tip: link_3.0_tip}
root_body: base_link
joints: [joint_0.0, joint_1.0, joint_2.0, joint_3.0, joint_4.0, joint_5.0, joint_6.0, joint_7.0,
         joint_8.0, joint_9.0, joint_10.0, joint_11.0, joint_12.0, joint_13.0, joint_14.0, joint_15.0]
keypoints:
  wrist: [{body: base_link, offset: [0.0, 0.0, -0.095]}]
  thumb_proximal: [{body: link_12.0}, {body: link_13.0}]
  thumb_intermediate: [{body: link_14.0}]
  thumb_distal: [{body: link_15.0}]
  thumb_tip: [{body: link_15.0_tip}]
  index_proximal: [{body: link_0.0}, {body: link_1.0}]
  index_intermediate: [{body: link_2.0}]
  index_distal: [{body: link_3.0}]
  index_tip: [{body: link_3.0_tip}]
  middle_proximal: [{body: link_4.0}, {body: link_5.0}]
  middle_intermediate: [{body: link_6.0}]
  middle_distal: [{body: link_7.0}]
  middle_tip: [{body: link_7.0_tip}]
  ring_proximal: [{body: link_8.0}, {body: link_9.0}]
  ring_intermediate: [{body: link_10.0}]
  ring_distal: [{body: link_11.0}]
  ring_tip: [{body: link_11.0_tip}]
  pinky_proximal: [{body: link_8.0}, {body: link_9.0}]
  pinky_intermediate: [{body: link_10.0}]
  pinky_distal: [{body: link_11.0}]
  pinky_tip: [{body: link_11.0_tip}]
fingertips:
  thumb: {body: link_15.0_tip}
  index: {body: link_3.0_tip}
  middle: {body: link_7.0_tip}
  ring: {body: link_11.0_tip}
  pinky: {body: link_11.0_tip}
contact_bodies: [link_15.0, link_3.0, link_7.0, link_11.0, link_11.0]
# REFERENCE.md section 11: relax the finger thresholds to 8 cm for Allegro
reward_groups:
  thumb_tip: {threshold: 0.08}
  index_tip: {threshold: 0.08}
  middle_tip: {threshold: 0.08}
  ring_tip: {threshold: 0.08}
  pinky_tip: {threshold: 0.08}
self_collision: false
