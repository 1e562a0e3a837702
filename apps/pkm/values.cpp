/// \file values.cpp
/// The option-value parser of values.hpp.

#include "values.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"

namespace pkm::app {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

const char* unit_hint(Quantity quantity) {
  switch (quantity) {
    case Quantity::kAngle: return "angles are in rad; suffix deg for degrees, e.g. 20deg";
    case Quantity::kLength: return "lengths are in m";
    case Quantity::kNumber: return "a plain number";
  }
  return "";
}

/// parse_value with a bare number read in degrees when `bare_deg`.
double parse(const std::string& text, const std::string& option, Quantity quantity, bool bare_deg) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw UsageError(option + ": '" + text + "' is not a number");
  }
  const std::string unit = text.substr(used);
  if (quantity == Quantity::kAngle && unit == "deg") {
    value *= kRadPerDeg;
  } else if (quantity == Quantity::kAngle && unit.empty() && bare_deg) {
    value *= kRadPerDeg;
  } else if (!(unit.empty() || (quantity == Quantity::kAngle && unit == "rad") ||
               (quantity == Quantity::kLength && unit == "m"))) {
    throw UsageError(option + ": unit '" + unit + "' in '" + text + "' (" + unit_hint(quantity) + ")");
  }
  if (!std::isfinite(value)) throw UsageError(option + ": '" + text + "' is not finite");
  // A bare angle was degrees in `pkm workspace` before issue #16: 45 now reads
  // as 45 rad, more than a turn, which no angle of a pose is. Refused, not
  // silently taken.
  if (quantity == Quantity::kAngle && std::abs(value) > 2 * std::numbers::pi) {
    // Only a bare number read as radians can be degrees written without the
    // suffix; a value with a unit, or one read as degrees, is just too large.
    if (unit.empty() && !bare_deg) {
      throw UsageError(option + ": '" + text + "' is more than a full turn; a bare angle is in rad (write " +
                       text + "deg for degrees)");
    }
    throw UsageError(option + ": '" + text + "' is more than a full turn (|angle| <= 360deg)");
  }
  return value;
}

}  // namespace

double parse_value(const std::string& text, const std::string& option, Quantity quantity) {
  return parse(text, option, quantity, false);
}

io::GridAxis parse_range(const std::string& text, const std::string& option, Quantity quantity) {
  const std::size_t first = text.find(':');
  const std::size_t second = first == std::string::npos ? first : text.find(':', first + 1);
  if (second == std::string::npos || text.find(':', second + 1) != std::string::npos) {
    throw UsageError(option + ": '" + text + "' is not START:STOP:N");
  }
  io::GridAxis axis;
  axis.start = parse_value(text.substr(0, first), option, quantity);
  axis.stop = parse_value(text.substr(first + 1, second - first - 1), option, quantity);
  const std::string count = text.substr(second + 1);
  char* end = nullptr;
  const long n = std::strtol(count.c_str(), &end, 10);
  if (count.empty() || *end != '\0' || n < 1 || n > 100000) {
    throw UsageError(option + ": N = '" + count + "' must be an integer from 1 to 100000");
  }
  axis.count = static_cast<int>(n);
  return axis;
}

Vec3<double> parse_triple(const std::string& text, const std::string& option,
                          const std::array<Quantity, 3>& quantities) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  for (std::size_t comma = text.find(','); ; comma = text.find(',', begin)) {
    items.push_back(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (items.size() != 3) {
    throw UsageError(option + ": expected three comma-separated values, got '" + text + "'");
  }
  Vec3<double> v;
  for (int i = 0; i < 3; ++i) v[i] = parse_value(items[i], option, quantities[i]);
  return v;
}

CLI::Validator si_number(Quantity quantity, bool bare_unit_deg) {
  const char* name = quantity == Quantity::kAngle ? (bare_unit_deg ? "DEG" : "ANGLE")
                     : quantity == Quantity::kLength ? "LENGTH"
                                                     : "NUMBER";
  return CLI::Validator(
      [quantity, bare_unit_deg](std::string& text) -> std::string {
        try {
          const double value = parse(text, "", quantity, bare_unit_deg);
          char buffer[40];
          std::snprintf(buffer, sizeof buffer, "%.17g", value);
          text = buffer;
        } catch (const UsageError& e) {
          std::string why = e.what();
          return why.rfind(": ", 0) == 0 ? why.substr(2) : why;
        }
        return {};
      },
      name);
}

}  // namespace pkm::app
