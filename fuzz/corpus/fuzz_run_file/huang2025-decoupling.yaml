# Huang 2025 §3.3, Fig. 6–9: feedback linearisation u = J⁻ᵀ(M v + C q̇ + G)
# driven by a constant virtual input v = (z̈, α̈, β̈). Fig. 9's input is the default;
# Fig. 6–8: `pkm run ... --virtual-input 1,0,0` (α̈, β̈ in rad/s²).
description: "Huang 2025 Fig. 9: v = [2, π/360, π/180]"
robot: huang2025
duration: 0.5                # s (the paper gives no duration; z = ½·2·t² = 0.25 m at 0.5 s)
rate: 1000
initial_pose: {z: 0.0, alpha_deg: 0, beta_deg: 0}
trajectory: {type: hold}     # unused: the reference is q₀ + ½ v t²
controller:
  type: decoupling
  virtual_input_deg: [2, 0.5, 1.0]   # z̈ m/s², α̈ = π/360 and β̈ = π/180 rad/s² written in deg/s²
plant:
  method: ode                # RK4, exact zero-order hold of the 1 kHz command; IDA (ida) restarts at every command jump and is ~20× slower here (docs/forward-dynamics.md §8)
  encoder_noise: 0
limits:
  force_max: 1000            # N: the decoupling study has no drive limit
