# Issue #18, defect 1: a CSV trajectory with one glitch (z jumps 1 mm in 1 ns).
# Before the safety envelope it ran, left the stroke by tens of metres and
# exited 0; now the pre-run check refuses it (exit 2) with the first time.
robot: ../../../config/robots/huang2025.yaml
duration: 2.0
trajectory: {type: csv, file: glitch.csv}
controller: {type: sliding_mode}
plant: {method: ode}
limits: {force_max: 1000}
