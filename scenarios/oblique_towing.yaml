name: oblique_towing
description: >
  Paper §3.2: oblique towing of the 1/110 KVLCC2 model (Lpp 2.909 m) at U = 0.763 m/s (15 kn full scale),
  x = U t, y = 0, phi = 0, psi = 15 deg forced (Eq. 37), heave and pitch free (Eq. 38), propeller at 0 rpm,
  no wind or waves. T_tau_mu along X, Y, K and N (Eq. 39 as corrected in ERRATA item 5).
  Heave and pitch: radiation from the Capytaine database (Froude-scaled to 1/110): A(inf) and the
  state-space memory damp the heave and pitch oscillations (the paper's Fig. 3).
vessel: {file: vessels/kvlcc2.yaml, scale: 110}
environment: {water_density: 1000 kg/m^3}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - model: linear_damping
    critical_fraction: {roll: 0.05}      # roll is forced; heave and pitch are damped by radiation
  - model: radiation
    database: hydrodb/kvlcc2.nc
    dofs: [heave, pitch]
    mean_velocity: {u: 0.737 m/s, v: -0.197 m/s}   # U (cos 15 deg, -sin 15 deg): forward speed and drift, body axes
  - model: mmg_hull
    resistance: none                 # Holtrop-Mennen below, as in the paper
  - model: holtrop_mennen
  - model: propeller
    speed: 0 rpm
  - model: rudder
    command: {type: constant, angle: 0 deg}
  - model: wind
    speed: 0 m/s
    direction: 0 deg
  - model: sails
forcing:
  derivation: closed_form
  dofs:
    x: {motion: ramp, initial: 0 m, rate: 0.763 m/s}
    y: {motion: constant, value: 0 m}
    phi: {motion: constant, value: 0 deg}
    psi: {motion: constant, value: 15 deg}
  extra_force: [force_x, force_y, moment_k, moment_n]
initial: {z: 0.002 m}                # a small sinkage offset starts the heave/pitch transient
simulation: {t_end: 60 s, dt: 0.005 s, output_step: 0.05 s}
