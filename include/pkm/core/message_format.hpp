#pragma once
/// \file message_format.hpp
/// Numbers in setup-time messages (parameter checks, workspace reports): one
/// printf-style formatter, so every message prints its values the same way.
/// Builds a std::string: not for the hot path.

#include <cstdio>
#include <string>

namespace pkm::detail {

/// `value` as %.6g.
inline std::string format_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

/// `pattern` (two double conversions, e.g. "h = %.6g m < %.6g m") with a and b.
inline std::string format_pair(const char* pattern, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

}  // namespace pkm::detail
