# KVLCC2 (estimated): vessel file estimated from main particulars by `shipsym vessel estimate --method yoshimura` (shipsym 0.3.0).
# Every value is commented with its formula and source; 'assumed' marks a stated assumption that a test or a
# better estimate should replace. Body origin: midship, centreline, calm waterline (x fwd, y stbd, z down).
# C_b = 0.8100, L/B = 5.517, B/d = 2.788, C_b B/L = 0.1468, trim 0 m by the stern
# WARNING: Yoshimura & Masumoto (2011/2012): C_b = 0.81 (0.51 … 0.65) outside the regression's database (used for Y_v, Y_r, N_v, N_r, Y_vvv, Y_vvr, Y_vrr, Y_rrr, N_vvv, N_vvr, N_vrr, N_rrr, X_vv, X_vr, X_rr, X_vvvv, t_R, a_H, x_H, gamma_R_negative, gamma_R_positive, l_R, epsilon, kappa)
name: KVLCC2 (estimated)
source: estimated from main particulars by shipsym 0.3.0 (vessel estimate, method yoshimura)
reference_density: 1025 kg/m^3
mass: 320516 t  # rho V
centre_of_gravity:
  x: 11.136 m  # above the LCB (the given trim is the equilibrium)
  y: 0 m
  z: 2.2 m  # d - KG (z down from the waterline)
radii_of_gyration:
  kxx: 23.2 m  # 0.40 B (usual fraction, 0.35 … 0.40 B)
  kyy: 80 m  # 0.25 Lpp (usual fraction)
  kzz: 80 m  # 0.25 Lpp (usual fraction)
added_mass:
  diagonal:
    heave: 3.89971e+08 kg  # rho pi/8 B^2 Lpp 0.9 (2-D strips, assumed)
    roll: 3.45029e+10 kg*m^2  # 0.2 I_xx (assumed)
    pitch: 1.84617e+12 kg*m^2  # 0.9 I_yy (assumed)
particulars:
  lpp: 320 m
  beam: 58 m
  draught: 20.8 m
  draught_fore: 20.8 m
  draught_aft: 20.8 m
  displacement_volume: 312699 m^3
  block_coefficient: 0.81
  lcb_percent: 3.48
  waterline_length: 326.4 m  # 1.02 Lpp (assumed)
  wetted_surface: 26694.5 m^2  # L (2d + B) sqrt(C_M)(0.453 + 0.4425 C_b - 0.2862 C_M - 0.003467 B/d + 0.3696 C_wp) [Holtrop & Mennen (1982)]
