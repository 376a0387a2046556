name: torque_free_body
description: >
  A free rigid body with no force at all and an asymmetric inertia tensor with products of inertia.
  Angular momentum in NED and kinetic energy are conserved; the test checks both over 1000 rotation periods.
vessel:
  mass: 1000 kg
  centre_of_gravity: {x: 0.5 m, y: -0.2 m, z: 0.3 m}
  inertia: {Ixx: 1200 kg*m^2, Iyy: 2500 kg*m^2, Izz: 3100 kg*m^2, Ixy: -150 kg*m^2, Ixz: 80 kg*m^2, Iyz: -120 kg*m^2}
forces: []
initial:
  phi: 10 deg
  theta: -5 deg
  psi: 30 deg
  u: 1 m/s
  v: 0.2 m/s
  p: 0.4 rad/s
  q: 0.05 rad/s
  r: 0.3 rad/s
simulation:
  t_end: 12600 s                     # 1000 periods of the 0.50 rad/s initial rotation
  dt: 0.01 s
  output_step: 1 s
