#include "pkm/rt/watchdog.hpp"

#include <gtest/gtest.h>

namespace pkm::rt {
namespace {

TEST(Watchdog, ZeroesTheCommandOnceTheLoopStallsAndLatches) {
  Watchdog w(10'000'000);
  w.arm(0);
  const Vec3<double> F(10, -20, 30);
  for (Nanoseconds t = 0; t <= 50'000'000; t += 1'000'000) {
    w.kick(t);
    EXPECT_EQ(w.filter(F, t + 500'000), F);
  }
  EXPECT_EQ(w.filter(F, 50'000'000 + 10'000'000), F);  // exactly the timeout: alive
  EXPECT_TRUE(w.filter(F, 50'000'000 + 10'000'001).isZero());
  w.kick(70'000'000);  // a late kick does not re-enable the drive
  EXPECT_TRUE(w.filter(F, 70'000'001).isZero());
  EXPECT_EQ(w.trips(), 1u);
  w.arm(80'000'000);
  EXPECT_EQ(w.filter(F, 80'000'001), F);
}

}  // namespace
}  // namespace pkm::rt
