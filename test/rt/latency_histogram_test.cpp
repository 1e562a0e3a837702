#include "pkm/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "allocation_counter.hpp"

namespace pkm::rt {
namespace {

TEST(LatencyHistogram, PercentilesMatchSortedSamplesWithinOneBin) {
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> dist(3.0, 1.0);  // µs-ish, long tail
  LatencyHistogram h(1000);
  std::vector<Nanoseconds> samples;
  for (int i = 0; i < 50000; ++i) {
    const auto v = static_cast<Nanoseconds>(dist(rng) * 1000);
    samples.push_back(v);
  }
  test::AllocationCounter counter;
  for (Nanoseconds v : samples) h.add(v);
  EXPECT_EQ(counter.allocations(), 0u);
  std::sort(samples.begin(), samples.end());
  for (double p : {0.5, 0.9, 0.99, 0.999}) {
    const auto rank = static_cast<std::size_t>(std::ceil(p * samples.size()));
    const Nanoseconds exact = samples[rank - 1];
    const Nanoseconds got = h.percentile(p);
    EXPECT_GE(got, exact) << p;  // the bin's upper edge
    EXPECT_LE(got - exact, 1000) << p;
  }
  EXPECT_EQ(h.max(), samples.back());
  EXPECT_EQ(h.percentile(1.0), samples.back());
  EXPECT_EQ(h.count(), samples.size());
}

TEST(LatencyHistogram, OverflowBinReportsTheExactMaximum) {
  LatencyHistogram h(1000);
  h.add(500);
  h.add(10'000'000'000);  // 10 s: beyond the 4 ms range
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.percentile(1.0), 10'000'000'000);
  EXPECT_EQ(h.percentile(0.5), 1000);
}

}  // namespace
}  // namespace pkm::rt
