name: floating_box
description: >
  A 20 m x 10 m box floating at 5 m draught with linear hydrostatics and linear damping, released with a
  heave and a roll offset: heave and roll decay as damped oscillators (checked against the closed form).
vessel:
  mass: 1025 t                       # = rho * 20 m * 10 m * 5 m
  radii_of_gyration: {kxx: 3.5 m, kyy: 6 m, kzz: 6.5 m}
  added_mass:
    diagonal: {surge: 100 t, sway: 600 t, heave: 800 t, roll: 2.0e6 kg*m^2, pitch: 3.0e7 kg*m^2, yaw: 2.0e7 kg*m^2}
environment:
  water_density: 1025 kg/m^3
  gravity: 9.81 m/s^2
forces:
  - model: gravity
  - model: linear_hydrostatics
    name: hydrostatics
    waterplane_area: 200 m^2
    gm_transverse: 1.2 m
    gm_longitudinal: 6.0 m
  - model: linear_damping
    name: damping
    diagonal: {surge: 2e4 N*s/m, sway: 5e4 N*s/m, heave: 2.5e5 N*s/m, roll: 1.5e6 N*m*s, pitch: 5e7 N*m*s, yaw: 2e7 N*m*s}
initial:
  z: 0.05 m
  phi: 1 deg
simulation:
  t_end: 120 s
  dt: 0.01 s
  output_step: 0.05 s
