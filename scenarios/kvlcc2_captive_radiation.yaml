name: kvlcc2_captive_radiation
description: >
  Virtual captive tests of the full-scale KVLCC2 with radiation memory (kvlcc2_radiation_calm.yaml): carriage at
  15.5 kn, propeller at 105.02 rpm, heave and pitch free, roll held. Static drift, static rudder, circular
  motion and PMM at w' from 1 to 16, where the BEM added masses change with frequency.
ship: {file: kvlcc2_radiation_calm.yaml}
carriage:
  speed: 15.5 kn
  free: [heave, pitch]
tests:
  - type: static_drift
    drift_angle: {from: -20 deg, to: 20 deg, step: 4 deg}
  - type: static_rudder
    rudder_angle: {from: -35 deg, to: 35 deg, step: 10 deg}
  - type: circular_motion
    yaw_rate: [0.2, 0.4, 0.6]
    drift_angle: [0 deg, 8 deg, 16 deg]
  - type: pure_sway
    amplitude: 0.005                 # y0 / L
    frequency: [1, 2, 4, 8, 12, 16]
  - type: pure_yaw
    amplitude: 2 deg
    frequency: [1, 2, 4, 8, 12, 16]
  - type: pure_surge
    amplitude: 0.005
    frequency: [1, 4]
