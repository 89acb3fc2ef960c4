#include "common/config.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace cobot {
namespace {

// A key as text; YAML also allows lists and maps as keys (`? [a, b]`, `{k: v}: 1`), which no
// reader knows and which yaml-cpp cannot convert to a string.
std::string keyText(const YAML::Node& key, const std::string& where) {
  if (key.IsScalar()) return key.Scalar();
  throw ConfigError(where + ": a key must be a text, not " +
                    (key.IsSequence() ? "a list"
                     : key.IsMap()    ? "a map"
                                      : "empty"));
}

}  // namespace

ConfigNode ConfigNode::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string());
}

ConfigNode ConfigNode::parse(const std::string& yaml, const std::string& source) {
  try {
    YAML::Node node = YAML::Load(yaml);
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    if (!node.IsMap())
      throw ConfigError(source + ":" + std::to_string(std::max(node.Mark().line, 0) + 1) +
                        ": the top level must be a map of keys");
    return ConfigNode(node, source, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(std::max(e.mark.line, 0) + 1) + ": " + e.msg);
  }
}

ConfigNode::ConfigNode(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)),
      source_(std::move(source)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()),
      handed_out_(std::make_shared<std::vector<ConfigNode>>()) {}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

ConfigNode ConfigNode::child(const std::string& key) const {
  used_->insert(key);
  const std::string sub = path_.empty() ? key : path_ + "." + key;
  if (!has(key)) return ConfigNode(YAML::Node(YAML::NodeType::Map), source_, sub);
  if (!node_[key].IsMap()) throw ConfigError(where(key) + ": '" + key + "' must be a map");
  ConfigNode c(node_[key], source_, sub);
  handed_out_->push_back(c);
  return c;
}

std::vector<ConfigNode> ConfigNode::children(const std::string& key) const {
  used_->insert(key);
  std::vector<ConfigNode> out;
  if (!has(key)) return out;
  if (!node_[key].IsSequence()) throw ConfigError(where(key) + ": '" + key + "' must be a list");
  for (std::size_t i = 0; i < node_[key].size(); ++i) {
    const std::string sub = (path_.empty() ? key : path_ + "." + key) + "[" + std::to_string(i) + "]";
    if (!node_[key][i].IsMap()) throw ConfigError(lineOf(node_[key][i]) + ": " + sub + " must be a map");
    ConfigNode c(node_[key][i], source_, sub);
    handed_out_->push_back(c);
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(keyText(kv.first, where()));
  return out;
}

void ConfigNode::finish() const {
  for (const auto& kv : node_) {
    const auto key = keyText(kv.first, lineOf(kv.first));
    if (!used_->count(key)) throw ConfigError(where(key) + ": unknown key '" + key + "'");
  }
  for (const auto& c : *handed_out_) c.finish();
}

std::string ConfigNode::lineOf(const YAML::Node& node) const {
  std::string out = source_ + ":" + std::to_string(std::max(node.Mark().line, 0) + 1);
  if (!path_.empty()) out += " (" + path_ + ")";
  return out;
}

std::string ConfigNode::where(const std::string& key) const {
  int line = -1;
  if (!key.empty() && node_.IsMap()) {
    for (const auto& kv : node_)
      if (kv.first.IsScalar() && kv.first.Scalar() == key) line = kv.first.Mark().line;
  }
  if (line < 0) line = node_.Mark().line;
  std::string out = source_;
  if (line >= 0) out += ":" + std::to_string(line + 1);
  if (!path_.empty()) out += " (" + path_ + ")";
  return out;
}

}  // namespace cobot
