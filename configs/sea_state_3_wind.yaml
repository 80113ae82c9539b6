# Sea state 3 in wind: configs/sea_state_3.yaml (its sea, ship, sensor, estimator and rotor lag)
# with the air a ship's deck has at that sea (docs/modelling.md M14, M15): a wind over the deck of
# 8 m/s 20 degrees to port of the bow (Beaufort 4-5, the wind that raises such a sea, plus
# the ship's way), its Dryden turbulence, the ship's airwake behind a 6 m hangar 10 m forward of
# the landing point, and the quadrotor's drag. The loop over the deck observes the horizontal
# disturbance (L6a), is stiffer (1.5 rad/s) than the idealised scenario's and may tilt to 25
# degrees; the observer's bandwidth on z is 3 1/s, not 0.3 (the drag's gusts are at about 1 Hz).
# Not yet here: the quadrotor's own sensors (its state is exact).
simulation:
  horizon_s: 180.0         # time for a few landing windows at sea state 5
  plant_dt_s: 0.001        # RK4 step of both vehicles
  control_dt_s: 0.001      # observer and controller period, a multiple of plant_dt_s
  noise_dt_s: 0.001        # zeta is drawn once per plant step and held (docs/modelling.md M8)
  seed: 1

timing:
  mode: lockstep           # lockstep | realtime (`shipland launch --mode` overrides)
  startup_timeout_s: 10.0  # give up on an input never heard from, or a stalled loop

quadrotor:
  drag: {}                                       # 0.5 rho CdA |v| v per body axis (M14, defaults)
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
    hs_m: 1.25                                   # significant wave height
    tp_s: 7.5                                    # peak period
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
  wind: {speed_mps: 8, from_deg: 20, over_deck: true}   # wind over the deck (M14)
  airwake: {}                                    # behind the hangar (M15, defaults)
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
  L: [3.0, 0.3, 0.3, 0.3]                        # diagonal (M6); 3 1/s on z: the drag's ~1 Hz gusts (L6a)

landing:                                         # from the hold over the deck to touchdown
  hold_height_m: 3.0
  descent_start_s: 20.0                          # the horizontal loop has caught the ship by then
  horizontal: {position_gain_per_s2: 2.25, velocity_gain_per_s: 3.0, max_tilt_deg: 25}  # 1.5 rad/s (L6, L6a);
                                                 # 25 deg: 4.6 m/s^2 against 2-3 of drag at 15 m/s
  window:                                        # the final descent waits for a calm deck
    predictor: {first_fit_s: 30}                 # the first fit on 30 s of stream: 1000 of 1000
                                                 # seeds land at this sea state
