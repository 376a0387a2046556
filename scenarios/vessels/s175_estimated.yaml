# S175-like container ship (estimated): vessel file estimated from main particulars by `shipsym vessel estimate --method yoshimura` (shipsym 0.3.0).
# Every value is commented with its formula and source; 'assumed' marks a stated assumption that a test or a
# better estimate should replace. Body origin: midship, centreline, calm waterline (x fwd, y stbd, z down).
# C_b = 0.5720, L/B = 6.890, B/d = 2.674, C_b B/L = 0.0830, trim 0 m by the stern
name: S175-like container ship (estimated)
source: estimated from main particulars by shipsym 0.3.0 (vessel estimate, method yoshimura)
reference_density: 1025 kg/m^3
mass: 24758 t  # rho V
centre_of_gravity:
  x: -2.45 m  # above the LCB (the given trim is the equilibrium)
  y: 0 m
  z: 0 m  # d - KG (z down from the waterline)
radii_of_gyration:
  kxx: 10.16 m  # 0.40 B (usual fraction, 0.35 … 0.40 B)
  kyy: 43.75 m  # 0.25 Lpp (usual fraction)
  kzz: 43.75 m  # 0.25 Lpp (usual fraction)
added_mass:
  diagonal:
    heave: 4.09008e+07 kg  # rho pi/8 B^2 Lpp 0.9 (2-D strips, assumed)
    roll: 5.11132e+08 kg*m^2  # 0.2 I_xx (assumed)
    pitch: 4.26495e+10 kg*m^2  # 0.9 I_yy (assumed)
particulars:
  lpp: 175 m
  beam: 25.4 m
  draught: 9.5 m
  draught_fore: 9.5 m
  draught_aft: 9.5 m
  displacement_volume: 24154.1 m^3
  block_coefficient: 0.572
  lcb_percent: -1.4
  waterline_length: 178.5 m  # 1.02 Lpp (assumed)
  wetted_surface: 5226.98 m^2  # L (2d + B) sqrt(C_M)(0.453 + 0.4425 C_b - 0.2862 C_M - 0.003467 B/d + 0.3696 C_wp) [Holtrop & Mennen (1982)]
