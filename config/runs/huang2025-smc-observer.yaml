# Huang 2025 §4.1–4.2 with the model observer: feedback linearisation + sliding mode
# with the paper's gains (c = 10, ε = κ = 1) on reference (52), started on it
# (z = 0, α = 0, β = 45°, at rest). The state comes from the model-based observer
# (docs/control.md, "State estimation"), its estimate of the acceleration the model
# misses is compensated (disturbance_compensation), and the sign function is replaced by a
# boundary layer φ = 10 ε T = 0.01: at 1 kHz the sign function's surface mean drifts
# in ±εT/2 (docs/control.md). Compare with huang2025-smc.yaml (the paper's law,
# α–β filter) and docs/results/control-robustness.md.
robot: huang2025
duration: 3.0
rate: 1000
initial_pose: {z: 0.0, alpha_deg: 0, beta_deg: 45}
trajectory: {type: huang2025_smc}
controller:
  type: sliding_mode
  c: 10
  epsilon: 1
  kappa: 1
  boundary_layer: 0.01       # φ = 10 ε T
  disturbance_compensation: true
estimator:
  type: model_observer
  bandwidth: 300             # rad/s
  disturbance: true
plant:
  method: ode                # RK4, exact zero-order hold of the 1 kHz command
  encoder_noise: 0.5         # counts (17-bit encoder)
limits:
  force_max: 1000            # N: the bound of every huang2025 control study, not the drive's rating; this run peaks at 95.6 N, so no limit acts
