# Bus description (docs/canopen.md §Bus description): three position-mode
# drives — cyclic synchronous position (CSP) at nodes 11–13, the way many
# servo drives are commissioned. The controller still computes slider
# forces; the master turns each into a position set-point through the model
# of the drive's own position loop (inner_loop: F = kp (h_set − h) − kd ḣ,
# can/inner_loop.hpp), and `pkm drive-sim --bus` plays drives with exactly
# that loop. Node 13 counts the other way (direction −1, as a motor mounted
# the other way round), and the drives get software limits and a speed
# limit. The listing order is not the slider order.
#   pkm drive-sim --robot huang2025 --bus config/buses/drive-sim-csp.yaml --listen 127.0.0.1:29536
#   pkm run --config config/runs/huang2025-smc.yaml --plant can --bus config/buses/drive-sim-csp.yaml \
#           --can socketcand://127.0.0.1:29536
bitrate: 1000000
master_node_id: 127
heartbeat_ms: 100
heartbeat_timeout_ms: 300
startup:
  max_position_error_m: 0.002    # the encoders' pose vs the run's initial pose
  max_angle_error_deg: 1.0
axes:
  - node_id: 13
    slider: 2
    mode: csp
    eds: ../eds/pkm-sim-drive.eds
    encoder: {counts_per_rev: 131072, direction: -1, type: absolute}
    position_offset_m: 0.0
    inner_loop: {kp_N_per_m: 200000, kd_N_s_per_m: 0}
    software_limits_m: [-0.2, 1.0]      # the robot's stroke
    max_motor_speed_rpm: 6000         # 0.5 m/s at the 5 mm lead
  - node_id: 11
    slider: 0
    mode: csp
    eds: ../eds/pkm-sim-drive.eds
    encoder: {counts_per_rev: 131072, direction: 1, type: absolute}
    inner_loop: {kp_N_per_m: 200000, kd_N_s_per_m: 0}
    software_limits_m: [-0.2, 1.0]      # the robot's stroke
    max_motor_speed_rpm: 6000         # 0.5 m/s at the 5 mm lead
  - node_id: 12
    slider: 1
    mode: csp
    eds: ../eds/pkm-sim-drive.eds
    encoder: {counts_per_rev: 131072, direction: 1, type: absolute}
    inner_loop: {kp_N_per_m: 200000, kd_N_s_per_m: 0}
    software_limits_m: [-0.2, 1.0]      # the robot's stroke
    max_motor_speed_rpm: 6000         # 0.5 m/s at the 5 mm lead
