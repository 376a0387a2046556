name: towed_box
description: >
  The floating box towed at an oblique heading: x = U t, y = 0, phi = 0 and psi = 15 deg forced, heave and
  pitch free (the paper's oblique-towing configuration, Eqs. 37-39 with ERRATA item 5: T_tau_mu along X, Y, K, N).
vessel:
  mass: 1025 t
  centre_of_gravity: {x: 0 m, y: 0 m, z: 0 m}
  radii_of_gyration: {kxx: 3.5 m, kyy: 6 m, kzz: 6.5 m}
  added_mass:
    diagonal: {surge: 100 t, sway: 600 t, heave: 800 t, roll: 2.0e6 kg*m^2, pitch: 3.0e7 kg*m^2, yaw: 2.0e7 kg*m^2}
forces:
  - model: gravity
  - model: linear_hydrostatics
    name: hydrostatics
    waterplane_area: 200 m^2
    gm_transverse: 1.2 m
    gm_longitudinal: 6.0 m
    centre_of_flotation_x: -0.5 m
  - model: linear_damping
    name: damping
    diagonal: {surge: 2e4 N*s/m, sway: 5e4 N*s/m, heave: 2.5e5 N*s/m, roll: 1.5e6 N*m*s, pitch: 5e7 N*m*s, yaw: 2e7 N*m*s}
  - model: quadratic_damping
    name: drag
    diagonal: {surge: 5e3 N*s^2/m^2, sway: 4e4 N*s^2/m^2}
  - model: constant_force
    name: wind_load
    force: {X: -5 kN, Y: 20 kN, Z: 0 N}
    point: {x: 4 m, y: 0 m, z: -6 m}
forcing:
  derivation: closed_form
  dofs:
    x: {motion: ramp, initial: 0 m, rate: 1.5 kn}
    y: {motion: constant, value: 0 m}
    phi: {motion: constant, value: 0 deg}
    psi: {motion: constant, value: 15 deg}
  extra_force: [force_x, force_y, moment_k, moment_n]
initial:
  z: 0.1 m
simulation:
  t_end: 200 s
  dt: 0.02 s
  output_step: 0.1 s
