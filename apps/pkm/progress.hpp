#pragma once
/// \file progress.hpp
/// The one progress line of the `pkm` commands that can take over a second
/// (issue #16): "pkm excite: 42% (168/400 steps), 3.1 s" rewritten in place
/// with \r on stderr, cleared at the end. Shown only when stdout and stderr
/// are terminals (a pipe or a file gets nothing); PKM_PROGRESS=1 forces it on
/// (tests, logs), PKM_PROGRESS=0 off.

#include <chrono>
#include <string>

namespace pkm::app {

class ProgressLine {
 public:
  /// `label`: the command, e.g. "pkm excite".
  explicit ProgressLine(std::string label);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `fraction` of the work done (clamped to [0, 1]); `detail` e.g.
  /// "168/400 steps". Redraws at most 10 times a second (and at 100 %).
  void update(double fraction, const std::string& detail = {});
  /// Clears the line (also done by the destructor).
  void finish();
  /// Whether the line is drawn at all (terminals or PKM_PROGRESS=1).
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  bool enabled_{false};
  bool forced_{false};
  bool drawn_{false};
  std::size_t width_{0};
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace pkm::app
