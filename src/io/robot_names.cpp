/// \file robot_names.cpp
/// The shipped robot names and the unknown-robot message of robot_names.hpp.

#include "pkm/io/robot_names.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "pkm/core/message_format.hpp"
#include "pkm/io/closest_name.hpp"

namespace pkm::io {

std::vector<std::string> robot_names(const std::vector<std::string>& dirs) {
  std::vector<std::string> names;
  for (const std::string& dir : dirs) {
    std::error_code error;
    for (std::filesystem::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
      if (it->path().extension() == ".yaml" && it->is_regular_file(error)) names.push_back(it->path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string unknown_robot_message(const std::string& name, const std::vector<std::string>& dirs) {
  const std::vector<std::string> names = robot_names(dirs);
  const std::string stem = name.ends_with(".yaml") ? name.substr(0, name.size() - 5) : name;
  const std::string guess = closest_name(stem, names);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return "'" + printable(name) + "' is neither a file nor a shipped robot" +
         (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
         (list.empty() ? std::string(" (no shipped robots found)") : "; shipped robots: " + list);
}

}  // namespace pkm::io
