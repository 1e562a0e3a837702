// Tests for include/pkm/can/fault_injection.hpp: `pkm drive-sim --fault`'s
// strict parser (issue #18, defect 15: each rejected string was accepted).
#include "pkm/can/fault_injection.hpp"

#include <gtest/gtest.h>

namespace pkm::can {
namespace {

TEST(FaultInjection, ParsesAxisTimeAndCode) {
  std::string why;
  const auto f = parse_fault_injection("2@1.5:7121", why);
  ASSERT_TRUE(f.has_value()) << why;
  EXPECT_EQ(f->axis, 2);
  EXPECT_EQ(f->at_s, 1.5);
  EXPECT_EQ(f->code, 0x7121);
  const auto g = parse_fault_injection("0@0", why);
  ASSERT_TRUE(g.has_value()) << why;
  EXPECT_EQ(g->code, 0x2310);  // the default: continuous over-current
}

TEST(FaultInjection, RejectsWhatWasAcceptedBefore) {
  for (const char* bad : {"", "0@nan", "0@-1", "0@inf", "0@1:ZZ", "0@1:FFFFFFFFFF", "0@1:", "3@1", "-1@1", "0@",
                          "@1", "0@1x", "x@1", "0@1:12345"}) {
    std::string why;
    EXPECT_FALSE(parse_fault_injection(bad, why).has_value()) << "'" << bad << "'";
    EXPECT_FALSE(why.empty()) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace pkm::can
