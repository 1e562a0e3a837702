#pragma once
/// \file yaml_reader.hpp
/// The schema walk shared by the YAML loaders of pkm::runs (run files,
/// run_config.cpp; bus descriptions, bus_config.cpp): typed reads that throw
/// RunConfigError naming the file, the line and the key, duplicate- and
/// unknown-key detection. Internal to src/runs (not installed).

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "pkm/core/types.hpp"
#include "pkm/runs/run_config.hpp"

namespace pkm::runs::detail {

inline int line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

class Reader {
 public:
  Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& reason, const YAML::Node& at) const {
    throw RunConfigError(file_, key, reason, line_of(at));
  }

  /// Rejects duplicate keys (YAML keeps both and a lookup finds the first, so a
  /// second `controller:` would be ignored) and keys not in `allowed`.
  void check_keys(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(prefix, "must be a mapping", map);
    std::map<std::string, int> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(prefix.empty() ? "(top level)" : prefix, "keys must be plain words", kv.first);
      const auto k = kv.first.as<std::string>();
      const std::string path = prefix.empty() ? k : prefix + "." + k;
      if (const auto it = seen.find(k); it != seen.end()) {
        fail(path, "duplicate key (first at line " + std::to_string(it->second) + ")", kv.first);
      }
      seen.emplace(k, line_of(kv.first));
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(prefix.empty() ? k : prefix + "." + k, "unknown key (allowed: " + list + ")", kv.first);
      }
    }
  }

  double number(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a number", n);
    }
  }
  double number(const YAML::Node& map, const std::string& name, const std::string& prefix, double fallback) const {
    const YAML::Node n = child(map, name, prefix);
    return n ? number(n, prefix + name) : fallback;
  }
  bool boolean(const YAML::Node& map, const std::string& name, const std::string& prefix, bool fallback) const {
    const YAML::Node n = child(map, name, prefix);
    if (!n) return fallback;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(prefix + name, "must be true or false", n);
    }
  }
  std::string text(const YAML::Node& map, const std::string& name, const std::string& prefix,
                   const std::string& fallback) const {
    const YAML::Node n = child(map, name, prefix);
    if (!n) return fallback;
    if (!n.IsScalar()) fail(prefix + name, "must be a string", n);
    return n.as<std::string>();
  }
  /// A scalar (same on all three axes) or a list of three numbers.
  Vec3<double> vec3(const YAML::Node& map, const std::string& name, const std::string& prefix,
                    const Vec3<double>& fallback, double scale = 1) const {
    const YAML::Node n = child(map, name, prefix);
    if (!n) return fallback;
    if (n.IsScalar()) return Vec3<double>::Constant(number(n, prefix + name) * scale);
    if (!n.IsSequence() || n.size() != 3) fail(prefix + name, "must be a number or a list of 3 numbers", n);
    Vec3<double> v;
    for (int i = 0; i < 3; ++i) v[i] = number(n[i], prefix + name + "[" + std::to_string(i) + "]") * scale;
    return v;
  }
  double positive(const YAML::Node& map, const std::string& name, const std::string& prefix, double fallback) const {
    const double v = number(map, name, prefix, fallback);
    if (!(v > 0) || !std::isfinite(v)) fail(prefix + name, "must be a finite number > 0 (got " + std::to_string(v) + ")", map[name] ? map[name] : map);
    return v;
  }

  /// A whole number in [lo, hi], for the integer settings: a value outside its
  /// type's range (timing.cpu: 1e300) was cast with undefined behaviour (fuzz_run_file).
  long long whole(const YAML::Node& map, const std::string& name, const std::string& prefix, long long fallback,
                  long long lo, long long hi) const {
    const double v = number(map, name, prefix, static_cast<double>(fallback));
    if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v))
      fail(prefix + name, "must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi),
           map[name] ? map[name] : map);
    return static_cast<long long>(v);
  }

  const std::string& file() const { return file_; }

 private:
  /// `map[name]` of a section `prefix` ("controller."), which must be a
  /// mapping: yaml-cpp throws its own BadSubscript for a key looked up in a
  /// scalar (`controller: pid`), which named neither the file nor the key.
  YAML::Node child(const YAML::Node& map, const std::string& name, const std::string& prefix) const {
    if (!map.IsMap()) fail(prefix.empty() ? "(top level)" : prefix.substr(0, prefix.size() - 1), "must be a mapping", map);
    return map[name];
  }

  std::string file_;
};

}  // namespace pkm::runs::detail
