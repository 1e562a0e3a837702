/// \file motion_data.cpp
/// Log reading, zero-phase filtering, differentiation, h → q.

#include "pkm/core/actuator.hpp"
#include "pkm/ident/motion_data.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pkm/prs3/acceleration_kinematics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"

namespace pkm::ident {

namespace {

/// One second-order low-pass section (RBJ audio-EQ cookbook, bilinear
/// transform with pre-warping), run in direct form II transposed.
struct Biquad {
  double b0, b1, b2, a1, a2;
  void run(std::vector<double>& x) const {
    double z1 = 0, z2 = 0;
    // Start in the steady state of the first sample (no start-up transient).
    const double x0 = x.empty() ? 0.0 : x.front();
    const double gain = (b0 + b1 + b2) / (1 + a1 + a2);
    z1 = x0 * gain - b0 * x0;
    z2 = b2 * x0 - a2 * x0 * gain;
    for (double& v : x) {
      const double y = b0 * v + z1;
      z1 = b1 * v - a1 * y + z2;
      z2 = b2 * v - a2 * y;
      v = y;
    }
  }
};

std::vector<Biquad> butterworth_sections(int order, double cutoff_hz, double rate_hz) {
  if (order < 2 || order % 2 != 0) {
    throw std::invalid_argument("Butterworth order must be even and ≥ 2, got " + std::to_string(order));
  }
  if (!(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate_hz)) {
    throw std::invalid_argument("Butterworth cutoff " + std::to_string(cutoff_hz) +
                                " Hz must lie in (0, Nyquist = " + std::to_string(0.5 * rate_hz) + " Hz)");
  }
  std::vector<Biquad> sections;
  const double w0 = 2 * std::numbers::pi * cutoff_hz / rate_hz;
  for (int k = 0; k < order / 2; ++k) {
    // Pole pair k of the analogue prototype: Q = 1 / (2 sin((2k + 1) π / (2n))).
    const double Q = 1.0 / (2.0 * std::sin((2.0 * k + 1.0) * std::numbers::pi / (2.0 * order)));
    const double alpha = std::sin(w0) / (2 * Q);
    const double c = std::cos(w0);
    const double a0 = 1 + alpha;
    sections.push_back({(1 - c) / 2 / a0, (1 - c) / a0, (1 - c) / 2 / a0, -2 * c / a0, (1 - alpha) / a0});
  }
  return sections;
}

}  // namespace

std::vector<double> filtfilt_butterworth(const std::vector<double>& x, double rate_hz,
                                         const FilterOptions& options) {
  const std::vector<Biquad> sections = butterworth_sections(options.order, options.cutoff_hz, rate_hz);
  const std::size_t n = x.size();
  if (n < 2) return x;
  // Odd reflection about the end samples keeps value and slope continuous.
  const std::size_t pad = std::min<std::size_t>(n - 1, static_cast<std::size_t>(3.0 * rate_hz / options.cutoff_hz) + 6);
  std::vector<double> y;
  y.reserve(n + 2 * pad);
  for (std::size_t k = pad; k >= 1; --k) y.push_back(2 * x.front() - x[k]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t k = 1; k <= pad; ++k) y.push_back(2 * x.back() - x[n - 1 - k]);
  for (const Biquad& s : sections) s.run(y);
  std::reverse(y.begin(), y.end());
  for (const Biquad& s : sections) s.run(y);
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(pad),
                             y.begin() + static_cast<std::ptrdiff_t>(pad + n));
}

std::vector<double> differentiate(const std::vector<double>& x, double dt) {
  const std::size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d.front() = (x[1] - x[0]) / dt;
  d.back() = (x[n - 1] - x[n - 2]) / dt;
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (x[k + 1] - x[k - 1]) / (2 * dt);
  return d;
}

