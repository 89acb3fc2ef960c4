// Configuration files (YAML) read into options structs. Every reader takes what it knows
// from a ConfigNode; finish() then rejects any key nobody asked for, naming the file, the
// line and the key, so a typo never silently falls back to a default.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace cobot {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigNode {
 public:
  // Parses a file; throws ConfigError with the file and line on a YAML syntax error.
  static ConfigNode load(const std::filesystem::path& path);
  static ConfigNode parse(const std::string& yaml, const std::string& source = "<string>");

  ConfigNode(YAML::Node node, std::string source, std::string path);

  bool has(const std::string& key) const;
  // The value of `key` converted to T, or `fallback` when absent; throws ConfigError naming
  // the key and line when present but of the wrong type.
  template <typename T>
  T get(const std::string& key, const T& fallback) const;
  template <typename T>
  T require(const std::string& key) const;
  // get(), and a ConfigError naming the key when the value is below `least` (1: "must be
  // positive", 0: "must be 0 or more").
  template <typename T>
  T atLeast(const std::string& key, const T& fallback, const T& least) const;
  ConfigNode child(const std::string& key) const;                  // empty map when absent
  std::vector<ConfigNode> children(const std::string& key) const;  // a sequence of maps
  std::vector<std::string> keys() const;

  // Throws ConfigError if this node (or any child handed out) has keys nobody read.
  void finish() const;

  std::string where(const std::string& key = {}) const;  // "fleet.yaml:12 (robots[0].speed)"
  const YAML::Node& yaml() const { return node_; }

 private:
  template <typename T>
  T convert(const std::string& key) const;
  std::string lineOf(const YAML::Node& node) const;  // "fleet.yaml:12 (robots[0])"

  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
  std::shared_ptr<std::vector<ConfigNode>> handed_out_;
};

template <typename T>
T ConfigNode::convert(const std::string& key) const {
  try {
    return node_[key].as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where(key) + ": wrong type for '" + key + "'");
  }
}

template <typename T>
T ConfigNode::get(const std::string& key, const T& fallback) const {
  used_->insert(key);
  if (!has(key)) return fallback;
  return convert<T>(key);
}

template <typename T>
T ConfigNode::atLeast(const std::string& key, const T& fallback, const T& least) const {
  const T value = get<T>(key, fallback);
  if (value < least)
    throw ConfigError(where(key) + ": " + key + " must be " +
                      (least == T(1) ? std::string("positive") : std::to_string(least) + " or more"));
  return value;
}

template <typename T>
T ConfigNode::require(const std::string& key) const {
  used_->insert(key);
  if (!has(key)) throw ConfigError(where() + ": missing required key '" + key + "'");
  return convert<T>(key);
}

}  // namespace cobot
