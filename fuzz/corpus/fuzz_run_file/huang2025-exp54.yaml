# Huang 2025 §5, trajectory (54): α = ½ (6π/180) t², z = β = 0; slider
# forces from the model (computed torque), motor torque by (56) M = F P / (2π η).
robot: huang2025
duration: 3.0                # α reaches 27° at 3 s
rate: 1000
initial_pose: {z: 0.0, alpha_deg: 0, beta_deg: 0}
trajectory: {type: huang2025_exp54}
controller:
  type: computed_torque
  kp: 2500
  kd: 100
plant:
  method: ode                # RK4, exact zero-order hold of the 1 kHz command; IDA (ida) restarts at every command jump and is ~20× slower here (docs/forward-dynamics.md §8)
  encoder_noise: 0.5
