# Minh & Quyen 2020 §5: computed-torque PD (24) on the projected Model 2 (point masses),
# K_P = 2500, K_D = 150; circle x = −0.05 cos 2πt, y = 0.05 sin 2πt. Plant:
# inertias × 1.2 ("20 % model uncertainty") and d = ⅓[sin 20t, cos 20t, …] (on
# the 12 Model-1 coordinates). The printed z_p = −0.5 m is out of reach with
# l = 0.242 m: z = −0.2 m is used (the circle fits for z ∈ [−0.41, 0.02] m).
robot: minh2020
duration: 5.0
rate: 1000
trajectory: {type: minh2020_circle, radius: 0.05, frequency: 1.0, z: -0.2}
initial_pose: {x: -0.05, y: 0.0, z: -0.2}
controller:
  type: computed_torque
  kp: 2500
  kd: 150
  model: model2             # the controller's model: Model 2 (point masses); the plant stays Model 1
plant:
  method: ode                # the delta plant: RK4 on the projected Model 1
  encoder_noise: 0
  mismatch: {inertia: 1.2}
  disturbance: {type: minh2020, scale: 1.0}
