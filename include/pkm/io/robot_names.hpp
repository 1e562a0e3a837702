#pragma once
/// \file robot_names.hpp
/// The robots shipped in robot directories (config/robots, the install
/// prefix) by name, and the message for a name that is none of them (issue
/// #16): the closest name ("did you mean") and the list.

#include <string>
#include <vector>

namespace pkm::io {

/// The stems of the *.yaml files in `dirs` (a missing directory is skipped),
/// sorted, each once.
std::vector<std::string> robot_names(const std::vector<std::string>& dirs);

/// "'X' is neither a file nor a shipped robot; did you mean 'Y'?" (when one is
/// close) followed by "; shipped robots: a, b, …" from `dirs`.
std::string unknown_robot_message(const std::string& name, const std::vector<std::string>& dirs);

}  // namespace pkm::io
