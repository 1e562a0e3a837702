#pragma once
/// \file kinematics_table.hpp
/// Kinematics over tables: inverse and forward kinematics of every row of a
/// CsvTable and the workspace scan over a grid, for any robot a robot file
/// describes (3-PRS or linear delta). What `pkm ik`, `pkm fk` and
/// `pkm workspace` run; usable from any batch tool. Setup-time code: it
/// allocates, and throws CsvError for a missing input column and
/// std::invalid_argument for a bad grid. A row that cannot be solved is not an
/// exception: it is marked `reachable = 0`, its computed columns are NaN, and
/// a RowFailure says why.
///
/// Columns (angles in rad, lengths in m):
/// | mechanism | ik in → out | fk in → out |
/// |---|---|---|
/// | prs3 | z,alpha,beta → x,y,gamma,h1,h2,h3,theta1,theta2,theta3,reachable | h1,h2,h3 → z,alpha,beta,x,y,gamma,iterations,reachable |
/// | linear_delta3 | x,y,z → h1,h2,h3,theta1,theta2,theta3,reachable | h1,h2,h3 → x,y,z,theta1,theta2,theta3,reachable |
/// thetaᵢ is the rod (leg) angle from its column. Input columns come first, in
/// their order, extra columns passed through; an input column that has the
/// name of a computed column is overwritten in place.
///
/// Reachable means what prs3::check_pose / delta::check_position mean: the
/// rods reach, the sliders stay in their stroke, |thetaᵢ| ≤
/// limits.rod_angle_max_rad, and the actuation Jacobian is not (nearly)
/// singular (rcond ≥ limits.min_jacobian_rcond).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::io {

/// One row that could not be solved.
struct RowFailure {
  std::size_t row{0};  ///< 1-based data row of the input table
  std::string reason;  ///< e.g. "rod too short", "slider above stroke (leg 2: h = 1.02 m > 1 m)"
};

struct TableResult {
  CsvTable table;                    ///< input columns, then the computed ones
  std::vector<RowFailure> failures;  ///< in row order
  bool all_rows_ok() const { return failures.empty(); }
};

/// The input columns `compute_ik_table` / `compute_fk_table` need.
std::vector<std::string> ik_input_columns(Mechanism mechanism);
std::vector<std::string> fk_input_columns(Mechanism mechanism);

/// Inverse kinematics of every row of `poses` (columns above).
TableResult compute_ik_table(const RobotDescription& robot, const CsvTable& poses);

/// Settings of compute_fk_table.
struct FkTableOptions {
  /// prs3: the pose (z [m], α [rad], β [rad]) Newton starts from on the first
  /// row and on every row after a failed one, to pick an assembly; empty: the
  /// level platform at the mean slider height (prs3::forward_kinematics_cold_start).
  /// A linear delta's forward kinematics is closed form: a guess is refused
  /// (std::invalid_argument).
  std::optional<Vec3<double>> guess;
};

/// Forward kinematics of every row of `sliders`. The 3-PRS solve is iterative
/// and returns the assembly Newton reaches from its start (docs/kinematics.md
/// §6, "which assembly"): each row starts from the previous row's solution,
/// the first row and any row after a failed one from `options.guess`, or
/// without one from prs3::forward_kinematics_cold_start. A solution with the
/// platform upside down (the other assembly mode) is a failure. Throws
/// std::invalid_argument for a non-finite guess or a guess for a linear delta.
TableResult compute_fk_table(const RobotDescription& robot, const CsvTable& sliders,
                             const FkTableOptions& options = {});

/// `count` evenly spaced values from `start` to `stop` inclusive (count ≥ 1;
/// count = 1 gives `start`).
struct GridAxis {
  double start{0};
  double stop{0};
  int count{1};
  /// Written as a weighted mean so a symmetric axis is exactly symmetric
  /// (value(count − 1 − k) = −value(k), the middle value exactly 0).
  double value(int k) const {
    return count == 1 ? start
                      : (start * double(count - 1 - k) + stop * double(k)) / double(count - 1);
  }
};

/// A workspace scan at fixed height z_m. For a 3-PRS the grid is (α, β) in
/// rad; for a linear delta it is the platform position (x, y) in m.
struct WorkspaceScan {
  double z_m{0};
  GridAxis first;   ///< α [rad] (prs3) or x [m] (delta); outer loop
  GridAxis second;  ///< β [rad] (prs3) or y [m] (delta); inner loop
};

/// The default height of a scan: the platform centre's z when the platform is
/// level, centred, and the sliders at mid-stroke ((slider_min + slider_max)/2).
/// When a stroke limit is infinite there is no mid-stroke: then z = 0.
double home_height_m(const RobotDescription& robot);

/// The default scan: z = home_height_m; prs3 α, β ∈ [−45°, 45°], delta
/// x, y ∈ [−l/2, l/2]; 91 × 91.
WorkspaceScan default_workspace_scan(const RobotDescription& robot);

/// What workspace `reason` code `code` means for `mechanism` ("rod too short", ...).
std::string reachability_name(Mechanism mechanism, int code);

/// Called with the number of cells done and the total.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Checks every grid cell. Columns: prs3 `z,alpha,beta,reachable,reason,rcond,
/// h1,h2,h3`; delta `z,x,y,reachable,reason,rcond,h1,h2,h3`. `reason` is the
/// prs3::Reachability or delta::Reachability code (0 reachable; see
/// reachability_name); rcond is the
/// reciprocal condition number of the actuation Jacobian where it was
/// computed, else NaN; h is NaN where unreachable. Unreachable cells are
/// expected in a map, so `failures` stays empty. Throws std::invalid_argument
/// for a grid axis with count < 1 or a non-finite bound.
TableResult compute_workspace_map(const RobotDescription& robot, const WorkspaceScan& scan,
                                  const ProgressCallback& progress = {});

}  // namespace pkm::io
