# Baseline: joint PID per slider (with gravity feed-forward from the model) on
# the sliding-mode run's trajectory and start (Huang 2025 (52)–(53)).
robot: huang2025
duration: 3.0
rate: 1000
initial_pose: {z: 0.001, alpha_deg: 0, beta_deg: 0}
trajectory: {type: huang2025_smc}
controller:
  type: joint_pid
  kp: 40000                  # N/m
  ki: 200000                 # N/(m·s)
  kd: 1500                   # N·s/m
  derivative_filter: 0.001
  output_limit: 1000
  gravity_feedforward: true
plant:
  method: ode                # RK4, exact zero-order hold of the 1 kHz command; IDA (ida) restarts at every command jump and is ~20× slower here (docs/forward-dynamics.md §8)
  encoder_noise: 0.5
limits:
  force_max: 1000
