#pragma once
/// \file values.hpp
/// The one parser of option values for every `pkm` subcommand (issue #16,
/// "one command line"): a number with an optional unit suffix, a range
/// START:STOP:N, a comma-separated triple. Units are SI: a bare angle is in
/// radians, `deg` marks degrees (`20deg`), `rad` may be written; a bare length
/// is in metres, `m` may be written. docs/cli.md describes the syntax.

#include <array>
#include <string>

#include <CLI/CLI.hpp>

#include "pkm/core/types.hpp"
#include "pkm/io/kinematics_table.hpp"

namespace pkm::app {

/// What a value measures: which suffixes it takes and what a bare number means.
enum class Quantity {
  kAngle,   ///< rad; suffix `deg` for degrees, `rad` allowed
  kLength,  ///< m; suffix `m` allowed
  kNumber,  ///< no unit (a count, a time given in the option's unit)
};

/// `text` as a finite number in SI units (rad, m). Throws UsageError naming
/// `option` for text that is not a number, an unknown suffix or a non-finite value.
double parse_value(const std::string& text, const std::string& option, Quantity quantity);

/// START:STOP:N with START and STOP as parse_value reads them and N an
/// integer from 1 to 100000. Throws UsageError naming `option`.
io::GridAxis parse_range(const std::string& text, const std::string& option, Quantity quantity);

/// A,B,C (three comma-separated values, each with its own quantity), e.g. a
/// pose z,alpha,beta: {kLength, kAngle, kAngle}. Throws UsageError naming `option`.
Vec3<double> parse_triple(const std::string& text, const std::string& option,
                          const std::array<Quantity, 3>& quantities);

/// A CLI11 transform that rewrites a scalar value to its SI number at parse
/// time (so a bad value is refused before any work): `20deg` → 0.349…;
/// `bare_unit_deg` makes a bare number degrees (the deprecated `--alpha-deg`
/// spellings only).
CLI::Validator si_number(Quantity quantity, bool bare_unit_deg = false);

}  // namespace pkm::app
