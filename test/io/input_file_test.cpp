/// \file input_file_test.cpp
/// pkm/io/input_file.hpp: the input policy's file rules (issue #18, defects
/// 12 and 16): regular files only, a size cap, a dropped BOM, printable echoes.

#include "pkm/io/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pkm/io/csv.hpp"
#include "pkm/io/robot_file.hpp"

namespace pkm::io {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("pkm_input_file_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string reason_of(const std::string& path, std::size_t max_bytes, StdinPolicy policy = StdinPolicy::kRefuse) {
  try {
    read_input_file(path, max_bytes, policy);
  } catch (const InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find(e.file()), std::string::npos);
    return e.reason();
  }
  ADD_FAILURE() << "no InputFileError for " << path;
  return {};
}

TEST(InputFile, ReadsARegularFileAndDropsTheBom) {
  const auto path = scratch("bom.txt");
  std::ofstream(path) << "\xEF\xBB\xBFhello\n";
  EXPECT_EQ(read_input_file(path.string(), 100), "hello\n");
  std::ofstream(path, std::ios::trunc) << "plain";
  EXPECT_EQ(read_input_file(path.string(), 100), "plain");
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  EXPECT_NE(reason_of("/nonexistent/x.yaml", 100).find("cannot open (No such file or directory)"), std::string::npos);
  // A directory: yaml-cpp read it as an empty document ("got nothing (null)").
  EXPECT_EQ(reason_of(std::filesystem::temp_directory_path().string(), 100), "is a directory, not a regular file");
  // /dev/zero grew to 3 GB; a device is refused before it is read.
  EXPECT_EQ(reason_of("/dev/zero", 100), "is a character device, not a regular file");
  // A FIFO blocked forever in open(); refused without opening it.
  const auto fifo = scratch("fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(reason_of(fifo.string(), 100), "is a FIFO, not a regular file");
  EXPECT_NE(reason_of("-", 100).find("standard input ('-') is not accepted"), std::string::npos);
}

TEST(InputFile, RefusesAFileAboveTheCap) {
  const auto path = scratch("big.txt");
  std::ofstream(path) << std::string(101, 'x');
  EXPECT_NE(reason_of(path.string(), 100).find("is 101 bytes, larger than the limit of 100 bytes"), std::string::npos);
  EXPECT_EQ(read_input_file(path.string(), 101).size(), 101u);
}

TEST(InputFile, LoadersUseThePolicy) {
  try {
    load_robot(std::filesystem::temp_directory_path().string());
    ADD_FAILURE() << "a directory loaded as a robot";
  } catch (const RobotFileError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  const auto big = scratch("big.yaml");
  std::ofstream(big) << std::string(kMaxYamlFileBytes + 1, '#');
  try {
    load_robot(big.string());
    ADD_FAILURE() << "a 1 MiB + 1 robot file loaded";
  } catch (const RobotFileError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit of 1 MiB"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_csv("/dev/zero"), CsvError);
}

TEST(Printable, EscapesControlsAndInvalidBytesKeepsUtf8) {
  EXPECT_EQ(printable("plain text"), "plain text");
  EXPECT_EQ(printable("\x1b[2J"), "\\x1B[2J");
  EXPECT_EQ(printable("a\rb\nc\x7f"), "a\\x0Db\\x0Ac\\x7F");
  EXPECT_EQ(printable("m²·s"), "m²·s");                  // valid UTF-8 kept
  EXPECT_EQ(printable("\xC0\xAF"), "\\xC0\\xAF");         // overlong '/'
  EXPECT_EQ(printable("\xC2\x9B"), "\\xC2\\x9B");         // C1 CSI
  EXPECT_EQ(printable("\xE2\x82"), "\\xE2\\x82");         // truncated
  EXPECT_EQ(printable(std::string(100, 'a'), 10), std::string(10, 'a') + "…");
}

}  // namespace
}  // namespace pkm::io