models:
  linear_hydrostatics:
    waterplane_area: 3176.69 m^2  # C_wp L B, C_wp = (1 + 2 C_b) / 3 = 0.7147 [Schneekluth & Bertram (1998)]
    gm_transverse: 1.32939 m  # KB + BM_T - KG: KB = d (5/6 - C_b / (3 C_wp)) [Normand, in Schneekluth & Bertram (1998)], BM_T = (0.096 + 0.89 C_wp^2) L B^3 / (12 V) [Schneekluth & Bertram (1998)]
    gm_longitudinal: 210.329 m  # KB + BM_L - KG, BM_L = 0.0745 C_wp^2 B L^3 / V [assumed (pitch stiffness; checked on the KVLCC2 only)]
    centre_of_flotation_x: -2.45 m  # at the LCB (assumed)
  linear_damping:
    critical_fraction:  # fractions of critical damping, assumed (until radiation and roll damping replace them)
      heave: 0.2
      roll: 0.05
      pitch: 0.2
  mmg_hull:  # hull derivatives: linear by Yoshimura & Masumoto (2011/2012), nonlinear by Yoshimura & Masumoto (2011/2012), surge by Yoshimura & Masumoto (2011/2012); added masses m_y, J_z by Clarke et al. (1983)
    m_x: 0.00830217  # 0.05 m', m' = 2 C_b B/L [Motora (1959) charts, 5 % taken]
    m_y: 0.193952  # pi (d/L) (1 + 0.16 C_b B/d - 5.1 (B/L)^2) [Clarke, Gedling & Hine (1983); L/B 4 … 9, B/d 2 … 4]
    J_z: 0.0104774  # pi (d/L) (1/12 + 0.017 C_b B/d - 0.33 B/L) [Clarke, Gedling & Hine (1983); L/B 4 … 9, B/d 2 … 4]
    R_0: 0.00843073  # Holtrop & Mennen (1982) R_T at the service speed 10.29 m/s (Fn 0.248; L_wl = 1.02 Lpp, no bulb, S_app = 2 A_R, assumed) / (1/2 rho L d U^2)
    X_vv: -0.084525  # 1.15 C_b B/L - 0.18 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    X_vr: -0.11538  # -(m'_y - 1.91 C_b B/L + 0.08) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    X_rr: 0.00365848  # -0.085 C_b B/L + 0.008 - x'_G m'_y [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    X_vvvv: 0.545415  # -6.68 C_b B/L + 1.1 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_v: -0.286774  # -(pi/2 k + 1.4 C_b B/L), k = 2d/L [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_r: 0.049813  # m'_x + 0.5 C_b B/L [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_vvv: -1.75461  # -(0.185 L/B + 0.48) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_vvr: -0.75  # -0.75 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_vrr: -0.876693  # -(0.26 (1 - C_b) L/B + 0.11) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    Y_rrr: -0.051  # -0.051 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_v: -0.108571  # -k [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_r: -0.0468408  # -0.54 k + k^2 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_vvv: -0.26532  # 0.69 C_b - 0.66 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_vvr: -0.631316  # 1.55 C_b B/L - 0.76 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_vrr: -0.123161  # -0.075 (1 - C_b) L/B + 0.098 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    N_rrr: -0.0352446  # 0.25 C_b B/L - 0.056 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    force_depth: 4.75 m  # lateral force at half draught (assumed)
  propeller:
    diameter: 6.5 m  # given
    thrust_deduction: 0.1416  # 0.6 w_P0 [Carlton (2012) via MAN, Basic principles of ship propulsion: single screw]
    wake_fraction: 0.236  # 0.5 C_b - 0.05 (Taylor) [Carlton (2012) via MAN, Basic principles of ship propulsion: single screw]
    x_position: -0.462857  # x'_P = -1/2 + D_P / Lpp: one diameter forward of the aft perpendicular (assumed)
    wake_C1: 2  # drift correction of the wake, assumed as the KVLCC2's (Yasukawa & Yoshimura 2015): no regression in the sources used
    wake_C2_positive: 1.6  # as wake_C1
    wake_C2_negative: 1.1  # as wake_C1
    kt_model: wageningen  # open water by the Wageningen B-series
    blades: 5  # given
    pitch_ratio: 1  # given
    area_ratio: 0.7  # given
  rudder:
    area: 33 m^2  # given
    span: 7.6 m  # given
    t_R: 0.39  # 0.39 (1 - t_R = 0.61, even keel) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    a_H: 0.298878  # 3.6 C_b B/L (merchant ships) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    x_H: -0.4  # -0.4 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    x_R: -0.5  # at the aft perpendicular (the MMG standard's convention)
    gamma_R_negative: 0.311025  # 2.06 C_b B/L + 0.14 (one value for both signs of beta_R) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    gamma_R_positive: 0.311025  # 2.06 C_b B/L + 0.14 (one value for both signs of beta_R) [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    l_R: -0.9  # -0.9 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    epsilon: 0.86952  # 2.26 - 1.82 (1 - w_P0), w_P0 = 0.2360 [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    kappa: 0.632533  # 0.55 / epsilon [Yoshimura & Masumoto (2011/2012); C_b 0.51 … 0.65, L/B 2.6 … 7.1, B/d 2.17 … 4]
    f_alpha: 2.68214  # 6.13 Lambda / (Lambda + 2.25), Lambda = 1.750 [Fujii & Tsuda (1961)]
    force_depth: 5.7 m  # mid-span of a rudder reaching the keel (assumed)
    rate_limit: 2.34 deg/s  # SOLAS II-1/29: 35 deg to 30 deg the other side in 28 s
    max_angle: 35 deg  # the usual hard-over angle
