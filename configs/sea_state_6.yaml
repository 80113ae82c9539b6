# Sea state 6 (WMO code 6, very rough: Hs 6 m, the top of its band; Tp 12 s): the paper's
# quadrotor and law over a deck that heaves, rolls and pitches in a JONSWAP sea, met at 5 m/s
# 30 degrees off the bow (docs/modelling.md W1-W4). The vehicle has a thrust-to-weight ratio
# of 2 (U1 up to 19.6 m/s^2 against the paper's 10) and holds 3 m above the deck; everything
# else is configs/paper.yaml. The air side gets the deck as a motion sensor measures it (50 Hz,
# 50 ms late, noisy). It catches the ship, holds 3 m over its landing point, descends at 20 s to
# 1 m and waits there for a deck the forecast says will be within the touchdown limits, then
# touches down on its gear (docs/modelling.md L1-L8). The deck's pitch is outside the 1.5 deg
# limit most of the time at this sea state: the wait for a window is long and may not end.
simulation:
  horizon_s: 300.0         # time for a few landing windows at sea state 6 (few are calm enough)
  plant_dt_s: 0.001        # RK4 step of both vehicles
  control_dt_s: 0.001      # observer and controller period, a multiple of plant_dt_s
  noise_dt_s: 0.001        # zeta is drawn once per plant step and held (docs/modelling.md M8)
  seed: 1

timing:
  mode: lockstep           # lockstep | realtime (`shipland launch --mode` overrides)
  startup_timeout_s: 10.0  # give up on an input never heard from, or a stalled loop

quadrotor:
  gear: {}                                       # landing gear: it touches the deck (defaults)
  rotor_lag:                                     # the rotors' first-order lag (docs/modelling.md M13)
    thrust_time_constant_s: 0.03
    torque_time_constant_s: [0.03, 0.03, 0.05]
  mass_kg: 2.0                                   # m1
  inertia_kgm2: [1.2416, 1.2416, 2.4832]         # Ix, Iy, Iz
  translational_friction_Ns_per_m: [0.01, 0.01, 0.01]    # K_t1..K_t3
  rotational_friction_Nms_per_rad: [0.001, 0.001, 0.001] # K_r1..K_r3
  gravity_mps2: 9.8                              # g_s
  initial:
    altitude_m: 3.0                              # z1(0): 3 m above the deck's heave at t = 0
    attitude_deg: [-9.7, 9.7, 0.0]               # eta1(0) = [phi, theta, psi]
    body_velocity_mps: [0.1, 0.1, 0.1]           # V1(0)
    body_rate_degps: [5.73, 5.73, 5.73]          # Omega1(0)

vessel:
  inertia: {m11_kg: 200.0, m22_kg: 250.0, m33_kg: 90.0, m44_kgm2: 80.0}
  # Sway and yaw damping raised from the paper's 100 and 50: under way at 5 m/s the paper's hull
  # is directionally unstable (it needs d22 d44 > m11 (m22 - m11) u2^2 = 2.5e5; with 100 and 50
  # it spins at about 1 rad/s and loses its speed), docs/modelling.md W6.
  damping: {d11: 70.0, d22: 1000.0, d33: 60.0, d44: 500.0}
  inputs: {tau_x_N: 350.0, tau_y_N: 10.0, tau_z_Nm: 5.0}  # surge settles at tau_x / d11 = 5 m/s
  initial:
    heave_m: 0.0                                 # z2(0)
    heading_rad: 2.0                             # psi2(0)
    body_velocity_mps: [5.0, 0.0, 0.0]           # V2(0) = [u2, v2, w2]: under way at 5 m/s
    yaw_rate_radps: 0.0                          # r2(0)
  waves:                                         # the deck in a sea (docs/scenario.md)
    hs_m: 6.0                                    # significant wave height
    tp_s: 12.0                                   # peak period
    peak_enhancement: 3.3                        # JONSWAP gamma
    heading_deg: 150                             # waves from 30 deg off the starboard bow
    ship_speed_mps: 5.0                          # for the encounter frequency
    components: 200
  sensor:                                        # the deck as a motion reference unit gives it
    rate_hz: 50                                  # (a typical unit's figures: docs/scenario.md)
    latency_s: 0.05                              # measurement to the air side
    heave_noise_m: 0.05                          # RMS, or 5 % of the heave RMS where larger
    heave_noise_fraction: 0.05
    attitude_noise_deg: 0.05                     # roll and pitch RMS

disturbance:
  vessel:                                        # d_tf, d_tm
    alpha: [2.44, 13.0, 0.5]
    beta: [1.51, 1.75, 1.59]
    heave_amplitude_N: 1.5                       # d_t3 = -1.5 sin(0.05 t)
    heave_frequency_radps: 0.05
  quadrotor:                                     # d_f, d_m
    force_bias_N: [0.06, 0.07, 0.04]
    force_sin_N: [-0.04, 0.05, -0.03]
    force_cos_N: [0.05, -0.04, 0.03]
    omega0_radps: 0.02
    torque_linear_Nms_per_rad: [0.1, 0.1, 0.1]      # d1, d3, d5
    torque_quadratic_Nms2_per_rad2: [0.15, 0.15, 0.15]  # d2, d4, d6
    noise_variance: 0.01                         # of each component of zeta1, zeta2

controller:
  k1: [0.01, 0.1, 1.0, 2.0]
  k2: [1.0, 3.5, 6.5, 6.5]
  e1d: [3.0, 0.0, 0.0, 0.0]                      # [z_ed m, phi_ed, theta_ed, psi_ed rad]: hold 3 m above
  saturation:                                    # (10), lower = -U^-, upper = U^+
    lower: [0.0, -2.0, -2.0, -6.0]
    upper: [19.6, 6.0, 6.0, 6.0]                 # thrust-to-weight 2

observer:
  L: [0.3, 0.3, 0.3, 0.3]                        # diagonal; Theorem 1 asks >= 0.5 (docs/modelling.md M6)

landing:                                         # from the hold over the deck to touchdown
  hold_height_m: 3.0
  descent_start_s: 20.0                          # the horizontal loop has caught the ship by then
  horizontal: {}                                 # held over the landing point (defaults)
  window:                                        # the final descent waits for a calm deck
    predictor: {first_fit_s: 30}                 # as at sea state 5; 40 seeds: 30 land (75 %),
                                                 # the rest find no window within the 300 s
