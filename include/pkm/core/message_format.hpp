#pragma once
/// \file message_format.hpp
/// Numbers in setup-time messages (parameter checks, workspace reports): one
/// printf-style formatter and one workspace-failure sentence, so every
/// message prints its values the same way.
/// Builds a std::string: not for the hot path.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <string_view>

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

/// What the numbers of a failed workspace check are, for its sentence.
enum class CheckValues : std::uint8_t {
  kNone,            ///< nothing to print beyond the leg
  kSliderBelow,     ///< h < slider_min
  kSliderAbove,     ///< h > slider_max
  kAngle,           ///< an angle above its limit (rad, printed in degrees)
  kAngleMagnitude,  ///< |angle| above its limit, printed as |theta| = …
  kRcond,           ///< reciprocal condition number below its limit
};

/// The sentence of a failed workspace check, e.g. "slider below stroke (leg 2:
/// h = -0.21 m < -0.2 m)", from the reason's name, the leg (0-based, −1 for
/// none) and the offending value and limit. Each mechanism's describe() maps
/// its reasons onto CheckValues and calls this.
inline std::string describe_check(std::string_view reason, int leg, CheckValues values, double value,
                                  double limit) {
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  const std::string text(reason);
  const std::string leg_text = leg >= 0 ? "leg " + std::to_string(leg + 1) + ": " : "";
  switch (values) {
    case CheckValues::kSliderBelow:
      return text + " (" + leg_text + format_pair("h = %.6g m < %.6g m", value, limit) + ")";
    case CheckValues::kSliderAbove:
      return text + " (" + leg_text + format_pair("h = %.6g m > %.6g m", value, limit) + ")";
    case CheckValues::kAngle:
      return text + " (" + leg_text + format_pair("%.6g deg > %.6g deg", value * kDegPerRad, limit * kDegPerRad) + ")";
    case CheckValues::kAngleMagnitude:
      return text + " (" + leg_text +
             format_pair("|theta| = %.6g deg > %.6g deg", std::abs(value) * kDegPerRad, limit * kDegPerRad) + ")";
    case CheckValues::kRcond:
      return text + " (" + format_pair("rcond %.3g < %.3g", value, limit) + ")";
    case CheckValues::kNone:
      break;
  }
  return leg_text.empty() ? text : text + " (" + leg_text.substr(0, leg_text.size() - 2) + ")";
}

}  // namespace pkm::detail
