#pragma once
// `pkm drive-sim --robot huang2025` in the background on 127.0.0.1, port 0
// (any free one): the port is read from its first line. Stopped (SIGTERM, then
// reaped) by the destructor. Shared by the CAN app tests (can_run_test.cpp,
// can_scan_test.cpp).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace pkm::test {

class DriveSimProcess {
 public:
  /// `binary drive-sim --robot huang2025 --listen 127.0.0.1:0 extra...`
  explicit DriveSimProcess(const std::string& binary, const std::vector<std::string>& extra = {}) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    std::vector<std::string> args{binary, "drive-sim", "--robot", "huang2025", "--listen", "127.0.0.1:0"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, binary.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    // "pkm drive-sim: 3 CiA 402 drives (nodes 1-3) on huang2025, socketcand raw mode on 127.0.0.1:PORT"
    std::string text;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (pid_ > 0 && text.find('\n') == std::string::npos && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fds[0], POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[256];
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n <= 0) break;
      text.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    banner_ = text;
    const auto at = text.rfind("127.0.0.1:");
    if (at != std::string::npos) port_ = std::atoi(text.c_str() + at + 10);
  }
  ~DriveSimProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  DriveSimProcess(const DriveSimProcess&) = delete;
  DriveSimProcess& operator=(const DriveSimProcess&) = delete;
  int port() const { return port_; }
  const std::string& banner() const { return banner_; }
  std::string url() const { return "socketcand://127.0.0.1:" + std::to_string(port_); }

 private:
  pid_t pid_{-1};
  int port_{0};
  std::string banner_;
};

}  // namespace pkm::test
