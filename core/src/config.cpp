/// @file config.cpp
#include "motomu/core/config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace motomu {

namespace {
int lineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string describe(const YAML::Node& node) {
  try {
    if (node.IsScalar()) return "'" + node.Scalar() + "'";
  } catch (...) {
  }
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  if (node.IsNull()) return "nothing";
  return "an unreadable value";
}

bool parseDouble(const std::string& text, double& out) {
  if (text.empty()) return false;
  // YAML spellings of the non-finite values parse, so that they are reported as non-finite.
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    out = std::nan("");
    return true;
  }
  if (text == ".inf" || text == "+.inf" || text == ".Inf") {
    out = HUGE_VAL;
    return true;
  }
  if (text == "-.inf" || text == "-.Inf") {
    out = -HUGE_VAL;
    return true;
  }
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}
}  // namespace

namespace {
/// Refuses a mapping that defines a key twice (yaml-cpp keeps both entries and `node[key]`
/// silently returns the first); `prefix` is the dotted path of `node` for the message.
void rejectDuplicateKeys(const YAML::Node& node, const std::string& file,
                         const std::string& prefix) {
  if (node.IsMap()) {
    std::map<std::string, int> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
      const std::string qualified = prefix.empty() ? key : prefix + "." + key;
      if (it->first.IsScalar()) {
        const int line = lineOf(it->first);
        const auto [first, fresh] = seen.emplace(key, line);
        if (!fresh) {
          throw InputError(file, line, qualified,
                           "defined twice (first at line " + std::to_string(first->second) +
                               "): expected each key once per mapping");
        }
      }
      rejectDuplicateKeys(it->second, file, qualified);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      rejectDuplicateKeys(node[i], file, prefix + "[" + std::to_string(i) + "]");
    }
  }
}
}  // namespace

YAML::Node loadYamlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "is a directory: expected a YAML file");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  YAML::Node node;
  try {
    node = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "invalid YAML: " + e.msg);
  } catch (const std::ios_base::failure& e) {
    throw InputError(path, 0, "", std::string("cannot read file: ") + e.what());
  }
  rejectDuplicateKeys(node, path, "");
  return node;
}

std::string resolvePath(const std::string& path, const std::string& relative_to_file) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_absolute() || relative_to_file.empty()) return p.string();
  return (fs::path(relative_to_file).parent_path() / p).lexically_normal().string();
}

namespace {
/// An absent key yields an invalid yaml-cpp node, which throws on assignment: replace it (and
/// null) by a fresh empty mapping before it is stored.
YAML::Node mappingOrEmpty(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  return node;
}
}  // namespace

ConfigMap::ConfigMap(YAML::Node node, std::string file, std::string prefix)
    : node_(mappingOrEmpty(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) {
    failAt(node_, file_, prefix_, "expected a mapping of key: value, got " + describe(node_));
  }
}

std::string ConfigMap::qualified(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

bool ConfigMap::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node ConfigMap::get(const std::string& key) const {
  used_.insert(key);
  return node_[key];
}

void ConfigMap::failAt(const YAML::Node& node, const std::string& file, const std::string& key,
                       const std::string& what) {
  throw InputError(file, node.IsDefined() ? lineOf(node) : 0, key, what);
}

void ConfigMap::fail(const std::string& key, const std::string& what) const {
  const YAML::Node n = key.empty() ? node_ : node_[key];
  const int line = n.IsDefined() ? lineOf(n) : lineOf(node_);
  throw InputError(file_, line, key.empty() ? prefix_ : qualified(key), what);
}

double ConfigMap::number(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "required number is missing");
  if (!n.IsScalar()) fail(key, "expected a number, got " + describe(n));
  double v = 0;
  if (!parseDouble(n.Scalar(), v)) fail(key, "expected a number, got " + describe(n));
  if (!std::isfinite(v)) fail(key, "expected a finite number, got " + describe(n));
  return v;
}

double ConfigMap::number(const std::string& key, double fallback, double lo, double hi) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  const double v = number(key);
  if (v < lo || v > hi) {
    std::ostringstream msg;
    msg << "value " << v << " out of range [" << lo << ", " << hi << "]";
    fail(key, msg.str());
  }
  return v;
}

double ConfigMap::requiredNumber(const std::string& key, double lo, double hi) const {
  const double v = number(key);
  if (v < lo || v > hi) {
    std::ostringstream msg;
    msg << "value " << v << " out of range [" << lo << ", " << hi << "]";
    fail(key, msg.str());
  }
  return v;
}

int ConfigMap::integer(const std::string& key, int fallback, int lo, int hi) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  const double v = number(key);
  if (std::floor(v) != v) fail(key, "expected an integer, got " + describe(node_[key]));
  if (v < lo || v > hi) {
    // The value as written: a cast of 1e20 to an integer type would print a wrapped number.
    fail(key, "value " + node_[key].Scalar() + " out of range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

bool ConfigMap::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  const YAML::Node n = get(key);
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  }
  fail(key, "expected true or false, got " + describe(n));
}

std::string ConfigMap::string(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "required string is missing");
  if (!n.IsScalar()) fail(key, "expected a string, got " + describe(n));
  return n.Scalar();
}

std::string ConfigMap::string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return string(key);
}

std::string ConfigMap::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& choices) const {
  const std::string v = string(key, fallback);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "expected one of {" + list + "}, got '" + v + "'");
}

std::string ConfigMap::path(const std::string& key, const std::string& fallback) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return resolvePath(string(key), file_);
}

std::vector<double> ConfigMap::numberList(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "required list of numbers is missing");
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describe(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0;
    if (!n[i].IsScalar() || !parseDouble(n[i].Scalar(), v) || !std::isfinite(v)) {
      failAt(n[i], file_, qualified(key) + "[" + std::to_string(i) + "]",
             "expected a finite number, got " + describe(n[i]));
    }
    out.push_back(v);
  }
  return out;
}

ConfigMap ConfigMap::map(const std::string& key) const {
  if (!has(key)) {
    used_.insert(key);
    return ConfigMap(YAML::Node(), file_, qualified(key));
  }
  const YAML::Node n = get(key);
  if (!n.IsMap()) fail(key, "expected a mapping, got " + describe(n));
  return ConfigMap(n, file_, qualified(key));
}

YAML::Node ConfigMap::node(const std::string& key) const { return get(key); }

void ConfigMap::allow(const std::string& key) const { used_.insert(key); }

void ConfigMap::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (used_.count(key) == 0) {
      std::string known;
      for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
      throw InputError(file_, lineOf(it->first), qualified(key),
                       "unknown key (known keys here: " + known + ")");
    }
  }
}

}  // namespace motomu
