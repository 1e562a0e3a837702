/// \file excitation.cpp
/// Fourier excitation trajectories and their optimisation.

#include "pkm/ident/excitation.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/acceleration_kinematics.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::ident {

void FourierTrajectory::evaluate(double t, Vec3<double>& q, Vec3<double>& qd, Vec3<double>& qdd) const {
  const double w = 2 * std::numbers::pi / period_s;
  q = q0;
  qd.setZero();
  qdd.setZero();
  for (int k = 1; k <= harmonics(); ++k) {
    const double kw = k * w, s = std::sin(kw * t), c = std::cos(kw * t);
    for (int j = 0; j < 3; ++j) {
      const double ak = a(j, k - 1), bk = b(j, k - 1);
      // Swevers et al. 1997 eq. (9)
      q[j] += ak / kw * s - bk / kw * c;
      qd[j] += ak * c + bk * s;
      qdd[j] += -ak * kw * s + bk * kw * c;
    }
  }
}

double excitation_condition(const prs3::Model<double>& model, const BaseParameters& base,
                            const FourierTrajectory& trajectory, int samples, bool* in_workspace) {
  if (in_workspace) *in_workspace = false;
  const int r = base.rank;
  Eigen::MatrixXd W(3 * samples, r + 2);
  prs3::Configuration<double> c;
  prs3::VelocityKinematics<double> v;
  SampleRegressor s;
  const double force_max = model.parameters().limits.force_max_N;
  const Eigen::Matrix<double, kStandardCount, 1> pi = standard_parameters(model.parameters());
  for (int n = 0; n < samples; ++n) {
    Vec3<double> q, qd, qdd;
    trajectory.evaluate(trajectory.period_s * n / samples, q, qd, qdd);
    if (!prs3::check_pose(model, q, c, v).reachable()) return std::numeric_limits<double>::infinity();
    if (compute_sample_regressor(model, q, qd, qdd, s) != KinematicsStatus::kOk) {
      return std::numeric_limits<double>::infinity();
    }
    for (int i = 0; i < 3; ++i) {
      const double F = s.rows.row(kRowF + i).head<kStandardCount>().dot(pi) + s.rows(kRowF + i, kStandardCount);
      if (std::abs(F) > force_max) return std::numeric_limits<double>::infinity();
      for (int b = 0; b < r; ++b) W(3 * n + i, b) = s.rows(kRowF + i, base.base_index[b]);
      W(3 * n + i, r) = std::tanh(s.hd[i] / 1e-3);
      W(3 * n + i, r + 1) = s.hd[i];
    }
  }
  for (int k = 0; k < W.cols(); ++k) {
    const double nrm = W.col(k).norm();
    if (nrm > 0) W.col(k) /= nrm;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
  const Eigen::VectorXd sv = svd.singularValues();
  if (in_workspace) *in_workspace = true;
  return sv[sv.size() - 1] > 0 ? sv[0] / sv[sv.size() - 1] : std::numeric_limits<double>::infinity();
}

ExcitationResult optimise_excitation(const prs3::Model<double>& model, const BaseParameters& base,
                                     const ExcitationOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int n = options.harmonics;
  const double w = 2 * std::numbers::pi / options.period_s;
  FourierTrajectory best;
  best.period_s = options.period_s;
  best.q0 = central_pose(model);
  best.a = Eigen::MatrixXd::Zero(3, n);
  best.b = Eigen::MatrixXd::Zero(3, n);
  const Vec3<double> bound(options.stroke_m, options.tilt_rad, options.tilt_rad);
  // Scale the coefficients so Σ_k (|a_k| + |b_k|)/(kω) ≤ bound (amplitude box).
  auto clamp = [&](FourierTrajectory& t) {
    for (int j = 0; j < 3; ++j) {
      double amp = 0;
      for (int k = 1; k <= n; ++k) amp += (std::abs(t.a(j, k - 1)) + std::abs(t.b(j, k - 1))) / (k * w);
      if (amp > bound[j]) {
        t.a.row(j) *= bound[j] / amp;
        t.b.row(j) *= bound[j] / amp;
      }
    }
  };
  // Start: equal harmonic content, random phases, 80 % of the box.
  for (int j = 0; j < 3; ++j) {
    for (int k = 1; k <= n; ++k) {
      best.a(j, k - 1) = gauss(rng) * bound[j] * k * w;
      best.b(j, k - 1) = gauss(rng) * bound[j] * k * w;
    }
  }
  clamp(best);
  best.a *= 0.8;
  best.b *= 0.8;
  double best_cost = excitation_condition(model, base, best, options.evaluation_samples);
  double step = 0.3;
  for (int it = 0; it < options.iterations; ++it) {
    FourierTrajectory trial = best;
    for (int j = 0; j < 3; ++j) {
      for (int k = 1; k <= n; ++k) {
        trial.a(j, k - 1) += step * gauss(rng) * bound[j] * k * w / n;
        trial.b(j, k - 1) += step * gauss(rng) * bound[j] * k * w / n;
      }
    }
    clamp(trial);
    const double cost = excitation_condition(model, base, trial, options.evaluation_samples);
    // (1+1)-ES with the 1/5 success rule (Rechenberg).
    if (cost < best_cost) {
      best = trial;
      best_cost = cost;
      step *= 1.5;
    } else {
      step *= std::pow(1.5, -0.25);
    }
    step = std::clamp(step, 1e-3, 1.0);
    if (options.progress) options.progress(it + 1, options.iterations);
  }
  ExcitationResult result;
  result.trajectory = best;
  result.condition_number = excitation_condition(model, base, best, 4 * options.evaluation_samples, &result.in_workspace);
  return result;
}

io::CsvTable sample_trajectory(const prs3::Model<double>& model, const FourierTrajectory& trajectory,
                               double duration_s, double rate_hz) {
  io::CsvTable table;
  table.source = "excitation";
  table.columns = {"t",   "z",   "alpha", "beta", "dz",   "dalpha", "dbeta", "ddz",  "ddalpha", "ddbeta",
                   "h1",  "h2",  "h3",    "dh1",  "dh2",  "dh3",    "ddh1",  "ddh2", "ddh3"};
  const long count = std::lround(duration_s * rate_hz);
  prs3::Configuration<double> c;
  prs3::VelocityKinematics<double> v;
  prs3::MotionRates<double> rates;
  for (long k = 0; k <= count; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    Vec3<double> q, qd, qdd;
    trajectory.evaluate(t, q, qd, qdd);
    if (!prs3::check_pose(model, q, c, v).reachable()) {
      throw std::runtime_error("excitation trajectory leaves the workspace at t = " + std::to_string(t) + " s");
    }
    prs3::compute_motion_rates(model, c, v, qd, rates);
    const Vec3<double> hdd = v.J_h_q * qdd + rates.hdd_bias;
    table.rows.push_back({t, q[0], q[1], q[2], qd[0], qd[1], qd[2], qdd[0], qdd[1], qdd[2], c.h_m[0], c.h_m[1],
                          c.h_m[2], rates.hd[0], rates.hd[1], rates.hd[2], hdd[0], hdd[1], hdd[2]});
  }
  return table;
}

std::vector<TaskSample> task_samples(const io::CsvTable& table) {
  const std::vector<std::size_t> cols =
      table.columns_of({"z", "alpha", "beta", "dz", "dalpha", "dbeta", "ddz", "ddalpha", "ddbeta"});
  std::vector<TaskSample> out(table.row_count());
  for (std::size_t r = 0; r < table.row_count(); ++r) {
    for (int j = 0; j < 3; ++j) {
      out[r].q[j] = table.rows[r][cols[static_cast<std::size_t>(j)]];
      out[r].qd[j] = table.rows[r][cols[static_cast<std::size_t>(3 + j)]];
      out[r].qdd[j] = table.rows[r][cols[static_cast<std::size_t>(6 + j)]];
    }
  }
  return out;
}

}  // namespace pkm::ident
