/// \file clock.cpp
#include "pkm/can/clock.hpp"

#include <ctime>

namespace pkm::can {

TimeUs monotonic_us() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return TimeUs(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

}  // namespace pkm::can
