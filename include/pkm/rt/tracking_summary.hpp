#pragma once
/// \file tracking_summary.hpp
/// Tracking statistics of a run, accumulated record by record (non-real-time,
/// in the writer thread): RMS and max |error| per axis, peak |slider force|
/// and |motor torque|, and the settling time per axis.
///
/// Error: plant truth − reference when the record carries a finite truth
/// (simulation), else estimate − reference (drives on a bus know only their
/// encoders); from_truth() says which one the statistics are of.
/// Settling time of axis i: the first time after which |eᵢ| stays within the
/// band max(band_fraction · |eᵢ(0)|, absolute_bandᵢ) to the end of the run
/// (0 if it never leaves it). An axis whose last |eᵢ| is outside the band has
/// not settled: settled() says so, and its settling_time() is then the run
/// length, not a settling time (print "not settled"). Defaults: 2 % of the
/// initial error, absolute 10 µm (lengths) / 1e-4 rad (angles).

#include <algorithm>
#include <array>
#include <cmath>

#include "pkm/core/types.hpp"
#include "pkm/rt/cycle_record.hpp"

namespace pkm::rt {

class TrackingSummary {
 public:
  TrackingSummary() = default;
  TrackingSummary(const Vec3<double>& absolute_band, double band_fraction)
      : absolute_band_(absolute_band), band_fraction_(band_fraction) {}

  void add(const CycleRecord& r) {
    const bool truth = r.q_true.allFinite();
    const Vec3<double> e = truth ? Vec3<double>(r.q_true - r.q_ref) : r.error;
    truth_count_ += truth ? 1 : 0;
    if (count_ == 0) {
      e0_ = e;
      for (int i = 0; i < 3; ++i) band_[i] = std::max(band_fraction_ * std::abs(e[i]), absolute_band_[i]);
    }
    ++count_;
    for (int i = 0; i < 3; ++i) {
      const double a = std::abs(e[i]);
      sum_sq_[i] += a * a;
      max_[i] = std::max(max_[i], a);
      if (a > band_[i]) settle_[i] = r.t_s + dt_guess(r.t_s);
      settled_[i] = a <= band_[i];
      peak_force_ = std::max(peak_force_, std::abs(r.force_N[i]));
      peak_torque_ = std::max(peak_torque_, std::abs(r.torque_Nm[i]));
    }
    last_t_ = r.t_s;
  }

  std::size_t count() const { return count_; }
  /// Every record had a plant truth (else some or all errors are estimate − reference).
  bool from_truth() const { return count_ > 0 && truth_count_ == count_; }
  /// Records whose error was plant truth − reference.
  std::size_t truth_count() const { return truth_count_; }
  Vec3<double> rms() const { return count_ ? Vec3<double>((sum_sq_ / double(count_)).cwiseSqrt()) : Vec3<double>::Zero(); }
  const Vec3<double>& max_abs() const { return max_; }
  /// Per axis: the time after which |eᵢ| stayed within band(); meaningful
  /// only where settled() (else the run length).
  const Vec3<double>& settling_time() const { return settle_; }
  /// Per axis: the last record's |eᵢ| is within band() (false before any record).
  const std::array<bool, 3>& settled() const { return settled_; }
  const Vec3<double>& band() const { return band_; }
  const Vec3<double>& initial_error() const { return e0_; }
  double peak_force() const { return peak_force_; }
  double peak_torque() const { return peak_torque_; }

 private:
  double dt_guess(double t) const { return count_ > 1 ? t - last_t_ : 0.0; }
  Vec3<double> absolute_band_{1e-5, 1e-4, 1e-4};
  double band_fraction_{0.02};
  Vec3<double> band_{Vec3<double>::Zero()}, e0_{Vec3<double>::Zero()};
  Vec3<double> sum_sq_{Vec3<double>::Zero()}, max_{Vec3<double>::Zero()}, settle_{Vec3<double>::Zero()};
  double peak_force_{0}, peak_torque_{0}, last_t_{0};
  std::array<bool, 3> settled_{false, false, false};
  std::size_t count_{0};
  std::size_t truth_count_{0};
};

}  // namespace pkm::rt
