#pragma once
/// \file robot_writer.hpp
/// Writing a 3-PRS robot file (the parametric route of docs/robot-format.md),
/// e.g. the result of identification, so it can be given as --robot anywhere.
/// Numbers are printed with 17 significant digits, so load_robot(save_robot(p))
/// gives p back (angles up to the rad → deg → rad rounding, ≤ 1 ulp).
/// Setup-time only: allocates and throws.

#include <iosfwd>
#include <string>

#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::io {

/// YAML text of `p`; `comment` (may be multi-line) goes at the top as # lines.
std::string robot_yaml(const prs3::Parameters<double>& p, const std::string& comment = "");

/// Writes robot_yaml(p, comment) to `path`, and only what load_robot loads:
/// the text goes to a temporary file beside `path`, is loaded back with
/// load_robot (the loader every command uses), and is renamed onto `path`
/// only then. Throws RobotFileError naming `path` with the loader's key and
/// reason when it does not load (nothing written, an earlier file at `path`
/// untouched, the temporary removed), std::runtime_error naming the path
/// when it cannot be written.
void save_robot(const prs3::Parameters<double>& p, const std::string& path, const std::string& comment = "");

}  // namespace pkm::io
