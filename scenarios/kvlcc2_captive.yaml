name: kvlcc2_captive
description: >
  Virtual captive tests of the KVLCC2 model at 1/45.7 (L = 7 m) as in the MMG standard method
  (Yasukawa & Yoshimura 2015): carriage at U = 1.179 m/s, propeller at 10.4 rps, basin water; heave and pitch
  free, roll held (a real carriage). Static drift -20 to 20 deg (both sides: gamma_R takes one value for each
  side of beta_R), static rudder -35 to 35 deg, drift with rudder, circular motion (rotating arm)
  r' 0.1-0.6 with drift 0-20 deg, and PMM pure sway, pure yaw and pure surge for the added masses: 100 tests.
ship: {file: yy2015/kvlcc2_turning_35_stbd.yaml}
carriage:
  speed: 1.179 m/s
  propeller_speed: 10.4 rps
  free: [heave, pitch]
tests:
  - type: static_drift
    drift_angle: {from: -20 deg, to: 20 deg, step: 2 deg}
  - type: static_rudder
    rudder_angle: {from: -35 deg, to: 35 deg, step: 5 deg}
  - type: drift_rudder
    drift_angle: [-8 deg, -4 deg, 4 deg, 8 deg]
    rudder_angle: [-20 deg, -10 deg, 10 deg, 20 deg]
  - type: circular_motion
    yaw_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    drift_angle: {from: 0 deg, to: 20 deg, step: 4 deg}
  - type: pure_sway
    amplitude: 0.02                  # y0 / L
    frequency: [0.5, 1.0, 1.5, 2.0, 3.0]
  - type: pure_yaw
    amplitude: 4 deg                 # heading amplitude
    frequency: [0.5, 1.0, 1.5, 2.0, 3.0]
  - type: pure_surge
    amplitude: 0.02                  # x0 / L
    frequency: [0.5, 1.0]
