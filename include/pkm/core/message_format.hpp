#pragma once
/// \file message_format.hpp
/// Numbers and text in setup-time messages (parameter checks, workspace
/// reports, loaders): one printf-style formatter, one workspace-failure
/// sentence and one filter for text from outside (printable), so every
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

namespace pkm {

/// `text` fit to echo on a terminal in an error message: printable ASCII and
/// valid UTF-8 kept; control characters (ESC, CR, …), DEL, C1 controls and
/// invalid bytes written as `\xHH`; at most `max_chars` bytes of the result,
/// then "…". Names, keys and values read from files or servers go through
/// this before they reach a message (docs/robustness.md, "echoes").
inline std::string printable(std::string_view text, std::size_t max_chars = 80) {
  std::string out;
  const auto hex = [&out](unsigned char c) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
    out += buffer;
  };
  std::size_t i = 0;
  while (i < text.size()) {
    if (out.size() >= max_chars) {
      out += "…";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence of 2–4 bytes (no overlongs, no surrogates,
    // at most U+10FFFF) is kept; anything else is escaped byte by byte.
    std::size_t length = 0;
    if (c >= 0xC2 && c <= 0xDF) length = 2;
    else if (c >= 0xE0 && c <= 0xEF) length = 3;
    else if (c >= 0xF0 && c <= 0xF4) length = 4;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) {
      valid = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
    }
    if (valid && length >= 3) {
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      if (c == 0xE0 && c1 < 0xA0) valid = false;   // overlong
      if (c == 0xED && c1 >= 0xA0) valid = false;  // surrogate
      if (c == 0xF0 && c1 < 0x90) valid = false;   // overlong
      if (c == 0xF4 && c1 >= 0x90) valid = false;  // above U+10FFFF
    }
    // C1 control characters (U+0080–U+009F) are terminal controls too.
    if (valid && c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0) valid = false;
    if (valid) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      hex(c);
      ++i;
    }
  }
  return out;
}

}  // namespace pkm
