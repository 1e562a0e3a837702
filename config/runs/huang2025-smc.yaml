# Huang 2025 §4.1–4.2: feedback linearisation + sliding mode,
# s = ė + c e, ṡ = −ε sgn(s) − κ s, c = diag(10), ε = κ = diag(1);
# reference (52) read as z = 0.05 t², α = atan(sin(πt/18)), β = atan(cos(πt/18))
# (docs/paper-readings.md §1), start disturbed at z = 1 mm, α = β = 0 (53). Paper: z converges
# by ≈ 2 s, β by ≈ 1.5 s.
robot: huang2025
duration: 3.0
rate: 1000
initial_pose: {z: 0.001, alpha_deg: 0, beta_deg: 0}
trajectory: {type: huang2025_smc}
controller:
  type: sliding_mode
  c: 10
  epsilon: 1
  kappa: 1
  boundary_layer: 0          # the paper's sign function
plant:
  method: ode                # RK4, exact zero-order hold of the 1 kHz command; IDA (ida) restarts at every command jump and is ~20× slower here (docs/forward-dynamics.md §8)
  encoder_noise: 0.5         # counts (17-bit encoder)
limits:
  force_max: 1000            # N: the bound of every huang2025 control study, not the drive's rating; this run peaks at 106.7 N, under the rated 328 N, so no limit acts
