/// \file closest_name_test.cpp
/// pkm/io/closest_name.hpp and pkm/io/robot_names.hpp: the edit distance on
/// textbook pairs, the typo threshold, and the shipped robots read from
/// config/robots.

#include "pkm/io/closest_name.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "pkm/io/robot_names.hpp"

namespace pkm::io {
namespace {

TEST(ClosestName, EditDistanceOnKnownPairs) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3);  // Levenshtein's example
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(edit_distance("abc", "abc"), 0);
  EXPECT_EQ(edit_distance("wrokspace", "workspace"), 1);  // one swap of neighbours
  EXPECT_EQ(edit_distance("ca", "abc"), 3);                // the restricted form: no edit of a swapped pair
  EXPECT_EQ(edit_distance("--Robot", "--robot"), 0);       // case-blind
  EXPECT_EQ(edit_distance("sim", "ik"), edit_distance("ik", "sim"));
}

TEST(ClosestName, OnlyCloseNamesAreSuggested) {
  const std::vector<std::string> names{"ik", "fk", "workspace", "identify", "id"};
  EXPECT_EQ(closest_name("wrokspace", names), "workspace");
  EXPECT_EQ(closest_name("identfy", names), "identify");
  EXPECT_EQ(closest_name("jk", names), "ik");  // ties go to the first
  EXPECT_EQ(closest_name("plot", names), "");
  EXPECT_EQ(closest_name("plotspace", names), "");  // 4 edits on 9 letters: too far (3 allowed)
}

TEST(RobotNames, ListsTheShippedRobots) {
  const std::string dir = std::string(PKM_SOURCE_DIR) + "/config/robots";
  const std::vector<std::string> names = robot_names({dir, "/nonexistent/robots"});
  std::vector<std::string> expected;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") expected.push_back(entry.path().stem().string());
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
  const std::string message = unknown_robot_message("huang2052", {dir});
  EXPECT_NE(message.find("did you mean 'huang2025'?"), std::string::npos) << message;
  EXPECT_NE(message.find("; shipped robots: chen2021, huang2025"), std::string::npos) << message;
  EXPECT_EQ(unknown_robot_message("x", {}), "'x' is neither a file nor a shipped robot (no shipped robots found)");
}

}  // namespace
}  // namespace pkm::io
