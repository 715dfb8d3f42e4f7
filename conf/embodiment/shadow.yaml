# Shadow Dexterous Hand without arm: 22 joints (FF/MF/RF J4..J1, LF J5..J1, TH J5..J1), palm root.
defaults:
  - embodiment_schema
  - _self_

name: shadow
description: Shadow Dexterous Hand E3M5, no arm, 22 joints; kinematics of dex-urdf's model
right:
  urdf: embodiments/shadow/right.urdf
  wrist_rotation: [{axis: y, deg: -90}]
left:
  urdf: embodiments/shadow/left.urdf
  wrist_rotation: [{axis: y, deg: 90}]
root_body: palm
joints: [FFJ4, FFJ3, FFJ2, FFJ1, MFJ4, MFJ3, MFJ2, MFJ1, RFJ4, RFJ3, RFJ2, RFJ1,
         LFJ5, LFJ4, LFJ3, LFJ2, LFJ1, THJ5, THJ4, THJ3, THJ2, THJ1]
keypoints:
  wrist: [{body: palm}]
  thumb_proximal: [{body: thbase}, {body: thproximal}]
  thumb_intermediate: [{body: thhub}, {body: thmiddle}]
  thumb_distal: [{body: thdistal}]
  thumb_tip: [{body: thtip}]
  index_proximal: [{body: ffknuckle}, {body: ffproximal}]
  index_intermediate: [{body: ffmiddle}]
  index_distal: [{body: ffdistal}]
  index_tip: [{body: fftip}]
  middle_proximal: [{body: mfknuckle}, {body: mfproximal}]
  middle_intermediate: [{body: mfmiddle}]
  middle_distal: [{body: mfdistal}]
  middle_tip: [{body: mftip}]
  ring_proximal: [{body: rfknuckle}, {body: rfproximal}]
  ring_intermediate: [{body: rfmiddle}]
  ring_distal: [{body: rfdistal}]
  ring_tip: [{body: rftip}]
  pinky_proximal: [{body: lfmetacarpal}, {body: lfknuckle}, {body: lfproximal}]
  pinky_intermediate: [{body: lfmiddle}]
  pinky_distal: [{body: lfdistal}]
  pinky_tip: [{body: lftip}]
# the tip links sit 26 mm (thumb 27.5 mm) beyond the distal joints
fingertips:
  thumb: {body: thtip}
  index: {body: fftip}
  middle: {body: mftip}
  ring: {body: rftip}
  pinky: {body: lftip}
contact_bodies: [thdistal, ffdistal, mfdistal, rfdistal, lfdistal]
self_collision: false
# the official wrist gears (8.3 N, 0.33 N m) move this 1.27 kg hand at most 0.33 m/s (the Inspire: 2.2) and turn it at
# 20 rad/s^2 (the Inspire: 235): give it about the Inspire's accelerations (README, "Measured departures")
wrist: {force_accel: 43.4, torque_accel: 217.0}
