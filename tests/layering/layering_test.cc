// The layering rule of the project: only `*/dds/` folders and `main` files may include Fast DDS
// or the generated wire types. Cores stay testable without middleware.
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
