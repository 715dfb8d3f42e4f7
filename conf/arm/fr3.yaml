# Franka Research 3: 7 joints. Kinematics: Franka's published modified (Craig) DH parameters; joint position and
# velocity limits from Franka's datasheet. Links are capsule proxies for collision checks (no meshes).
name: fr3
description: Franka Research 3 (7 DoF), kinematics and limits of Franka's documentation
convention: modified  # DH: modified (Craig; a, alpha of the previous link) or standard
links:
  - {joint: fr3_joint1, a: 0.0, d: 0.333, alpha: 0.0, lower: -2.7437, upper: 2.7437, velocity: 2.62}
  - {joint: fr3_joint2, a: 0.0, d: 0.0, alpha: -1.5707963, lower: -1.7837, upper: 1.7837, velocity: 2.62}
  - {joint: fr3_joint3, a: 0.0, d: 0.316, alpha: 1.5707963, lower: -2.9007, upper: 2.9007, velocity: 2.62}
  - {joint: fr3_joint4, a: 0.0825, d: 0.0, alpha: 1.5707963, lower: -3.0421, upper: -0.1518, velocity: 2.62}
  - {joint: fr3_joint5, a: -0.0825, d: 0.384, alpha: -1.5707963, lower: -2.8065, upper: 2.8065, velocity: 5.26}
  - {joint: fr3_joint6, a: 0.0, d: 0.0, alpha: 1.5707963, lower: 0.5445, upper: 4.5169, velocity: 4.18}
  - {joint: fr3_joint7, a: 0.088, d: 0.0, alpha: 1.5707963, lower: -3.0159, upper: 3.0159, velocity: 5.26}
flange: {a: 0.0, d: 0.107, alpha: 0.0}  # the last joint's frame to the flange (hand mount)
link_radius: 0.06  # m, collision capsules
mass: 17.8  # kg, spread over the links for the replay's inertia
home: [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785]
