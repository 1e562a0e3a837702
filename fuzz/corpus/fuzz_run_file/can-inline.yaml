robot: huang2025
duration: 0.1
trajectory: {type: huang2025_smc}
controller: {type: joint_pid, kp: 40000, ki: 0, kd: 1500}
can:
  bitrate: 1000000
  axes:
    - {node_id: 5, slider: 0, mode: cst}
    - {node_id: 6, slider: 1, mode: csp, inner_loop: {kp_N_per_m: 100000}, software_limits_m: [-0.2, 1.0]}
    - {node_id: 7, slider: 2, mode: csv, inner_loop: {kv_N_s_per_m: 300}, homing: {method: home-switch-positive, home_height_m: 0.25, switch_speed_mps: 0.002}}
