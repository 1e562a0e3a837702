/// \file linux_runner.cpp
#include "pkm/rt/linux_runner.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace pkm::rt {

namespace {

std::string errno_text(int err, const char* hint) {
  std::string s = "refused: ";
  s += std::strerror(err);
  if (err == EPERM) s += hint;
  if (err == ENOMEM) s += " (RLIMIT_MEMLOCK too small: raise memlock in limits.conf / --ulimit memlock=-1)";
  return s;
}

// A separate function so the compiler cannot drop the touched array.
__attribute__((noinline)) void prefault_stack(std::size_t bytes) {
  volatile unsigned char* stack = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) stack[i] = 0;
}

}  // namespace

std::string SetupReport::to_string() const {
  std::string out;
  for (const auto& s : steps) {
    out += "  " + s.what + ": " + (s.ok ? "ok" : "NOT APPLIED") + (s.detail.empty() ? "" : " — " + s.detail) + "\n";
  }
  return out;
}

SetupReport apply_realtime_options(const RealtimeOptions& o) {
  SetupReport report;
  if (o.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    report.steps.push_back({"CPU affinity " + std::to_string(o.cpu), err == 0,
                            err == 0 ? "" : errno_text(err, " (CPU not in this process's cpuset?)")});
  }
  if (o.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = o.fifo_priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    report.steps.push_back(
        {"SCHED_FIFO priority " + std::to_string(o.fifo_priority), err == 0,
         err == 0 ? "" : errno_text(err, " (needs CAP_SYS_NICE or an rtprio limit: @realtime - rtprio 99)")});
  }
  if (o.lock_memory) {
    const int rc = mlockall(MCL_CURRENT | MCL_FUTURE);
    const int err = rc == 0 ? 0 : errno;
    report.steps.push_back(
        {"mlockall(MCL_CURRENT|MCL_FUTURE)", rc == 0, rc == 0 ? "" : errno_text(err, " (needs CAP_IPC_LOCK)")});
  }
  if (o.prefault_stack_bytes > 0) {
    // Only what the calling thread's stack can hold, with 256 KiB left for the
    // loop (issue #18, defect 3: beyond the stack it segfaulted, whatever
    // `ulimit -s` was).
    std::size_t stack_bytes = 0;
    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) == 0) {
      void* base = nullptr;
      if (pthread_attr_getstack(&attr, &base, &stack_bytes) != 0) stack_bytes = 0;
      pthread_attr_destroy(&attr);
    }
    const std::size_t reserve = 256 * 1024;
    const std::string what = "pre-fault " + std::to_string(o.prefault_stack_bytes / 1024) + " KiB of stack";
    if (stack_bytes == 0 || o.prefault_stack_bytes + reserve > stack_bytes) {
      report.steps.push_back({what, false,
                              "the thread's stack is " + std::to_string(stack_bytes / 1024) +
                                  " KiB; at most that minus 256 KiB can be pre-faulted (skipped)"});
    } else {
      prefault_stack(o.prefault_stack_bytes);
      report.steps.push_back({what, true, ""});
    }
  }
  return report;
}

Nanoseconds monotonic_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Nanoseconds>(ts.tv_sec) * kNanosecondsPerSecond + ts.tv_nsec;
}

void sleep_until(Nanoseconds deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNanosecondsPerSecond);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNanosecondsPerSecond);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace pkm::rt
