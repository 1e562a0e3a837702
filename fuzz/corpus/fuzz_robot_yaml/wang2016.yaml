# Wang, Wu, Wang, Liu 2016, "Inertia coupling of a 3-PRS" (Wang 2016), Table 1.
# Format: docs/robot-format.md.
mechanism: prs3
rotation_chart: xyz          # R = Rx(α)Ry(β)Rz(γ), Wang 2016 eq. (2)
slider_branch: below         # qᵢ = z + a_iz − b_iz − √(…), Wang 2016 eq. (5)
base_radius: 0.22            # R, m
platform_radius: 0.201       # r, m
rod_length: 0.487            # l, m
# The paper's OX runs from Q₁ to O, so column 1 is on −X; its eq. (4) holds only so.
column_azimuths_deg: [180, 300, 60]
gravity: [0, 0, -9.81]
platform:
  mass: 298.782
  inertia: [6.31, 6.31, 7.492, 0, 0, 0]   # I_po, about the COM
rod:
  mass: 136.225              # the paper's leg mass
  # Leg inertia NOT given: ASSUMED a uniform slender rod, COM at l/2, transverse
  # m l²/12 = 136.225·0.487²/12, axial 0 (only Iyy, about the hinge, enters anyway).
  com_from_slider: 0.2435
  inertia: [0.0, 2.692362252083333, 2.692362252083333, 0, 0, 0]
slider:
  mass: 132.358
actuator:
  screw_lead: 0.03           # P_h, m/rev
  efficiency: 1.0            # not given: ideal screw ASSUMED (the paper's virtual work has no losses)
  rotor_inertia: 0.0103      # J_m, motor inertia, kg·m²
  # Not given: ASSUMED 20 N·m, about the static load torque F·P_h/(2π) with
  # F ≈ 3.6 kN per slider; only sets the per-mille torque unit.
  rated_torque: 20
  encoder_counts_per_rev: 131072   # not given: ASSUMED 17-bit
limits:
  # Workspace of the paper: α, β ∈ [−45°, 45°], Z ∈ [1.2, 1.4] m. There (slider below
  # the joint, hᵢ = B_iz − √(l² − ρᵢ²)) hᵢ ∈ [0.573, 1.092] m and the rods lean at
  # most 16.2° from vertical. ASSUMED stroke and angle limit with margin:
  slider_min: 0.5
  slider_max: 1.15
  rod_angle_max_deg: 30
  # force_max not given: unlimited (default)
