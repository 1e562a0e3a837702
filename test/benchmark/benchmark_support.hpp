#pragma once
// Setup checks of the benchmarks: a fixed pose or state outside the workspace
// is a broken benchmark, not a measurement, so it stops the binary.
#include <cstdio>
#include <cstdlib>

#include "pkm/core/status.hpp"

namespace pkm::bench {

inline void require_ok(KinematicsStatus status, const char* what) {
  if (status != KinematicsStatus::kOk) {
    std::fprintf(stderr, "benchmark setup failed: %s: %s\n", what, to_string(status).data());
    std::abort();
  }
}

}  // namespace pkm::bench
