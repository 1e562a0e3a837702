#pragma once
/// \file dynamics_table.hpp
/// Dynamics over tables: inverse dynamics with joint reactions and friction of
/// every row of a trajectory CsvTable, the inertia-coupling map over a grid,
/// and the analytic test trajectories the paper reproductions run. What
/// `pkm id`, `pkm ici` and `pkm traj` run; usable from any batch tool.
/// 3-PRS only (the dynamics library is prs3). Setup-time code: it allocates,
/// throws CsvError for a missing input column and std::invalid_argument for a
/// bad option; a row that cannot be solved is marked `reachable = 0`, its
/// computed columns are NaN, and a RowFailure says why.
///
/// Inverse dynamics (compute_inverse_dynamics_table), input columns
/// `z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta` (m, rad and their first
/// and second time derivatives; others, e.g. `t`, are passed through), output
/// columns appended in this order (i = 1, 2, 3):
/// | column | unit | meaning (prs3::JointReactions) |
/// |---|---|---|
/// | Fi | N | drive force on slider i along +Z (incl. reflected rotor inertia) |
/// | taui | N·m | motor torque Fᵢ P / (2π η) (Huang 2025 eq. (56)) |
/// | Pi | N | \|f_P\|: on slider i from its column, normal to the guide |
/// | Ri | N | \|f_R\|: on rod i from slider i at the R joint |
/// | Si | N | \|f_S\|: on the platform from rod i at the S joint |
/// | MPi | N·m | \|m_P\|: couple on slider i from its column |
/// | MRi | N·m | \|m_R\|: couple on rod i from slider i |
/// | fricPi | N | guide friction force on slider i along +Z (signed) |
/// | fricRi | N·m | hinge friction torque on rod i about its hinge axis tᵢ (signed) |
/// | fricSi | N·m | \|ball friction couple\| on the platform from rod i |
/// | friction_iterations | – | friction ⇄ reaction fixed-point iterations (1 without friction) |
/// | friction_converged | – | 1 when the fixed point met ReactionOptions::tolerance_N |
/// | reachable | – | 1, or 0 when the pose fails prs3::check_pose (then all of the above NaN) |
///
/// Inertia-coupling map (compute_ici_map): columns
/// `alpha,beta,z,ici1,ici2,ici3,reachable`; iciᵢ = Σ_{k≠i} |M_I[i,k]| in kg·m
/// with M_I = (P/2π) M_h the motor-side inertia (Wang 2016 eq. (25), (27)).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/joint_reactions.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::io {

/// The trajectory columns compute_inverse_dynamics_table needs: pose, rates, accelerations.
std::vector<std::string> inverse_dynamics_input_columns();

/// The columns compute_inverse_dynamics_table appends, in order (table above).
std::vector<std::string> inverse_dynamics_output_columns();

struct InverseDynamicsOptions {
  /// false: frictionless whatever the robot file says; true: the file's friction
  /// section (a file without one is frictionless).
  bool friction{true};
  /// Overrides payload.mass (kg, at payload.com, payload.inertia kept) when set.
  std::optional<double> payload_mass_kg;
  int max_iterations{30};     ///< prs3::ReactionOptions::max_iterations
  double tolerance_N{1e-10};  ///< prs3::ReactionOptions::tolerance_N
};

/// `robot` with the options applied: payload override, friction off. Throws
/// std::invalid_argument for a negative or non-finite payload, or a robot that
/// is not a prs3.
RobotDescription apply_dynamics_options(const RobotDescription& robot,
                                        const InverseDynamicsOptions& options);

/// Inverse dynamics (Newton–Euler with joint reactions and friction,
/// prs3::compute_joint_reactions) of every row of `trajectory`.
/// `result.table` counts rows whose friction iteration did not converge in
/// friction_converged = 0; they are not failures.
TableResult compute_inverse_dynamics_table(const RobotDescription& robot, const CsvTable& trajectory,
                                           const InverseDynamicsOptions& options = {});

/// The analytic trajectories of the paper reproductions (rad, m, s):
///  - kChen2021: α = 0.3 sin(0.4πt), β = 0.3 cos(0.4πt), z = 0 (Chen 2021 eq. (1));
///  - kId1: z = 0.02 sin(πt), α = 0.1 sin(0.4πt), β = 0.1 cos(0.4πt) − 0.1
///    (the reference table test/data/ID1.csv).
enum class TrajectoryKind { kChen2021, kId1 };

/// "chen2021" / "id1" → kind; throws std::invalid_argument naming the known kinds.
TrajectoryKind parse_trajectory_kind(const std::string& name);

/// Samples t_k = k / rate_hz, k = 0 … round(duration_s · rate_hz) (both ends
/// included), with columns `t` then inverse_dynamics_input_columns(), the
/// derivatives analytic. Throws std::invalid_argument for duration < 0,
/// rate ≤ 0, non-finite values or more than 10⁷ rows.
CsvTable generate_trajectory(TrajectoryKind kind, double duration_s, double rate_hz);

/// The grid of an inertia-coupling map: α, β in rad, z in m.
struct IciScan {
  GridAxis alpha;
  GridAxis beta;
  GridAxis z;
};

/// ICI over the grid, rows with α outermost, then β, then z innermost
/// (row = (i_α · N_β + i_β) · N_z + i_z). A cell that fails prs3::check_pose
/// has reachable = 0 and NaN indices; it is counted in `failures` (row =
/// 1-based row, reason as for ik). Throws std::invalid_argument for an axis
/// with count < 1 or non-finite bounds, or a robot that is not a prs3.
TableResult compute_ici_map(const RobotDescription& robot, const IciScan& scan,
                            const ProgressCallback& progress = {});

}  // namespace pkm::io
