# Bus description (docs/canopen.md §Bus description): the three slider drives
# of `pkm drive-sim` as `pkm run --plant can` has always talked to them —
# nodes 1–3 on sliders 0–2, cyclic synchronous torque (CST), absolute
# encoders with offset 0, the default PDO mapping of CST. Running with this
# file is the same as running without --bus.
#   pkm drive-sim --robot huang2025 --bus config/buses/drive-sim.yaml --listen 127.0.0.1:29536
#   pkm run --config config/runs/huang2025-smc.yaml --plant can --bus config/buses/drive-sim.yaml \
#           --can socketcand://127.0.0.1:29536
bitrate: 1000000
master_node_id: 127
heartbeat_ms: 100            # master producer time
heartbeat_timeout_ms: 300    # a drive silent this long: torque off
axes:
  - {node_id: 1, slider: 0, mode: cst, eds: ../eds/pkm-sim-drive.eds}
  - {node_id: 2, slider: 1, mode: cst, eds: ../eds/pkm-sim-drive.eds}
  - {node_id: 3, slider: 2, mode: cst, eds: ../eds/pkm-sim-drive.eds}
