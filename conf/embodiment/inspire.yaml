# Inspire hand (Unitree H1 version): 12 joints, the 6 mimic couplings simulated as independent joints.
defaults:
  - embodiment_schema
  - _self_

name: inspire
description: Inspire dexterous hand, 12 simulated joints (real hand 6 actuators); kinematics of Unitree's URDF
right:
  urdf: embodiments/inspire/right.urdf
  prefix: R_
  # ManipTrans: robot base = MANO wrist @ Rx(-pi/36) Rz(pi/36) Rz(-pi/2) Ry(pi)
  wrist_rotation: [{axis: x, deg: -5}, {axis: z, deg: 5}, {axis: z, deg: -90}, {axis: y, deg: 180}]
left:
  urdf: embodiments/inspire/left.urdf
  prefix: L_
  wrist_rotation: [{axis: x, deg: -5}, {axis: z, deg: -5}, {axis: z, deg: 90}]
root_body: hand_base_link
joints: [thumb_proximal_yaw_joint, thumb_proximal_pitch_joint, thumb_intermediate_joint, thumb_distal_joint,
         index_proximal_joint, index_intermediate_joint, middle_proximal_joint, middle_intermediate_joint,
         ring_proximal_joint, ring_intermediate_joint, pinky_proximal_joint, pinky_intermediate_joint]
keypoints:
  wrist: [{body: hand_base_link}]
  thumb_proximal: [{body: thumb_proximal}, {body: thumb_proximal_base}]
  thumb_intermediate: [{body: thumb_intermediate}]
  thumb_distal: [{body: thumb_distal}]
  thumb_tip: [{body: thumb_tip}]
  index_proximal: [{body: index_proximal}]
  index_intermediate: [{body: index_intermediate}]
  index_distal: []
  index_tip: [{body: index_tip}]
  middle_proximal: [{body: middle_proximal}]
  middle_intermediate: [{body: middle_intermediate}]
  middle_distal: []
  middle_tip: [{body: middle_tip}]
  ring_proximal: [{body: ring_proximal}]
  ring_intermediate: [{body: ring_intermediate}]
  ring_distal: []
  ring_tip: [{body: ring_tip}]
  pinky_proximal: [{body: pinky_proximal}]
  pinky_intermediate: [{body: pinky_intermediate}]
  pinky_distal: []
  pinky_tip: [{body: pinky_tip}]
fingertips:
  thumb: {body: thumb_tip}
  index: {body: index_tip}
  middle: {body: middle_tip}
  ring: {body: ring_tip}
  pinky: {body: pinky_tip}
contact_bodies: [thumb_distal, index_intermediate, middle_intermediate, ring_intermediate, pinky_intermediate]
self_collision: false
# The real RH56 hand: 6 drives (in its command order), the other 6 joints coupled by the vendor URDF's <mimic>
# ratios. Commands are 0-1000 with 1000 fully open: the vendor's direction is the inverse of the joint angle's
# (angle at the lower limit -> 1000, at the upper limit -> 0). Used by stage=deploy.
actuation:
  command_unit: rh56 (0-1000, 1000 = open)
  actuators:
    - {name: pinky, joint: pinky_proximal_joint, command: [1000, 0]}
    - {name: ring, joint: ring_proximal_joint, command: [1000, 0]}
    - {name: middle, joint: middle_proximal_joint, command: [1000, 0]}
    - {name: index, joint: index_proximal_joint, command: [1000, 0]}
    - {name: thumb_bend, joint: thumb_proximal_pitch_joint, command: [1000, 0]}
    - {name: thumb_rotate, joint: thumb_proximal_yaw_joint, command: [1000, 0]}
  mimic:
    thumb_intermediate_joint: {joint: thumb_proximal_pitch_joint, multiplier: 1.6}
    thumb_distal_joint: {joint: thumb_proximal_pitch_joint, multiplier: 2.4}
    index_intermediate_joint: {joint: index_proximal_joint, multiplier: 1.0}
    middle_intermediate_joint: {joint: middle_proximal_joint, multiplier: 1.0}
    ring_intermediate_joint: {joint: ring_proximal_joint, multiplier: 1.0}
    pinky_intermediate_joint: {joint: pinky_proximal_joint, multiplier: 1.0}
