name: s175_estimated_turning_35_stbd
description: >
  An S175-like container ship (vessels/s175_particulars.yaml: the S-175's Lpp, B, d and C_b, the rest assumed)
  with its MMG model estimated by Yoshimura & Masumoto's regressions for fine hulls (vessels/s175_estimated.yaml,
  `shipsym vessel estimate --method yoshimura`), 35 deg starboard turning circle from 20 kn; propeller at the
  estimated model's self-propulsion speed (`shipsym vessel check`).
vessel: {file: vessels/s175_estimated.yaml}
forces:
  - model: gravity
  - model: linear_hydrostatics
  - model: linear_damping
  - model: mmg_hull
    resistance: mmg
  - model: propeller
    speed: 99.475 rpm              # self-propulsion at 20 kn (shipsym trim)
  - model: rudder
    servo_time_constant: 0 s     # ideal: the angle ramps at exactly the rate limit
    command: {type: step, angle: 35 deg, time: 10 s}
initial: {u: 20 kn}
simulation: {t_end: 1000 s, dt: 0.1 s, output_step: 0.5 s, solver: dopri5}
