# KVLCC2 tanker, full scale. Body origin O_b: midship, centreline, calm waterline (x fwd, y stbd, z down).
# Sources (transcribed from the project's shared data notes, kvlcc2.md):
#   main particulars, x_G, MMG coefficients: Yasukawa & Yoshimura (2015), "Introduction of MMG standard
#   method for ship maneuvering predictions", J. Mar. Sci. Technol. 20:37-52 (KVLCC2 tables); SIMMAN 2008.
#   GM_T 5.71 m, k_xx = 0.40 B: SIMMAN 2008. k_yy = k_zz = 0.25 Lpp: MMG paper.
#   A_wp, GM_L, LCF: computed from a parametric KVLCC2-like hull (Cb 0.81).
#   Propeller geometry for the B-series: Babarit & Charlou (2023), Table 1.
# Assumptions (not in those sources), stated so they can be replaced:
#   KG = 18.6 m (so z_G = 2.2 m below the waterline); heave/roll/pitch added masses from 2-D strip estimates
#   (A33 = rho pi/8 B^2 Lpp * 0.9, A44 = 0.2 I_xx, A55 = 0.9 I_yy) until the BEM database replaces them.
name: KVLCC2
source: Yasukawa & Yoshimura (2015); SIMMAN 2008; Babarit & Charlou (2023) Table 1
reference_density: 1025 kg/m^3
mass: 320415 t                       # rho * 312 600 m^3
centre_of_gravity: {x: 11.2 m, y: 0 m, z: 2.2 m}
radii_of_gyration: {kxx: 23.2 m, kyy: 80 m, kzz: 80 m}
added_mass:
  diagonal: {heave: 3.9e8 kg, roll: 3.45e10 kg*m^2, pitch: 1.85e12 kg*m^2}
particulars:
  lpp: 320 m
  beam: 58 m
  draught: 20.8 m
  displacement_volume: 312600 m^3
  block_coefficient: 0.81
  lcb_percent: 3.48                  # LCB forward of midship, % of Lpp
models:
  linear_hydrostatics:
    waterplane_area: 16160 m^2
    gm_transverse: 5.71 m
    gm_longitudinal: 345 m
    centre_of_flotation_x: 8.2 m
  linear_damping:
    # heave, roll and pitch: a fraction of critical damping (until radiation replaces it)
    critical_fraction: {heave: 0.2, roll: 0.05, pitch: 0.2}
  mmg_hull:
    # non-dimensional: forces by 1/2 rho L d U^2, moments by 1/2 rho L^2 d U^2, masses by 1/2 rho L^2 d,
    # inertia by 1/2 rho L^4 d; v' = v_m / U at midship, r' = r L / U
    m_x: 0.022
    m_y: 0.223
    J_z: 0.011
    R_0: 0.022
    X_vv: -0.040
    X_vr: 0.002
    X_rr: 0.011
    X_vvvv: 0.771
    Y_v: -0.315
    Y_r: 0.083
    Y_vvv: -1.607
    Y_vvr: 0.379
    Y_vrr: -0.391
    Y_rrr: 0.008
    N_v: -0.137
    N_r: -0.049
    N_vvv: -0.030
    N_vvr: -0.294
    N_vrr: 0.055
    N_rrr: -0.013
    force_depth: 10.4 m             # lateral force at half draught (assumed): heel in turns for 6-DOF runs
    # captive tests at Fn 0.142 (Yasukawa & Yoshimura 2015); the speed-independent coefficients of the MMG's
    # low-speed regime assumed to hold up to Fn 0.25 (wave-making small for this full hull)
    froude_range: [0.0, 0.25]
  propeller:
    diameter: 9.86 m
    thrust_deduction: 0.220
    wake_fraction: 0.40
    x_position: -0.48               # x'_P = x_P / Lpp
    wake_C1: 2.0
    wake_C2_positive: 1.6
    wake_C2_negative: 1.1
    kt_quadratic: [0.2931, -0.2753, -0.1385]
    blades: 4
    pitch_ratio: 0.721
    area_ratio: 0.431
  rudder:
    area: 112.5 m^2
    span: 15.80 m
    t_R: 0.387
    a_H: 0.312
    x_H: -0.464                     # x'_H
    x_R: -0.500                     # x'_R (dimensionalised with Lpp)
    gamma_R_negative: 0.395
    gamma_R_positive: 0.640
    l_R: -0.710
    epsilon: 1.09
    kappa: 0.50
    f_alpha: 2.747
    force_depth: 12.9 m             # mid-span of the rudder (d - H_R/2; assumed)
    rate_limit: 2.34 deg/s
    max_angle: 35 deg
  holtrop_mennen:
    # Holtrop & Mennen (1982) inputs. L_wl, S: SIMMAN 2008; C_M, bulb and appendage values assumed.
    waterline_length: 325.5 m
    beam: 58 m
    draught: 20.8 m
    displacement_volume: 312600 m^3
    lcb_percent: 3.48
    midship_coefficient: 0.998
    waterplane_coefficient: 0.856      # A_wp / (L_wl B)
    wetted_surface: 27194 m^2
    appendage_area: 273.3 m^2          # rudder
    appendage_form_factor: 1.5
    stern_coefficient: 0
  sails:
    # three soft sails of 1000 m^2 (paper Table 1: A_s/Lpp^2 = 0.00977, L_s/Lpp = -0.3125, 0, 0.3125);
    # the centre of effort height is not given: assumed 40 m above the waterline (z = -40 m)
    # induced drag (ORC VPP, C_E = K_PP + A / (pi h_eff^2)): the sails' effective height is not given either:
    # 50 m assumed (about the span of a 1000 m^2 soft sail with the deck's reflection); K_PP = 0
    effective_height: 50 m
    sails:
      - {area: 1000 m^2, x: -100 m, y: 0 m, z: -40 m}
      - {area: 1000 m^2, x: 0 m, y: 0 m, z: -40 m}
      - {area: 1000 m^2, x: 100 m, y: 0 m, z: -40 m}
