# Huang 2025 §5, trajectory (55): z = 6 t² mm, α = β = 0; motor torque by (56).
robot: huang2025
duration: 3.0                # z reaches 54 mm at 3 s
rate: 1000
initial_pose: {z: 0.0, alpha_deg: 0, beta_deg: 0}
trajectory: {type: huang2025_exp55}
controller:
  type: computed_torque
  kp: 2500
  kd: 100
plant:
  method: ode                # RK4, exact zero-order hold of the 1 kHz command; IDA (ida) restarts at every command jump and is ~20× slower here (docs/forward-dynamics.md §8)
  encoder_noise: 0.5
