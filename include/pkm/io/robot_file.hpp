#pragma once
/// \file robot_file.hpp
/// Loading a robot description: a YAML file in config/robots/ that gives the
/// geometry parametrically or points at a URDF (docs/robot-format.md).
/// Setup-time only: allocates and throws RobotFileError.

#include <stdexcept>
#include <string>

#include "pkm/delta/model.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::io {

enum class Mechanism { kPrs3, kLinearDelta3 };

/// A malformed or inconsistent robot file: names the file, the key (or URDF
/// element) and what is wrong. what() reads
/// "<file>:<line>: key '<key>': <reason>" (line and key left out when unknown).
class RobotFileError : public std::runtime_error {
 public:
  /// `line` is 1-based, 0 when not known.
  RobotFileError(std::string file, std::string key, std::string reason, int line = 0);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }
  int line() const { return line_; }

 private:
  std::string file_, key_, reason_;
  int line_{0};
};

struct RobotDescription {
  std::string name;         ///< file stem, e.g. "huang2025"
  std::string source_path;  ///< the YAML file it came from
  std::string urdf_path;    ///< the URDF it pointed at, empty for parametric files
  Mechanism mechanism{Mechanism::kPrs3};
  prs3::Parameters<double> prs3{};    ///< valid when mechanism == kPrs3
  delta::Parameters<double> delta{};  ///< valid when mechanism == kLinearDelta3
};

/// Reads, validates and returns the robot at `yaml_path`. Throws RobotFileError.
RobotDescription load_robot(const std::string& yaml_path);

/// Parses robot YAML text (for tests); `file_label` names it in errors.
RobotDescription load_robot_from_string(const std::string& yaml_text,
                                        const std::string& file_label);

}  // namespace pkm::io
