#pragma once
/// \file bus_config_yaml.hpp
/// The bus-description reader on a YAML node, for a bus file and for the
/// `can:` section of a run file (internal to src/runs).

#include <yaml-cpp/yaml.h>

#include <string>

#include "pkm/runs/bus_config.hpp"

namespace pkm::runs::detail {

/// `node` is the bus description (a mapping); keys are reported under `prefix` ("" or "can.").
BusDescription read_bus_description(const YAML::Node& node, const std::string& file, const std::string& prefix,
                                    const std::string& base_dir, const BusContext& context);

}  // namespace pkm::runs::detail
