# The huang2025 robot through the URDF route (docs/robot-format.md §URDF): geometry
# and inertia come from huang2025.urdf (written by write_prs3_urdf from huang2025.yaml);
# what a URDF cannot carry stays here. Assumptions as in huang2025.yaml.
mechanism: prs3
urdf: huang2025.urdf
rotation_chart: zyx
slider_branch: above         # optional here; checked against the URDF
gravity: [0, 0, -9.81]
actuator:
  screw_lead: 0.005          # ASSUMED
  efficiency: 0.9
  rotor_inertia: 0.0         # ASSUMED
  rated_torque: 0.29
  encoder_counts_per_rev: 131072
limits:                      # ASSUMED, see huang2025.yaml
  slider_min: -0.2
  slider_max: 1.0
  rod_angle_max_deg: 60
  force_max: 328
