# Bus description (docs/canopen.md §Bus description): velocity-mode drives
# (cyclic synchronous velocity, CSV) at nodes 21–23 with incremental
# encoders, so their counts at power-on say nothing about the slider heights:
# each drive homes first (CiA 402 homing mode, method 19: search the home
# switch in the positive direction), and after homing reports 0 counts at
# home_height_m. `pkm drive-sim --bus` puts the switch at that height and
# counts from 0 wherever the slider is at power-on. The switches sit at the
# slider heights of huang2025's z = 1 mm, level pose (h = 0.254772 m), the
# start of its run files: a machine switched on lower (here z = 0.5 mm) homes
# up onto them and is then at the run's start.
#   pkm drive-sim --robot huang2025 --bus config/buses/drive-sim-csv-homing.yaml --listen 127.0.0.1:29536 --z 0.0005
#   pkm run --config config/runs/huang2025-smc.yaml --plant can --bus config/buses/drive-sim-csv-homing.yaml \
#           --can socketcand://127.0.0.1:29536
bitrate: 1000000
master_node_id: 127
axes:
  - node_id: 21
    slider: 0
    mode: csv
    eds: ../eds/pkm-sim-drive.eds
    encoder: {counts_per_rev: 131072, direction: 1, type: incremental}
    homing: {method: home-switch-positive, home_height_m: 0.254772, switch_speed_mps: 0.002, timeout_s: 5}
    inner_loop: {kv_N_s_per_m: 500}
    max_motor_speed_rpm: 6000   # 0.5 m/s at the 5 mm lead (the EDS default, 3000, is below the run's 0.32 m/s peak)
  - node_id: 22
    slider: 1
    mode: csv
    eds: ../eds/pkm-sim-drive.eds
    encoder: {counts_per_rev: 131072, direction: 1, type: incremental}
    homing: {method: home-switch-positive, home_height_m: 0.254772, switch_speed_mps: 0.002, timeout_s: 5}
    inner_loop: {kv_N_s_per_m: 500}
    max_motor_speed_rpm: 6000   # 0.5 m/s at the 5 mm lead (the EDS default, 3000, is below the run's 0.32 m/s peak)
  - node_id: 23
    slider: 2
    mode: csv
    eds: ../eds/pkm-sim-drive.eds
    encoder: {counts_per_rev: 131072, direction: 1, type: incremental}
    homing: {method: home-switch-positive, home_height_m: 0.254772, switch_speed_mps: 0.002, timeout_s: 5}
    inner_loop: {kv_N_s_per_m: 500}
    max_motor_speed_rpm: 6000   # 0.5 m/s at the 5 mm lead (the EDS default, 3000, is below the run's 0.32 m/s peak)
