name: kvlcc2_radiation_calm
description: >
  KVLCC2, full scale, calm water, 15.5 kn approach: MMG hull (R'_0 resistance), propeller and rudder, with
  radiation from the committed Capytaine database on sway, heave, roll, pitch and yaw (A(inf) and the
  state-space fit of the memory; no forward-speed terms), which replaces the MMG model's sway and yaw added
  masses (mmg_hull m_y = J_z = 0; the added-mass Coriolis term +m_y v_m r in X goes with them). The ship of
  the 6-DOF captive tests (kvlcc2_captive_radiation.yaml).
vessel: {file: vessels/kvlcc2.yaml}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - model: radiation
    database: hydrodb/kvlcc2.nc
    dofs: [sway, heave, roll, pitch, yaw]
  - model: linear_damping
    diagonal: {roll: 2.0e9 N*m*s}      # viscous roll damping (radiation roll damping is small)
  - model: mmg_hull
    resistance: mmg
    m_y: 0                             # from the radiation database instead
    J_z: 0
  - model: propeller
    speed: 105.02 rpm                  # self-propulsion at 15.5 kn (as kvlcc2_turning_35_stbd.yaml)
  - model: rudder
    servo_time_constant: 0 s
    command: {type: constant, angle: 0 deg}
initial: {u: 15.5 kn}
simulation: {t_end: 600 s, dt: 0.1 s, output_step: 1 s}
