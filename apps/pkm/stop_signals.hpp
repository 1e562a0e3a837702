#pragma once
/// \file stop_signals.hpp
/// SIGINT/SIGTERM for the long-running subcommands (`pkm run`, `pkm
/// drive-sim`; issue #18): the handler only stores lock-free atomics, the
/// command reads g_stop_requested once per cycle and stops cleanly; the exit
/// code is then 128 + g_stop_signal.

#include <atomic>
#include <csignal>

namespace pkm::app {

/// SIGINT/SIGTERM stop the run at the next cycle (issue #18, defect 8): the
/// handler only stores; the loop reads the flag once per cycle, latches
/// kStopRequested, the drives get their quick stop, whole rows are flushed
/// and the summary printed; the exit code is 128 + the signal.
inline std::atomic<bool> g_stop_requested{false};
inline std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" inline void on_stop_signal(int signo) {
  g_stop_signal.store(signo, std::memory_order_relaxed);
  g_stop_requested.store(true, std::memory_order_release);  // publishes g_stop_signal to the acquire load
}

/// Installs the handlers from the start of the command (before the drives are
/// enabled) and restores the previous ones. SA_RESETHAND: a second signal
/// takes the default action (a user pressing Ctrl-C twice means it).
class StopSignals {
 public:
  StopSignals() {
    g_stop_requested.store(false);
    g_stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace pkm::app
