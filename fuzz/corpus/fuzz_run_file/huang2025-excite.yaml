# Identified model in the loop, step 2 (docs/identification.md §8,
# scripts/identified-model-in-the-loop.sh): the controller on the nominal
# huang2025 tracks a `pkm excite` trajectory on a plant that differs from it
# (huang2025-actual: +30 % payload, ball-screw slider friction); the log
# (`pkm run --out`) is what `pkm identify --log` reads.
# The trajectory is generated, not shipped: the script writes it beside a copy
# of this file with
#   pkm excite --robot huang2025 --duration 20 --period 10 --iterations 100 --seed 1 --out huang2025-excite.csv
# which starts at the initial_pose below (excite prints it).
robot: huang2025
duration: 20.0
rate: 1000
initial_pose: {z: 0.154032754, alpha: 0.0796283315, beta: 0.00648660755}
trajectory: {type: csv, file: huang2025-excite.csv}
controller:
  type: computed_torque      # on the nominal model: it does not know the payload or the friction
  kp: 2500
  kd: 100
plant:
  robot: huang2025-actual    # the machine on the bench
  method: ode                # RK4, exact zero-order hold of the 1 kHz command
  encoder_noise: 0.5         # counts (17-bit encoder)
  friction: true             # the plant robot's slider friction (load-independent part, sim/plant.hpp)
