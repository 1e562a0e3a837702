#pragma once
/// \file config_error.hpp
/// The error of the YAML files of pkm::runs (run files, bus descriptions):
/// "<file>:<line>: key '<key>': <reason>", the key kept for callers.

#include <stdexcept>
#include <string>

namespace pkm::runs {

class RunConfigError : public std::runtime_error {
 public:
  RunConfigError(std::string file, std::string key, std::string reason, int line = 0);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace pkm::runs
