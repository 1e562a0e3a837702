# Chen et al. 2021, "3-PRS dynamics with joint friction" (Chen 2021), Table 1.
# Format: docs/robot-format.md. Friction parameters are not part of this file yet.
mechanism: prs3
rotation_chart: xyz          # R = R(x,α)R(y,β)R(z,γ), Chen 2021 eq. (3)
slider_branch: above         # Hᵢ = √(Lᵢ² − N_ix² − N_iy²) + N_iz, Chen 2021 eq. (9)
base_radius: 0.250           # R, m (eq. (6) prints 3R/2 for M₁: a typo, docs/paper-readings.md §2)
platform_radius: 0.150       # r, m
rod_length: 0.250            # L, m
column_azimuths_deg: [0, 120, 240]   # eq. (2): N₁ on +X, N₂ at 120°, N₃ at 240°
gravity: [0, 0, -9.81]
platform:
  mass: 1.164
  # I_D as printed, diag(0.029, 0.0145, 0.0145). A flat disc would carry the largest
  # moment (0.029) about its normal z; the paper puts it on x. Kept as printed.
  inertia: [0.029, 0.0145, 0.0145, 0, 0, 0]
rod:
  mass: 0.459
  com_from_slider: 0.125     # L/2, Chen 2021 eq. (17)
  # I_L printed diag(0.0044, 0.0043, 0.00012); the small moment is the axial one,
  # so in the rod frame (x along the rod first): [0.00012, 0.0044, 0.0043].
  inertia: [0.00012, 0.0044, 0.0043, 0, 0, 0]
slider:
  mass: 14.513
payload:
  mass: 0.0                  # default; the paper's runs carry 30–60 kg at the platform centre
actuator:
  # Not given in the paper: ASSUMED lead 0.005 m, efficiency 0.9, no rotor inertia,
  # rated torque 1 N·m (per-mille unit only), 17-bit encoder.
  screw_lead: 0.005
  efficiency: 0.9
  rotor_inertia: 0.0
  rated_torque: 1.0
  encoder_counts_per_rev: 131072
limits:
  # The paper's trajectory (eq. (1): α = 0.3 sin 0.4πt, β = 0.3 cos 0.4πt, z = 0) needs
  # Hᵢ ∈ [0.180, 0.269] m and rods up to 26.1° from vertical. ASSUMED, with margin:
  slider_min: 0.05
  slider_max: 0.45
  rod_angle_max_deg: 45
  # force_max not given: unlimited (default)
friction:
  # Chen 2021 Table 1: Coulomb μ 0.05, viscous f_v 0.01, static μ_s 0.1 between rigid bodies;
  # joint radii r_N 12.5 mm (spherical), r_Q 10 mm (revolute), eq. (51)–(52). The paper's
  # law mixes vary (Fig. 15–16); we ship Coulomb–viscous–static (eq. (35)) in all three joints.
  # Not given: the Stribeck velocity (ASSUMED 0.01 m/s) and the smoothing velocity of the
  # tanh form (ASSUMED 1e-4 m/s).
  prismatic: {law: coulomb_viscous_static, mu: 0.05, viscous: 0.01, mu_static: 0.1, stribeck_velocity: 0.01}
  revolute:  {law: coulomb_viscous_static, mu: 0.05, viscous: 0.01, mu_static: 0.1, stribeck_velocity: 0.01, radius: 0.010}
  spherical: {law: coulomb_viscous_static, mu: 0.05, viscous: 0.01, mu_static: 0.1, stribeck_velocity: 0.01, radius: 0.0125}
