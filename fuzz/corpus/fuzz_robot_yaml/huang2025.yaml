# Huang et al. 2025, "Dynamic decoupling and control of 3-PRS" (Huang 2025), Table 1.
# Format: docs/robot-format.md. Frames: base origin at the centre of the column circle, Z up.
mechanism: prs3
rotation_chart: zyx          # R = Rz(γ)Ry(β)Rx(α), Huang 2025 eq. (3)
slider_branch: above         # hᵢ = B_iz + √(l² − ρᵢ²), Huang 2025 eq. (9)
base_radius: 0.310           # R, m
platform_radius: 0.150       # r, m
rod_length: 0.300            # l, m
column_azimuths_deg: [0, 120, 240]
gravity: [0, 0, -9.81]
platform:
  mass: 4.150
  com: [0, 0, 0]
  inertia: [0.0324, 0.0324, 0.0645, 0, 0, 0]   # about the COM, platform frame
rod:
  mass: 0.578
  com_from_slider: 0.150     # l/2: uniform slender rod (the paper gives only I_l about the pivot)
  # The paper's I_l = 0.0173 is m l²/3 about the pivot; about the COM the transverse
  # moment is 0.0173 − m (l/2)² = 0.004295. Axial 1e-6 is assumed (≈ 0 for a slender
  # rod, as in the reference data test/data/*.json). Rod frame: x along the rod, y hinge.
  inertia: [1.0e-6, 0.004295, 0.004295, 0, 0, 0]
slider:
  mass: 0.646
payload:
  mass: 0.0
  com: [0, 0, 0]
actuator:
  screw_lead: 0.005          # m/rev — ASSUMED, not given in the paper
  efficiency: 0.9            # paper: 0.9–0.95 (eq. (56)); lower end taken
  rotor_inertia: 0.0         # ASSUMED, not given in the paper
  rated_torque: 0.29         # N·m, IDS57 servo (91 W, 3000 rpm)
  encoder_counts_per_rev: 131072   # 17-bit encoder
limits:
  # ASSUMED (the paper gives no stroke): the sliding-mode scenario (Huang 2025 eq. (52),
  # z = 0.05 t², α = atan(sin(πt/18)), β = atan(cos(πt/18)), 0–3 s) needs
  # h ∈ [0.09, 0.77] m and rod angles up to ≈ 49° from vertical.
  slider_min: -0.2           # m
  slider_max: 1.0            # m
  rod_angle_max_deg: 60
  force_max: 328             # N, rated: 2π η τ_rated / lead = 2π·0.9·0.29/0.005 (eq. (56))
