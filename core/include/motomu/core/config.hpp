#pragma once
/// @file config.hpp
/// Strict YAML reading: every config struct parses through `ConfigMap`, which rejects unknown
/// keys, wrong types and out-of-range values with an InputError naming file, line and key.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "motomu/core/error.hpp"

namespace motomu {

/// Loads a YAML file; a missing file, a directory, a syntax error or a key defined twice in one
/// mapping (both lines named) becomes an InputError naming the file.
YAML::Node loadYamlFile(const std::string& path);

/// Resolves `path` relative to the directory of `relative_to_file` unless it is absolute.
std::string resolvePath(const std::string& path, const std::string& relative_to_file);

/// A YAML mapping being read: tracks which keys were consumed so `finish()` can reject unknown
/// ones. `prefix` is the dotted key path of this node ("manoeuvre.sawtooth").
class ConfigMap {
 public:
  ConfigMap(YAML::Node node, std::string file, std::string prefix = "");

  bool has(const std::string& key) const;
  /// Required/optional numbers with an inclusive range check.
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback, double lo = -1e300,
                double hi = 1e300) const;
  double requiredNumber(const std::string& key, double lo, double hi) const;
  int integer(const std::string& key, int fallback, int lo, int hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& choices) const;
  /// A file path, resolved relative to this config file.
  std::string path(const std::string& key, const std::string& fallback = "") const;
  std::vector<double> numberList(const std::string& key) const;
  /// A nested mapping (must be a map).
  ConfigMap map(const std::string& key) const;
  /// The raw node (marks the key as consumed).
  YAML::Node node(const std::string& key) const;
  /// Mark a key as known without reading it.
  void allow(const std::string& key) const;

  /// Throws for the first key that was never read.
  void finish() const;

  /// An InputError at this node (or at `key` within it).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  [[noreturn]] static void failAt(const YAML::Node& node, const std::string& file,
                                  const std::string& key, const std::string& what);

  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }
  const YAML::Node& yaml() const { return node_; }
  std::string qualified(const std::string& key) const;

 private:
  YAML::Node get(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  mutable std::set<std::string> used_;
};

}  // namespace motomu
