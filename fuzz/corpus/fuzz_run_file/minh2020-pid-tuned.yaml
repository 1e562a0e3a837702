# Minh & Quyen 2020 §5: computed-torque PID (31)–(37), gains tuned for 10× the paper’s accuracy on the projected Model 1,
# K_P = 40000, K_I = 1e6, K_D = 400 (paper: 2500, 250, 150); α–β bandwidth 2000 rad/s; circle x = −0.05 cos 2πt, y = 0.05 sin 2πt. Plant:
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
  kp: 40000
  kd: 400
  ki: 1.0e6
  estimator_bandwidth: 2000
  model: model1
plant:
  method: ode                # the delta plant: RK4 on the projected Model 1
  encoder_noise: 0
  mismatch: {inertia: 1.2}
  disturbance: {type: minh2020, scale: 1.0}
