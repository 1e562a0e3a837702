# huang2025 with the slider friction of huang2025-actual.yaml and nothing else
# changed (no payload): the plant of the robustness matrix's friction conditions
# (scripts/control-robustness.py, docs/results/control-robustness.md), where the
# controller runs on the frictionless huang2025.yaml or on a file identified from
# a logged run on this plant. Geometry and drive units are the nominal file's.
# Format: docs/robot-format.md.
mechanism: prs3
rotation_chart: zyx          # R = Rz(γ)Ry(β)Rx(α), Huang 2025 eq. (3)
slider_branch: above         # hᵢ = B_iz + √(l² − ρᵢ²), Huang 2025 eq. (9)
base_radius: 0.310           # R, m
platform_radius: 0.150       # r, m
rod_length: 0.300            # l, m
column_azimuths_deg: [0, 120, 240]
gravity: [0, 0, -9.81]
platform:
  mass: 4.150
  com: [0, 0, 0]
  inertia: [0.0324, 0.0324, 0.0645, 0, 0, 0]   # about the COM, platform frame
rod:
  mass: 0.578
  com_from_slider: 0.150
  inertia: [1.0e-6, 0.004295, 0.004295, 0, 0, 0]
slider:
  mass: 0.646
actuator:
  screw_lead: 0.005          # m/rev, as huang2025.yaml (ASSUMED there)
  efficiency: 0.9
  rotor_inertia: 0.0         # as huang2025.yaml (ASSUMED there)
  rated_torque: 0.29         # N·m
  encoder_counts_per_rev: 131072
limits:
  slider_min: -0.2           # m
  slider_max: 1.0            # m
  rod_angle_max_deg: 60
  force_max: 328             # N
friction:
  # Slider friction of a ball-screw slider on a linear guide, Chen 2021-style
  # (eq. (35): Coulomb + viscous + static level with a Stribeck transition).
  # All values ASSUMED (plausible for a preloaded ball screw and guide, not
  # measured): a load-independent Coulomb level of 6 N (seals, preload,
  # about 2 % of force_max), viscous 40 N·s/m, load-dependent μ 0.01 and
  # μ_s 0.02 of the guide reaction, Stribeck velocity 5 mm/s, tanh smoothing
  # at 1 mm/s. The simulated plant (sim/plant.hpp, plant.friction: true)
  # applies the load-independent part f(ḣ, f_n = 0) = 6 N tanh(ḣ/v_ε) + 40 ḣ:
  # its static level μ_s f_n vanishes with f_n, so the Stribeck peak and μ act
  # in `pkm id --friction on` and the identification model only.
  prismatic: {law: coulomb_viscous_static, coulomb: 6.0, viscous: 40.0, mu: 0.01, mu_static: 0.02, stribeck_velocity: 0.005, smooth: true, smoothing_velocity: 0.001}
