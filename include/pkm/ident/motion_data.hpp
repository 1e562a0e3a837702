#pragma once
/// \file motion_data.hpp
/// Logged motion for identification: slider positions h (or encoder counts),
/// drive forces F or motor torques τ, optional ḣ, ḧ. Missing derivatives are
/// obtained by a zero-phase (forward–backward) Butterworth low-pass and
/// central differences (docs/identification.md §4). The forces are not
/// filtered, so their noise stays white and the covariance calibrated.
/// Setup-time only: allocates and throws.

#include <optional>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

struct FilterOptions {
  int order{4};             ///< Butterworth order (even: cascaded biquads), applied forward and back
  double cutoff_hz{20.0};   ///< −3 dB of one pass
};

/// Zero-phase Butterworth low-pass of `x` sampled at `rate_hz` (odd-reflection
/// padding at both ends). Throws std::invalid_argument for a bad order/cutoff.
std::vector<double> filtfilt_butterworth(const std::vector<double>& x, double rate_hz,
                                         const FilterOptions& options);

/// Central differences (one-sided at the ends) of x sampled every dt.
std::vector<double> differentiate(const std::vector<double>& x, double dt);

struct MotionLog {
  std::string source;
  std::vector<double> t;
  std::vector<Vec3<double>> h, hd, hdd;  ///< m, m/s, m/s²
  std::vector<Vec3<double>> F;           ///< N (empty when the log has torques only)
  std::vector<Vec3<double>> tau;         ///< N·m (empty when the log has forces only)
  bool derivatives_filtered{false};      ///< ḣ, ḧ came from the filter, not from the log
  std::size_t size() const { return t.size(); }
};

/// Reads columns t, h1..h3 (or enc1..enc3 counts with the robot's encoder and
/// lead), F1..F3 and/or tau1..tau3, optional dh1..dh3 and ddh1..ddh3; other
/// columns are ignored (a `pkm run` log is accepted as-is). Throws
/// io::CsvError naming the file and the missing column / bad value.
MotionLog read_motion_log(const io::CsvTable& table, const prs3::Parameters<double>& robot,
                          const FilterOptions& filter = {});

struct TaskSample {
  Vec3<double> q, qd, qdd;  ///< (z, α, β) and rates
};

/// (q, q̇, q̈) at every log row by forward kinematics (warm-started) and
/// q̇ = J_h⁻¹ ḣ, q̈ = J_h⁻¹ (ḧ − J̇_h q̇). Throws std::runtime_error naming
/// the row where forward kinematics fails.
std::vector<TaskSample> compute_task_motion(const prs3::Model<double>& model, const MotionLog& log);

}  // namespace pkm::ident
