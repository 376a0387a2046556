name: kvlcc2_sails_polar
description: >
  Sailing polar of the §3.3 ship (full-scale KVLCC2 with three soft sails, Holtrop-Mennen resistance):
  the straight-course steady state with the yaw moment balanced by the rudder, heel, leeway, sinkage and trim
  free, for true wind speeds 5-20 m/s and angles 0-180 deg from starboard; at 99 rpm (the paper's propeller
  speed: the ship speed follows) and at the service speed 15.5 kn (the propeller speed follows). Power from the
  Wageningen B-series K_Q of the vessel file's propeller (Z 4, P/D 0.721, A_E/A_0 0.431).
ship:
  file: forced_heading_free.yaml
  add: {forces.propeller.kt_model: wageningen}   # thrust and torque from the B-series polynomials
polar:
  tws: {from: 5 m/s, to: 20 m/s, step: 1 m/s}
  twa: {from: 0 deg, to: 180 deg, step: 10 deg}
  rpm: [99 rpm]
  speed: [15.5 kn]                               # the KVLCC2's service speed
  furl: true                                     # sails furled where they would cost power
