#pragma once
/// \file run_setup_error.hpp
/// The error of assembling a run (pkm::runs): a run file, robot or option
/// combination that cannot run, said with the file and the reason, e.g.
/// "config/runs/x.yaml: the reference leaves the workspace at t = 1.250 s: …".
/// Setup time only.

#include <stdexcept>

namespace pkm::runs {

class RunSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pkm::runs
