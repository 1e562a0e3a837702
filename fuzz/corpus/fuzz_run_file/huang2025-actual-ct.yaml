# Identified model in the loop, step 4 (docs/identification.md §8,
# scripts/identified-model-in-the-loop.sh): computed torque with friction
# feed-forward on the sliding-mode trajectory (Huang 2025 eq. (52)), started
# on the reference (z = 0, α = 0, β = 45°, at rest), on the plant
# huang2025-actual (+30 % payload, slider friction). The controller's model
# is `robot`: the nominal huang2025 here; the script runs a copy with the
# identified file in its place.
robot: huang2025
duration: 3.0
rate: 1000
initial_pose: {z: 0.0, alpha_deg: 0, beta_deg: 45}
trajectory: {type: huang2025_smc}
controller:
  type: computed_torque
  kp: 2500
  kd: 100
  friction_feedforward: true # the model's slider friction at ḣ_ref (none in the nominal file)
plant:
  robot: huang2025-actual
  method: ode
  encoder_noise: 0.5
  friction: true
