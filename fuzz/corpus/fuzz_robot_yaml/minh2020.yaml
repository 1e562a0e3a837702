# Minh & Quyen 2020, DAE-based tracking control of a linear delta (Minh 2020), §5.
# Format: docs/robot-format.md. The paper's slider coordinate dᵢ is a depth: dᵢ = −hᵢ.
mechanism: linear_delta3
base_radius: 0.16            # R, m
platform_radius: 0.029       # r, m
rod_length: 0.242            # l, m (parallelogram length)
column_azimuths_deg: [0, 120, 240]   # α₁ = 0, α₂ = 2π/3, α₃ = 4π/3
gravity: [0, 0, -9.81]
platform:
  mass: 0.2                  # m_p
slider:
  mass: 0.12                 # m₁
rod:
  mass: 0.3                  # m₂ = 2 × 0.15: one parallelogram leg (two bars)
  # I_1c = diag(0, m l²/12, m l²/12) with m = m₂ = 0.3 kg (the paper writes m):
  # 0.3·0.242²/12 = 0.0014641. Leg frame: x along the bar.
  inertia: [0.0, 0.0014641, 0.0014641, 0, 0, 0]
payload:
  mass: 0.0
actuator:
  # Not given (the paper commands slider forces): ASSUMED lead 0.005 m, ideal screw,
  # rated torque 1 N·m (per-mille unit only), 17-bit encoder.
  screw_lead: 0.005
  efficiency: 1.0
  rotor_inertia: 0.0
  rated_torque: 1.0
  encoder_counts_per_rev: 131072
limits:
  # Not given: ASSUMED ±0.25 m stroke. The §5 circle (radius 0.05 m) needs
  # hᵢ − z ∈ [0.161, 0.228] m, so it fits at any platform height z ∈ [−0.41, 0.02] m
  # (the printed z_p = −0.5 m is out of reach with l = 0.242). Legs lean ≤ 48.4°.
  slider_min: -0.25
  slider_max: 0.25
  rod_angle_max_deg: 60
