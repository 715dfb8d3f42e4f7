# Franka Emika Panda: the FR3's kinematics (modified DH) with the Panda's joint position and velocity limits.
name: panda
description: Franka Emika Panda (7 DoF), kinematics and limits of Franka's documentation
convention: modified
links:
  - {joint: panda_joint1, a: 0.0, d: 0.333, alpha: 0.0, lower: -2.8973, upper: 2.8973, velocity: 2.175}
  - {joint: panda_joint2, a: 0.0, d: 0.0, alpha: -1.5707963, lower: -1.7628, upper: 1.7628, velocity: 2.175}
  - {joint: panda_joint3, a: 0.0, d: 0.316, alpha: 1.5707963, lower: -2.8973, upper: 2.8973, velocity: 2.175}
  - {joint: panda_joint4, a: 0.0825, d: 0.0, alpha: 1.5707963, lower: -3.0718, upper: -0.0698, velocity: 2.175}
  - {joint: panda_joint5, a: -0.0825, d: 0.384, alpha: -1.5707963, lower: -2.8973, upper: 2.8973, velocity: 2.61}
  - {joint: panda_joint6, a: 0.0, d: 0.0, alpha: 1.5707963, lower: -0.0175, upper: 3.7525, velocity: 2.61}
  - {joint: panda_joint7, a: 0.088, d: 0.0, alpha: 1.5707963, lower: -2.8973, upper: 2.8973, velocity: 2.61}
flange: {a: 0.0, d: 0.107, alpha: 0.0}
link_radius: 0.06
mass: 18.0
home: [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785]
