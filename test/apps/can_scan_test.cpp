/// \file can_scan_test.cpp
/// `pkm can-scan --can URL` as a user runs it: against `pkm drive-sim` on a
/// free loopback port (three drives, nodes 1–3), against a socketcand hub with
/// nobody on it, and against a port where nothing listens — each with its exit
/// code (0 nodes found, 1 none answered, 2 the link cannot be opened), a clear
/// message and in bounded time.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "drive_sim_process.hpp"
#include "pkm/can/socketcand_server.hpp"
#include "run_pkm.hpp"

namespace pkm::app {
namespace {

namespace fs = std::filesystem;
using test::RunResult;

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(PKM_APP_TEST_WORK_DIR) / "can_scan" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunResult pkm(const std::vector<std::string>& args, const fs::path& dir) {
  return test::run_binary(PKM_BINARY, args, dir, "timeout 60 ");
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(CanScan, ListsTheThreeDrivesOfDriveSim) {
  const test::DriveSimProcess sim(PKM_BINARY);
  ASSERT_GT(sim.port(), 0) << "drive-sim did not report its port: " << sim.banner();
  const RunResult r = pkm({"can-scan", "--can", sim.url()}, work_dir("drive_sim"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<std::string> found = lines(r.out);
  ASSERT_EQ(found.size(), 3u) << r.out;
  for (int k = 0; k < 3; ++k) {
    const std::string& line = found[static_cast<std::size_t>(k)];
    EXPECT_EQ(line.rfind("node " + std::to_string(k + 1) + ": ", 0), 0u) << line;
    EXPECT_NE(line.find("device type 0x00020192 (CiA 402 drive, servo)"), std::string::npos) << line;
    EXPECT_NE(line.find("vendor 0x504B4D00 product 0x53494D31 revision 0x00010000 serial 0x0000000" +
                        std::to_string(k + 1)),
              std::string::npos)
        << line;
    EXPECT_NE(line.find("modes csp csv cst hm"), std::string::npos) << line;
    EXPECT_NE(line.find("name 'pkm simulated CiA 402 drive'"), std::string::npos) << line;
  }
  EXPECT_NE(r.err.find("3 nodes answered"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanScan, ProbesOnlyTheNodesAsked) {
  const test::DriveSimProcess sim(PKM_BINARY);
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const RunResult r = pkm({"can-scan", "--can", sim.url(), "--nodes", "2-10", "--timeout-ms", "20"},
                          work_dir("range"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<std::string> found = lines(r.out);
  ASSERT_EQ(found.size(), 2u) << r.out;
  EXPECT_EQ(found[0].rfind("node 2: ", 0), 0u) << found[0];
  EXPECT_EQ(found[1].rfind("node 3: ", 0), 0u) << found[1];
}

TEST(CanScan, ABusWithNobodyOnItExitsOne) {
  can::SocketcandServer hub("127.0.0.1", 0);
  std::atomic<bool> done{false};
  std::thread service([&] {
    can::Frame f;
    while (!done.load()) {
      hub.service(5);
      while (hub.receive(f, nullptr)) {}
    }
  });
  const std::string url = "socketcand://127.0.0.1:" + std::to_string(hub.port());
  const RunResult r = pkm({"can-scan", "--can", url}, work_dir("nobody"));
  done = true;
  service.join();
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("no node answered on " + url), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanScan, NothingListeningOnThePortExitsTwoNamingTheLink) {
  // A port that is bound but not listening: connect() is refused, and nobody can take it meanwhile.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const std::string url = "socketcand://127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  const RunResult r = pkm({"can-scan", "--can", url}, work_dir("refused"));
  ::close(fd);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("pkm can-scan: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--can " + url), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("connect: Connection refused"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

}  // namespace
}  // namespace pkm::app