MotionLog read_motion_log(const io::CsvTable& table, const prs3::Parameters<double>& robot,
                          const FilterOptions& filter) {
  MotionLog log;
  log.source = table.source;
  const std::size_t n = table.row_count();
  if (n < 10) throw io::CsvError(table.source, "a motion log needs at least 10 rows, got " + std::to_string(n));
  const std::size_t t_col = table.column("t");
  std::vector<std::size_t> h_cols;
  double h_scale = 1.0;
  if (table.find_column("h1")) {
    h_cols = table.columns_of({"h1", "h2", "h3"});
  } else if (table.find_column("enc1")) {
    h_cols = table.columns_of({"enc1", "enc2", "enc3"});
    h_scale = metres_per_count(robot.actuator);  // core/actuator.hpp
  } else {
    throw io::CsvError(table.source, "needs slider positions h1,h2,h3 (m) or encoder counts enc1,enc2,enc3");
  }
  const bool has_F = table.find_column("F1").has_value();
  const bool has_tau = table.find_column("tau1").has_value();
  if (!has_F && !has_tau) {
    throw io::CsvError(table.source, "needs drive forces F1,F2,F3 (N) or motor torques tau1,tau2,tau3 (N.m)");
  }
  const std::vector<std::size_t> F_cols = has_F ? table.columns_of({"F1", "F2", "F3"}) : std::vector<std::size_t>{};
  const std::vector<std::size_t> tau_cols =
      has_tau ? table.columns_of({"tau1", "tau2", "tau3"}) : std::vector<std::size_t>{};
  const bool has_hd = table.find_column("dh1").has_value();
  const bool has_hdd = table.find_column("ddh1").has_value();
  const std::vector<std::size_t> hd_cols = has_hd ? table.columns_of({"dh1", "dh2", "dh3"}) : std::vector<std::size_t>{};
  const std::vector<std::size_t> hdd_cols =
      has_hdd ? table.columns_of({"ddh1", "ddh2", "ddh3"}) : std::vector<std::size_t>{};
  log.t.resize(n);
  log.h.resize(n);
  log.hd.resize(n);
  log.hdd.resize(n);
  if (has_F) log.F.resize(n);
  if (has_tau) log.tau.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::vector<double>& row = table.rows[r];
    log.t[r] = row[t_col];
    for (int i = 0; i < 3; ++i) {
      log.h[r][i] = row[h_cols[i]] * h_scale;
      if (has_F) log.F[r][i] = row[F_cols[i]];
      if (has_tau) log.tau[r][i] = row[tau_cols[i]];
      if (has_hd) log.hd[r][i] = row[hd_cols[i]];
      if (has_hdd) log.hdd[r][i] = row[hdd_cols[i]];
    }
    if (!std::isfinite(log.t[r]) || !log.h[r].allFinite() || (has_F && !log.F[r].allFinite()) ||
        (has_tau && !log.tau[r].allFinite())) {
      throw io::CsvError(table.source, "data row " + std::to_string(r + 1) + ": non-finite t, h, F or tau");
    }
    if (r > 0 && !(log.t[r] > log.t[r - 1])) {
      throw io::CsvError(table.source, "data row " + std::to_string(r + 1) + ": t must increase");
    }
  }
  const double dt = (log.t.back() - log.t.front()) / static_cast<double>(n - 1);
  for (std::size_t r = 1; r < n; ++r) {
    if (std::abs(log.t[r] - log.t[r - 1] - dt) > 0.01 * dt) {
      throw io::CsvError(table.source, "data row " + std::to_string(r + 1) +
                                           ": samples must be evenly spaced (filtering and differentiation "
                                           "assume a fixed rate)");
    }
  }
  if (!has_hd || !has_hdd) {
    log.derivatives_filtered = true;
    for (int i = 0; i < 3; ++i) {
      std::vector<double> x(n);
      for (std::size_t r = 0; r < n; ++r) x[r] = log.h[r][i];
      const std::vector<double> xf = filtfilt_butterworth(x, 1.0 / dt, filter);
      const std::vector<double> v = has_hd ? std::vector<double>() : differentiate(xf, dt);
      std::vector<double> vsrc(n);
      for (std::size_t r = 0; r < n; ++r) vsrc[r] = has_hd ? log.hd[r][i] : v[r];
      const std::vector<double> a = differentiate(has_hd ? filtfilt_butterworth(vsrc, 1.0 / dt, filter) : vsrc, dt);
      for (std::size_t r = 0; r < n; ++r) {
        log.h[r][i] = xf[r];
        if (!has_hd) log.hd[r][i] = v[r];
        if (!has_hdd) log.hdd[r][i] = a[r];
      }
    }
  }
  return log;
}

std::vector<TaskSample> compute_task_motion(const prs3::Model<double>& model, const MotionLog& log) {
  std::vector<TaskSample> out(log.size());
  prs3::Configuration<double> c;
  prs3::VelocityKinematics<double> v;
  prs3::MotionRates<double> rates;
  Mat3<double> J;
  Vec3<double> q = prs3::forward_kinematics_cold_start(model, log.h.front());
  for (std::size_t r = 0; r < log.size(); ++r) {
    const prs3::ForwardKinematicsReport report = prs3::compute_forward_kinematics(model, log.h[r], q, c, J);
    if (report.status != KinematicsStatus::kOk) {
      throw std::runtime_error(log.source + ": data row " + std::to_string(r + 1) +
                               ": forward kinematics failed (" + std::string(to_string(report.status)) +
                               ") for h = (" + std::to_string(log.h[r][0]) + ", " + std::to_string(log.h[r][1]) +
                               ", " + std::to_string(log.h[r][2]) + ") m");
    }
    q = c.q;
    if (prs3::compute_velocity_kinematics(model, c, v) != KinematicsStatus::kOk) {
      throw std::runtime_error(log.source + ": data row " + std::to_string(r + 1) + ": singular pose");
    }
    const Mat3<double> J_inv = v.J_h_q.inverse();
    out[r].q = q;
    out[r].qd = J_inv * log.hd[r];
    prs3::compute_motion_rates(model, c, v, out[r].qd, rates);
    out[r].qdd = J_inv * (log.hdd[r] - rates.hdd_bias);
  }
  return out;
}

}  // namespace pkm::ident
