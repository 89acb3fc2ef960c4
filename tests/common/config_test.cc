#include "common/config.h"

#include <gtest/gtest.h>

namespace cobot {
namespace {

TEST(Config, ReadsKnownKeysWithDefaults) {
  auto root = ConfigNode::parse("speed: 0.7\nname: cobot1\nlaser:\n  beams: 361\n", "robot.yaml");
  EXPECT_DOUBLE_EQ(root.get("speed", 0.5), 0.7);
  EXPECT_EQ(root.get<std::string>("name", ""), "cobot1");
  EXPECT_EQ(root.get("missing", 3), 3);
  EXPECT_EQ(root.child("laser").get("beams", 0), 361);
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, RejectsUnknownKeysWithFileAndLine) {
  auto root = ConfigNode::parse("speed: 0.7\nsped: 0.9\n", "robot.yaml");
  root.get("speed", 0.5);
  try {
    root.finish();
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown key 'sped'"), std::string::npos) << e.what();
  }
}

TEST(Config, RejectsUnknownKeysInChildren) {
  auto root = ConfigNode::parse("laser:\n  beams: 3\n  bems: 4\n", "r.yaml");
  root.child("laser").get("beams", 0);
  EXPECT_THROW(root.finish(), ConfigError);
}

TEST(Config, NamesWrongTypesAndSyntaxErrors) {
  auto root = ConfigNode::parse("speed: fast\n", "r.yaml");
  EXPECT_THROW(root.get("speed", 0.5), ConfigError);
  EXPECT_THROW(ConfigNode::parse("a: [1, 2\n", "broken.yaml"), ConfigError);
  EXPECT_THROW(ConfigNode::parse("- just\n- a list\n", "list.yaml"), ConfigError);
  EXPECT_THROW(ConfigNode::parse("{}", "x").require<int>("needed"), ConfigError);
}

}  // namespace
}  // namespace cobot
