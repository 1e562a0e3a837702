#pragma once
/// \file latency_histogram.hpp
/// Fixed-bin histogram of durations (wake-up latency, cycle compute time)
/// with percentiles, allocation-free: kBins bins of bin_width_ns each plus an
/// overflow bin; the exact minimum, maximum and mean are kept beside. A
/// percentile is reported as the upper edge of the bin that holds it
/// (resolution = bin width; conservative), or the exact maximum when it falls
/// in the overflow bin or in the maximum's own bin.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "pkm/rt/time.hpp"

namespace pkm::rt {

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 4000;

  explicit LatencyHistogram(Nanoseconds bin_width_ns = 1000) : bin_width_ns_(bin_width_ns) {}

  void clear() {
    counts_.fill(0);
    overflow_ = 0;
    count_ = 0;
    sum_ns_ = 0;
    max_ns_ = 0;
    min_ns_ = std::numeric_limits<Nanoseconds>::max();
  }

  /// Adds one sample (negative values are counted as 0).
  void add(Nanoseconds value_ns) {
    const Nanoseconds v = std::max<Nanoseconds>(value_ns, 0);
    const auto bin = static_cast<std::uint64_t>(v / bin_width_ns_);
    if (bin < kBins) {
      ++counts_[bin];
    } else {
      ++overflow_;
    }
    ++count_;
    sum_ns_ += static_cast<double>(v);
    max_ns_ = std::max(max_ns_, v);
    min_ns_ = std::min(min_ns_, v);
  }

  /// The p-quantile (p in [0, 1]) in ns; 0 when empty.
  Nanoseconds percentile(double p) const {
    if (count_ == 0) return 0;
    // rank = ⌈p n⌉ (nearest-rank definition), at least 1.
    const auto rank = static_cast<std::uint64_t>(std::max(1.0, std::ceil(p * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += counts_[b];
      if (seen >= rank) return std::min(static_cast<Nanoseconds>(b + 1) * bin_width_ns_, max_ns_);
    }
    return max_ns_;
  }

  std::uint64_t count() const { return count_; }
  std::uint64_t overflow() const { return overflow_; }
  Nanoseconds max() const { return max_ns_; }
  Nanoseconds min() const { return count_ ? min_ns_ : 0; }
  double mean_ns() const { return count_ ? sum_ns_ / static_cast<double>(count_) : 0.0; }
  Nanoseconds bin_width() const { return bin_width_ns_; }
  std::uint64_t bin_count(std::size_t b) const { return b < kBins ? counts_[b] : overflow_; }

 private:
  Nanoseconds bin_width_ns_{1000};
  std::array<std::uint64_t, kBins> counts_{};
  std::uint64_t overflow_{0};
  std::uint64_t count_{0};
  double sum_ns_{0};
  Nanoseconds max_ns_{0};
  Nanoseconds min_ns_{std::numeric_limits<Nanoseconds>::max()};
};

}  // namespace pkm::rt