models:
  linear_hydrostatics:
    waterplane_area: 16209.1 m^2  # C_wp L B, C_wp = (1 + 2 C_b) / 3 = 0.8733 [Schneekluth & Bertram (1998)]
    gm_transverse: 5.19489 m  # KB + BM_T - KG: KB = d (5/6 - C_b / (3 C_wp)) [Normand, in Schneekluth & Bertram (1998)], BM_T = (0.096 + 0.89 C_wp^2) L B^3 / (12 V) [Schneekluth & Bertram (1998)]
    gm_longitudinal: 337.66 m  # KB + BM_L - KG, BM_L = 0.0745 C_wp^2 B L^3 / V [assumed (pitch stiffness; checked on the KVLCC2 only)]
    centre_of_flotation_x: 11.136 m  # at the LCB (assumed)
  linear_damping:
    critical_fraction:  # fractions of critical damping, assumed (until radiation and roll damping replace them)
      heave: 0.2
      roll: 0.05
      pitch: 0.2
  mmg_hull:  # hull derivatives: linear by Yoshimura & Masumoto (2011/2012), nonlinear by Yoshimura & Masumoto (2011/2012), surge by Yoshimura & Masumoto (2011/2012); added masses m_y, J_z by Clarke et al. (1983)
    m_x: 0.0146813  # 0.05 m', m' = 2 C_b B/L [Motora (1959) charts, 5 % taken]
    m_y: 0.243787  # pi (d/L) (1 + 0.16 C_b B/d - 5.1 (B/L)^2) [Clarke, Gedling & Hine (1983); L/B 4 … 9, B/d 2 … 4]
    J_z: 0.0126439  # pi (d/L) (1/12 + 0.017 C_b B/d - 0.33 B/L) [Clarke, Gedling & Hine (1983); L/B 4 … 9, B/d 2 … 4]
    R_0: 0.00869875  # Holtrop & Mennen (1982) R_T at the service speed 7.974 m/s (Fn 0.142; L_wl = 1.02 Lpp, no bulb, S_app = 2 A_R, assumed) / (1/2 rho L d U^2)
    X_vv: -0.0111656  # 1.15 C_b B/L - 0.18 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    X_vr: -0.0433748  # -(m'_y - 1.91 C_b B/L + 0.08) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    X_rr: -0.0129628  # -0.085 C_b B/L + 0.008 - x'_G m'_y [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    X_vvvv: 0.119293  # -6.68 C_b B/L + 1.1 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_v: -0.409741  # -(pi/2 k + 1.4 C_b B/L), k = 2d/L [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_r: 0.0880875  # m'_x + 0.5 C_b B/L [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_vvv: -1.50069  # -(0.185 L/B + 0.48) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_vvr: -0.75  # -0.75 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_vrr: -0.382552  # -(0.26 (1 - C_b) L/B + 0.11) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_rrr: -0.051  # -0.051 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_v: -0.13  # -k [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_r: -0.0533  # -0.54 k + k^2 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_vvv: -0.1011  # 0.69 C_b - 0.66 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_vvr: -0.532441  # 1.55 C_b B/L - 0.76 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_vrr: 0.0193793  # -0.075 (1 - C_b) L/B + 0.098 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_rrr: -0.0192969  # 0.25 C_b B/L - 0.056 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    force_depth: 10.4 m  # lateral force at half draught (assumed)
  propeller:
    diameter: 9.86 m  # given
    thrust_deduction: 0.213  # 0.6 w_P0 [Carlton (2012) via MAN, Basic principles of ship propulsion: single screw]
    wake_fraction: 0.355  # 0.5 C_b - 0.05 (Taylor) [Carlton (2012) via MAN, Basic principles of ship propulsion: single screw]
    x_position: -0.469187  # x'_P = -1/2 + D_P / Lpp: one diameter forward of the aft perpendicular (assumed)
    wake_C1: 2  # drift correction of the wake, assumed as the KVLCC2's (Yasukawa & Yoshimura 2015): no regression in the sources used
    wake_C2_positive: 1.6  # as wake_C1
    wake_C2_negative: 1.1  # as wake_C1
    kt_model: wageningen  # open water by the Wageningen B-series
    blades: 4  # given
    pitch_ratio: 0.721  # given
    area_ratio: 0.431  # given
  rudder:
    area: 112.5 m^2  # given
    span: 15.8 m  # given
    t_R: 0.39  # 0.39 (1 - t_R = 0.61, even keel) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    a_H: 0.528525  # 3.6 C_b B/L (merchant ships) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    x_H: -0.4  # -0.4 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    x_R: -0.5  # at the aft perpendicular (the MMG standard's convention)
    gamma_R_negative: 0.442434  # 2.06 C_b B/L + 0.14 (one value for both signs of beta_R) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    gamma_R_positive: 0.442434  # 2.06 C_b B/L + 0.14 (one value for both signs of beta_R) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    l_R: -0.9  # -0.9 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    epsilon: 1.0861  # 2.26 - 1.82 (1 - w_P0), w_P0 = 0.3550 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    kappa: 0.506399  # 0.55 / epsilon [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    f_alpha: 3.04375  # 6.13 Lambda / (Lambda + 2.25), Lambda = 2.219 [Fujii & Tsuda (1961)]
    force_depth: 12.9 m  # mid-span of a rudder reaching the keel (assumed)
    rate_limit: 2.34 deg/s  # SOLAS II-1/29: 35 deg to 30 deg the other side in 28 s
    max_angle: 35 deg  # the usual hard-over angle
