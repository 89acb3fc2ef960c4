// The layering rule of the project: only `*/dds/` folders and `main` files may include Fast DDS
// or the generated wire types, so cores stay testable without middleware; and a `dds/` folder
// holds only middleware code: each of its sources includes Fast DDS, the generated types or a
// header of a `dds/` folder (pure code there belongs in a core).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

bool mayUseDds(const fs::path& relative) {
  for (const auto& part : relative.parent_path())
    if (part == "dds") return true;
  return relative.stem() == "main";
}

std::vector<std::string> violations() {
  const fs::path root = COBOT_SOURCE_DIR;
  // Fast DDS headers, and the headers fastddsgen writes for idl/*.idl.
  const std::regex forbidden(
      R"(^\s*#\s*include\s*[<"]((fastdds|fastrtps|fastcdr)/|(Common|Booking|Accounts|Fleet|Dialog|Sim)(PubSubTypes|TypeObject)?\.h))");
  std::vector<std::string> found;
  for (const char* area : {"common", "server", "robot", "sim", "deploy", "benchmarks"}) {
    if (!fs::exists(root / area)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / area)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc" && ext != ".hpp" && ext != ".cpp")) continue;
      const fs::path relative = fs::relative(entry.path(), root);
      if (mayUseDds(relative)) continue;
      std::ifstream in(entry.path());
      std::string line;
      int number = 0;
      while (std::getline(in, line)) {
        ++number;
        if (std::regex_search(line, forbidden))
          found.push_back(relative.string() + ":" + std::to_string(number) + ": " + line);
      }
    }
  }
  return found;
}

// Sources (.cc) in a dds/ folder that use no middleware.
std::vector<std::string> pureSourcesInDdsFolders() {
  const fs::path root = COBOT_SOURCE_DIR;
  const std::regex middleware(
      R"(^\s*#\s*include\s*[<"]((fastdds|fastrtps|fastcdr)/|(Common|Booking|Accounts|Fleet|Dialog|Sim)(PubSubTypes|TypeObject)?\.h|([a-z_]+/)*dds/))");
  std::vector<std::string> found;
  for (const char* area : {"common", "server", "robot", "sim", "deploy", "benchmarks"}) {
    if (!fs::exists(root / area)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / area)) {
      const fs::path relative = fs::relative(entry.path(), root);
      if (!entry.is_regular_file() || entry.path().extension() != ".cc" || !mayUseDds(relative) ||
          relative.stem() == "main")
        continue;
      std::ifstream in(entry.path());
      bool uses = false;
      for (std::string line; !uses && std::getline(in, line);) uses = std::regex_search(line, middleware);
      if (!uses) found.push_back(relative.string());
    }
  }
  return found;
}

TEST(Layering, DdsFoldersHoldOnlyMiddlewareCode) {
  const auto found = pureSourcesInDdsFolders();
  std::string report;
  for (const auto& v : found) report += "\n  " + v;
  EXPECT_TRUE(found.empty()) << "these use no middleware: move them into a core folder:" << report;
}

TEST(Layering, CoresDoNotIncludeFastDdsOrGeneratedTypes) {
  const auto found = violations();
  std::string report;
  for (const auto& v : found) report += "\n  " + v;
  EXPECT_TRUE(found.empty()) << "move these includes into a */dds/ folder or a main file:" << report;
}

TEST(Layering, TheRuleSeesDdsFolders) {
  EXPECT_TRUE(mayUseDds("server/dds/server_node.cc"));
  EXPECT_TRUE(mayUseDds("robot/main.cc"));
  EXPECT_FALSE(mayUseDds("server/scheduling/mip.cc"));
  EXPECT_FALSE(mayUseDds("common/task.h"));
}

}  // namespace
