/// \file progress.cpp
/// The progress line of progress.hpp.

#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace pkm::app {

ProgressLine::ProgressLine(std::string label)
    : label_(std::move(label)), start_(std::chrono::steady_clock::now()), last_draw_(start_) {
  const char* setting = std::getenv("PKM_PROGRESS");
  if (setting != nullptr && std::strcmp(setting, "1") == 0) {
    enabled_ = forced_ = true;
  } else if (setting != nullptr && std::strcmp(setting, "0") == 0) {
    enabled_ = false;
  } else {
    enabled_ = ::isatty(STDOUT_FILENO) == 1 && ::isatty(STDERR_FILENO) == 1;
  }
}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(double fraction, const std::string& detail) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  fraction = std::clamp(fraction, 0.0, 1.0);
  const bool done = fraction >= 1.0;
  if (drawn_ && !done && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  char line[256];
  const int n = std::snprintf(line, sizeof line, "%s: %3.0f%%%s%s%s, %.1f s", label_.c_str(), 100 * fraction,
                              detail.empty() ? "" : " (", detail.c_str(), detail.empty() ? "" : ")", elapsed_s);
  const std::size_t length = n > 0 ? std::min<std::size_t>(std::size_t(n), sizeof line - 1) : 0;
  // Pad over a longer previous line.
  std::fprintf(stderr, "\r%s%*s", line, int(width_ > length ? width_ - length : 0), "");
  std::fflush(stderr);
  width_ = std::max(width_, length);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (!drawn_) return;
  if (forced_) {
    std::fputc('\n', stderr);  // keep the last state in a log
  } else {
    std::fprintf(stderr, "\r%*s\r", int(width_), "");
  }
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace pkm::app
