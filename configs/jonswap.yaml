# The paper's quadrotor landing against recorded ship motion: a CSV motion log of a JONSWAP
# sea (Hs 0.2 m, Tp 8 s, seed 7), made by tools/make_vessel_log.py. Everything else is the
# paper's scenario (configs/paper.yaml); the vessel's own model and disturbance numbers below
# are then unused by the ship side but still describe the vessel for the relative model.
simulation:
  horizon_s: 60.0          # not given in the paper
  plant_dt_s: 0.001        # RK4 step of both vehicles
  control_dt_s: 0.001      # observer and controller period, a multiple of plant_dt_s
  noise_dt_s: 0.001        # zeta is drawn once per plant step and held (docs/modelling.md M8)
  seed: 1

timing:
  mode: lockstep           # lockstep | realtime (`shipland launch --mode` overrides)
  startup_timeout_s: 10.0  # give up on an input never heard from, or a stalled loop

quadrotor:
  mass_kg: 2.0                                   # m1
  inertia_kgm2: [1.2416, 1.2416, 2.4832]         # Ix, Iy, Iz
  translational_friction_Ns_per_m: [0.01, 0.01, 0.01]    # K_t1..K_t3
  rotational_friction_Nms_per_rad: [0.001, 0.001, 0.001] # K_r1..K_r3
  gravity_mps2: 9.8                              # g_s
  initial:
    altitude_m: 0.5                              # z1(0)
    attitude_deg: [-9.7, 9.7, 0.0]               # eta1(0) = [phi, theta, psi]
    body_velocity_mps: [0.1, 0.1, 0.1]           # V1(0)
    body_rate_degps: [5.73, 5.73, 5.73]          # Omega1(0)

vessel:
  source:
    kind: replay
    file: vessel_jonswap_hs0.2_tp8.csv   # relative to this file
    interpolation: hermite
    end: stop                            # the log is 70 s long, the horizon 60 s
    noise: clean                         # made from the model: no sensor noise in it
  inertia: {m11_kg: 200.0, m22_kg: 250.0, m33_kg: 90.0, m44_kgm2: 80.0}
  damping: {d11: 70.0, d22: 100.0, d33: 60.0, d44: 50.0}
  inputs: {tau_x_N: 15.0, tau_y_N: 10.0, tau_z_Nm: 5.0}   # Gamma1 = [15, 10, 0], Gamma2 = [0, 0, 5]
  initial:
    heave_m: 0.0                                 # z2(0)
    heading_rad: 2.0                             # psi2(0)
    body_velocity_mps: [0.01, 0.0, 0.0]          # V2(0) = [u2, v2, w2]
    yaw_rate_radps: 0.0                          # r2(0)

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
  e1d: [0.0, 0.0, 0.0, 0.0]                      # [z_ed m, phi_ed, theta_ed, psi_ed rad]: touchdown
  saturation:                                    # (10), lower = -U^-, upper = U^+
    lower: [0.0, -2.0, -2.0, -6.0]
    upper: [10.0, 6.0, 6.0, 6.0]

observer:
  L: [0.3, 0.3, 0.3, 0.3]                        # diagonal; Theorem 1 asks >= 0.5 (docs/modelling.md M6)
