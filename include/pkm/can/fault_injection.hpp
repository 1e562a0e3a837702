#pragma once
/// \file fault_injection.hpp
/// The drive-fault injection of the simulated drives (`pkm drive-sim --fault
/// AXIS@SECONDS[:HEXCODE]`): which axis faults, when (SYNC time), and the
/// CiA 402 error code (0x603F) it reports. Parsed strictly at setup: an
/// axis 0..2, a finite time ≥ 0 s, an optional code of 1–4 hex digits, and
/// nothing else (issue #18, defect 15: `0@nan`, `0@-1`, `:ZZ`, a 10-digit
/// code and an empty string were accepted or silently changed).

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace pkm::can {

struct FaultInjection {
  int axis{0};                    ///< 0..2
  double at_s{0};                 ///< SYNC time of the fault, s
  std::uint16_t code{0x2310};     ///< 0x603F error code (default: continuous over-current)
};

/// Parses `AXIS@SECONDS[:HEXCODE]`; on failure `why` says what is wrong.
inline std::optional<FaultInjection> parse_fault_injection(std::string_view text, std::string& why) {
  FaultInjection f;
  const auto at = text.find('@');
  if (text.empty() || at == std::string_view::npos) {
    why = text.empty() ? "empty" : "no '@' between AXIS and SECONDS";
    return std::nullopt;
  }
  const std::string_view axis = text.substr(0, at);
  std::string_view rest = text.substr(at + 1);
  std::string_view code;
  if (const auto colon = rest.find(':'); colon != std::string_view::npos) {
    code = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
    if (code.empty()) {
      why = "the code after ':' is empty";
      return std::nullopt;
    }
  }
  auto [pa, ea] = std::from_chars(axis.data(), axis.data() + axis.size(), f.axis);
  if (axis.empty() || ea != std::errc() || pa != axis.data() + axis.size() || f.axis < 0 || f.axis > 2) {
    why = "AXIS must be 0, 1 or 2";
    return std::nullopt;
  }
  auto [pt, et] = std::from_chars(rest.data(), rest.data() + rest.size(), f.at_s);
  if (rest.empty() || et != std::errc() || pt != rest.data() + rest.size() || !std::isfinite(f.at_s) || f.at_s < 0) {
    why = "SECONDS must be a finite number >= 0";
    return std::nullopt;
  }
  if (!code.empty()) {
    unsigned value = 0;
    auto [pc, ec] = std::from_chars(code.data(), code.data() + code.size(), value, 16);
    if (code.size() > 4 || ec != std::errc() || pc != code.data() + code.size()) {
      why = "HEXCODE must be 1 to 4 hex digits (a 16-bit error code)";
      return std::nullopt;
    }
    f.code = static_cast<std::uint16_t>(value);
  }
  return f;
}

}  // namespace pkm::can
