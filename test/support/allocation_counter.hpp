#pragma once
/// \file allocation_counter.hpp
/// Counts every heap allocation made through global operator new/delete and
/// malloc-family calls that go through them (glibc 2.36 has no malloc hooks, so
/// the test binary replaces operator new/delete; see allocation_counter.cpp).
///
///   pkm::test::AllocationCounter counter;   // starts counting
///   hot_path_call();
///   EXPECT_EQ(counter.allocations(), 0);

#include <cstddef>

namespace pkm::test {

/// Number of operator-new calls since the process started.
std::size_t total_allocations();

class AllocationCounter {
 public:
  AllocationCounter() : start_(total_allocations()) {}
  std::size_t allocations() const { return total_allocations() - start_; }
  void reset() { start_ = total_allocations(); }

 private:
  std::size_t start_;
};

}  // namespace pkm::test
