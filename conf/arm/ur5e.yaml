# Universal Robots UR5e: 6 joints. Kinematics: UR's published standard DH parameters; limits +-2 pi (elbow +-pi
# in practice) and 180 deg/s from UR's datasheet. Links are capsule proxies for collision checks.
name: ur5e
description: Universal Robots UR5e (6 DoF), kinematics and limits of UR's documentation
convention: standard
links:
  - {joint: shoulder_pan_joint, a: 0.0, d: 0.1625, alpha: 1.5707963, lower: -6.2832, upper: 6.2832, velocity: 3.1416}
  - {joint: shoulder_lift_joint, a: -0.425, d: 0.0, alpha: 0.0, lower: -6.2832, upper: 6.2832, velocity: 3.1416}
  - {joint: elbow_joint, a: -0.3922, d: 0.0, alpha: 0.0, lower: -3.1416, upper: 3.1416, velocity: 3.1416}
  - {joint: wrist_1_joint, a: 0.0, d: 0.1333, alpha: 1.5707963, lower: -6.2832, upper: 6.2832, velocity: 3.1416}
  - {joint: wrist_2_joint, a: 0.0, d: 0.0997, alpha: -1.5707963, lower: -6.2832, upper: 6.2832, velocity: 3.1416}
  - {joint: wrist_3_joint, a: 0.0, d: 0.0996, alpha: 0.0, lower: -6.2832, upper: 6.2832, velocity: 3.1416}
flange: {a: 0.0, d: 0.0, alpha: 0.0}
link_radius: 0.05
mass: 20.7
home: [0.0, -1.9, 1.9, -1.57, -1.57, 0.0]
