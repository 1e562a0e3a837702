# A long, quiet run (computed torque holding the home pose) to be stopped by a
# signal: test/apps/signal_stop_test.sh.
robot: ../../../config/robots/huang2025.yaml
duration: 30.0
trajectory: {type: hold, pose: [0, 0, 0]}
controller: {type: computed_torque, kp: 2500, kd: 100, watchdog_timeout: 1}   # a loaded CI machine may preempt a non-FIFO loop
plant: {method: ode}
