name: oblique_towing_bare_hull
description: >
  The oblique towing test of oblique_towing.yaml with hull forces only: MMG hull with its R'_0 resistance,
  hydrostatics and damping (no propeller, rudder or sails). The steady extra force is minus the MMG hull
  force at a drift angle of 15 deg (a test checks it to 0.1 %).
vessel: {file: vessels/kvlcc2.yaml, scale: 110}
environment: {water_density: 1000 kg/m^3}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - model: linear_damping
  - model: mmg_hull
    resistance: mmg
forcing:
  derivation: closed_form
  dofs:
    x: {motion: ramp, initial: 0 m, rate: 0.763 m/s}
    y: {motion: constant, value: 0 m}
    phi: {motion: constant, value: 0 deg}
    psi: {motion: constant, value: 15 deg}
  extra_force: [force_x, force_y, moment_k, moment_n]
initial: {z: 0.002 m}
simulation: {t_end: 60 s, dt: 0.005 s, output_step: 0.05 s}
