name: ocp_heading_wind
description: >
  Heading keeping with an optimal rudder over 300 s, on the forced-heading case without waves (KVLCC2,
  three sails, 10 m/s wind towards the East, 99 rpm): compared with the two forcing configurations.
ship: forced_heading_free.yaml
ocp:
  horizon: 300 s
  interval: 1 s
  substeps: 2                        # RK4 steps per interval (0.5 s: periods of heave, roll, pitch are 13-21 s)
  heading: 0 deg
  weights: {heading: 1.0, rudder_rate: 0.1}
compare: [forced_heading_yaw_moment.yaml, forced_heading_perfect_rudder.yaml]
