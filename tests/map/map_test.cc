#include "common/map.h"
#include "tests/map/test_maps.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

namespace cobot {
namespace {

using test::defaultMap;

bool isRoomNumber(const std::string& id) {
  return id.size() == 4 && id.substr(0, 2) == "74" &&
         std::all_of(id.begin(), id.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

TEST(DefaultMap, LoadsWithNumberedRoomsAndEveryKind) {
  const Map& map = defaultMap();
  EXPECT_EQ(map.name(), "office_floor");
  const auto rooms =
      std::count_if(map.places().begin(), map.places().end(), [](const Place& p) { return isRoomNumber(p.id); });
  EXPECT_GE(rooms, 30);
  std::map<PlaceKind, int> kinds;
  for (const auto& p : map.places()) ++kinds[p.kind];
  for (PlaceKind k :
       {PlaceKind::Office, PlaceKind::MeetingRoom, PlaceKind::Kitchen, PlaceKind::Elevator, PlaceKind::Lab,
        PlaceKind::PrinterRoom, PlaceKind::Restroom, PlaceKind::Lobby, PlaceKind::Storage})
    EXPECT_GE(kinds[k], 1) << toString(k);
  EXPECT_GE(kinds[PlaceKind::MeetingRoom], 2);
  const auto named =
      std::count_if(map.places().begin(), map.places().end(), [](const Place& p) { return !p.occupant.empty(); });
  EXPECT_GE(named, 5);
  // Roughly the footprint of a floor of the Gates Hillman Center.
  EXPECT_NEAR(map.bounds().max.x() - map.bounds().min.x(), 60.0, 5.0);
  EXPECT_NEAR(map.bounds().max.y() - map.bounds().min.y(), 25.0, 5.0);
}

TEST(DefaultMap, RequiredPlacesAndAliases) {
  const Map& map = defaultMap();
  const Place* meeting = map.findPlace("7405");
  ASSERT_NE(meeting, nullptr);
  EXPECT_EQ(meeting->kind, PlaceKind::MeetingRoom);
  EXPECT_EQ(map.findPlace("the meeting room"), meeting);
  ASSERT_NE(map.findPlace("the kitchen"), nullptr);
  EXPECT_EQ(map.findPlace("the kitchen")->kind, PlaceKind::Kitchen);
  ASSERT_NE(map.findPlace("the elevator"), nullptr);
  EXPECT_EQ(map.findPlace("the elevator")->kind, PlaceKind::Elevator);
  ASSERT_NE(map.findPlace("the printer room"), nullptr);
  EXPECT_EQ(map.findPlace("the printer room")->kind, PlaceKind::PrinterRoom);
  ASSERT_NE(map.findPlace("the lab"), nullptr);
  EXPECT_EQ(map.findPlace("the lab")->kind, PlaceKind::Lab);
  const Place* manuela = map.findPlace("Manuela's office");
  ASSERT_NE(manuela, nullptr);
  EXPECT_EQ(manuela->occupant, "Manuela Veloso");
  EXPECT_TRUE(isRoomNumber(manuela->id));
}

TEST(FindPlace, ByIdRoomNameAliasAndOccupantIgnoringCase) {
  const Map& map = defaultMap();
  const Place* p = map.findPlace("7405");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->id, "7405");
  EXPECT_EQ(map.findPlace("Room 7405"), p);
  EXPECT_EQ(map.findPlace("room 7405."), p);
  EXPECT_EQ(map.findPlace("  THE MEETING ROOM? "), p);
  EXPECT_EQ(map.findPlace("meeting room"), p);
  EXPECT_EQ(map.findPlace(p->name), p);
  EXPECT_EQ(map.findPlace("manuela veloso"), map.findPlace("Manuela's office"));
  EXPECT_EQ(map.findPlace("7999"), nullptr);
  EXPECT_EQ(map.findPlace(""), nullptr);
  EXPECT_EQ(map.findPlace("the"), nullptr);
  ASSERT_TRUE(map.indexOf("7405").has_value());
  EXPECT_EQ(&map.places()[*map.indexOf("7405")], p);
  EXPECT_FALSE(map.indexOf("Room 7405").has_value());
}

TEST(DefaultMap, EveryNameOfAPlaceFindsThatPlace) {
  const Map& map = defaultMap();
  for (const auto& p : map.places()) {
    EXPECT_EQ(map.findPlace(p.id), &p) << p.id;
    EXPECT_EQ(map.findPlace(p.name), &p) << p.name;
    for (const auto& a : p.aliases) EXPECT_EQ(map.findPlace(a), &p) << a;
  }
}

TEST(LoadMap, ReadsSegmentsChainsAndPoses) {
  const auto result = loadMapFromString(R"(name: box
units: metres
walls:
  - [0, 0, 4, 0]
  - chain: [[4, 0], [4, 4], [0, 4]]
  - chain: [[10, 10], [12, 10], [12, 12]]
    closed: true
places:
  - id: a
    name: Place A
    kind: office
    occupant: Ada
    aliases: [the first place]
    pose: [2, 2, 90]
)");
  ASSERT_TRUE(std::holds_alternative<Map>(result)) << std::get<MapError>(result).message();
  const Map& map = std::get<Map>(result);
  EXPECT_EQ(map.name(), "box");
  EXPECT_EQ(map.walls().size(), 6u);
  ASSERT_EQ(map.places().size(), 1u);
  const Place& a = map.places()[0];
  EXPECT_EQ(a.kind, PlaceKind::Office);
  EXPECT_EQ(a.occupant, "Ada");
  EXPECT_DOUBLE_EQ(a.pose.x, 2.0);
  EXPECT_NEAR(a.pose.theta, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(map.findPlace("first place"), &a);
  EXPECT_DOUBLE_EQ(map.bounds().max.x(), 12.0);
}

struct BrokenCase {
  const char* what;
  const char* yaml;
  int line;
  const char* reason;  // a phrase the reason must contain
};

// Each map is valid but for one fault, on the line given.
const BrokenCase kBroken[] = {
    {"yaml syntax", "name: m\nwalls:\n  - [0, 0, 1, 0\nplaces: []\n", 4, "YAML syntax error"},
    {"missing pose", "name: m\nwalls: []\nplaces:\n  - id: a\n    name: A\n    kind: office\n", 4, "has no 'pose'"},
    {"unknown kind", "name: m\nwalls: []\nplaces:\n  - id: a\n    name: A\n    kind: bathroom\n    pose: [1, 1, 0]\n",
     6, "unknown kind 'bathroom'"},
    {"duplicate id",
     "name: m\nwalls: []\nplaces:\n  - {id: a, name: A, kind: office, pose: [1, 1, 0]}\n"
     "  - {id: a, name: B, kind: office, pose: [2, 2, 0]}\n",
     5, "duplicate place id 'a' (first defined at line 4)"},
    {"duplicate alias",
     "name: m\nwalls: []\nplaces:\n  - {id: a, name: A, kind: kitchen, aliases: [the kitchen], pose: [1, 1, 0]}\n"
     "  - {id: b, name: B, kind: kitchen, aliases: [Kitchen], pose: [2, 2, 0]}\n",
     5, "alias 'Kitchen' of place 'b' is already used by place 'a'"},
    {"alias equal to another place's id",
     "name: m\nwalls: []\nplaces:\n  - {id: '7405', name: A, kind: office, pose: [1, 1, 0]}\n"
     "  - {id: b, name: B, kind: office, aliases: [room 7405], pose: [2, 2, 0]}\n",
     5, "already used by place '7405'"},
    {"unknown key in place",
     "name: m\nwalls: []\nplaces:\n  - id: a\n    name: A\n    kind: office\n    colour: red\n    pose: [1, 1, 0]\n", 7,
     "unknown key 'colour' in place"},
    {"unknown top-level key", "name: m\nwall: []\nplaces: []\n", 2, "unknown key 'wall' in map"},
    {"duplicate key", "name: m\nwalls: []\nname: n\nplaces: []\n", 3, "duplicate key 'name'"},
    {"non-numeric wall coordinate", "name: m\nwalls:\n  - [0, 0, 1, 0]\n  - [0, 1, two, 1]\nplaces: []\n", 4,
     "x2 must be a number, got 'two'"},
    {"non-numeric pose", "name: m\nwalls: []\nplaces:\n  - id: a\n    name: A\n    kind: office\n    pose: [1, y, 0]\n",
     7, "pose y must be a number"},
    {"zero-length wall", "name: m\nwalls:\n  - [0, 0, 1, 0]\n  - [3, 3, 3, 3]\nplaces: []\n", 4, "zero-length wall"},
    {"zero-length chain step", "name: m\nwalls:\n  - chain:\n    - [0, 0]\n    - [0, 0]\nplaces: []\n", 5,
     "zero-length wall"},
    {"wall with three numbers", "name: m\nwalls:\n  - [0, 0, 1]\nplaces: []\n", 3, "[x1, y1, x2, y2]"},
    {"chain of one point", "name: m\nwalls:\n  - chain: [[0, 0]]\nplaces: []\n", 3, "at least two points"},
    {"pose inside a wall's clearance",
     "name: m\nwalls:\n  - [0, 0, 10, 0]\nplaces:\n  - id: a\n    name: A\n    kind: office\n    pose: [5, 0.2, 0]\n",
     8, "0.2 m from the wall of line 3, inside the clearance of 0.35 m"},
    {"pose inside a larger declared clearance",
     "name: m\nclearance: 0.5\nwalls:\n  - [0, 0, 10, 0]\nplaces:\n  - {id: a, name: A, kind: office, pose: [5, 0.4, "
     "0]}\n",
     6, "inside the clearance of 0.5 m"},
    {"pose with two numbers", "name: m\nwalls: []\nplaces:\n  - {id: a, name: A, kind: office, pose: [1, 1]}\n", 4,
     "pose must be [x, y, theta_degrees]"},
    {"missing walls", "name: m\nplaces: []\n", 1, "map has no 'walls'"},
    {"missing name of a place", "name: m\nwalls: []\nplaces:\n  - {id: a, kind: office, pose: [1, 1, 0]}\n", 4,
     "place 'a' has no 'name'"},
    {"wrong units", "name: m\nunits: feet\nwalls: []\nplaces: []\n", 2, "units must be 'metres'"},
};

class BrokenMap : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenMap, RejectedWithLineAndReason) {
  const BrokenCase& c = GetParam();
  const auto result = loadMapFromString(c.yaml, "broken.yaml");
  ASSERT_TRUE(std::holds_alternative<MapError>(result)) << c.what << " was accepted";
  const MapError& e = std::get<MapError>(result);
  EXPECT_EQ(e.line, c.line) << c.what << ": " << e.message();
  EXPECT_NE(e.reason.find(c.reason), std::string::npos) << c.what << ": " << e.message();
  EXPECT_EQ(e.message().rfind("broken.yaml:" + std::to_string(c.line) + ": ", 0), 0u) << e.message();
}

INSTANTIATE_TEST_SUITE_P(Cases, BrokenMap, ::testing::ValuesIn(kBroken));

TEST(LoadMap, MissingFileIsAnError) {
  const auto result = loadMap("/nonexistent/map.yaml");
  ASSERT_TRUE(std::holds_alternative<MapError>(result));
  EXPECT_NE(std::get<MapError>(result).reason.find("cannot read"), std::string::npos);
}

class TempFile {
 public:
  explicit TempFile(const std::string& content)
      : path_(std::filesystem::temp_directory_path() /
              ("cobot_map_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt")) {
    std::ofstream(path_) << content;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(VectorMap, ReadsSegmentsSkippingBlankLines) {
  TempFile file("0,0,1,0\n\n1, 0 ,1,2.5\r\n-3.25,1e-1,4,4\n");
  const auto result = loadVectorMap(file.path());
  ASSERT_TRUE(std::holds_alternative<Map>(result)) << std::get<MapError>(result).message();
  const Map& map = std::get<Map>(result);
  ASSERT_EQ(map.walls().size(), 3u);
  EXPECT_DOUBLE_EQ(map.walls()[1].b.y(), 2.5);
  EXPECT_DOUBLE_EQ(map.walls()[2].a.x(), -3.25);
  EXPECT_DOUBLE_EQ(map.walls()[2].a.y(), 0.1);
  EXPECT_TRUE(map.places().empty());
}

TEST(VectorMap, BadLinesRejectedWithTheirNumber) {
  {
    TempFile file("0,0,1,0\n0,1,1,1\n1,2,x,4\n");
    const auto result = loadVectorMap(file.path());
    ASSERT_TRUE(std::holds_alternative<MapError>(result));
    EXPECT_EQ(std::get<MapError>(result).line, 3);
    EXPECT_NE(std::get<MapError>(result).reason.find("'1,2,x,4'"), std::string::npos);
  }
  {
    TempFile file("0,0,1,0\n0,1,1\n");
    const auto result = loadVectorMap(file.path());
    ASSERT_TRUE(std::holds_alternative<MapError>(result));
    EXPECT_EQ(std::get<MapError>(result).line, 2);
  }
  {
    TempFile file("0,0,1,0,5\n");
    const auto result = loadVectorMap(file.path());
    ASSERT_TRUE(std::holds_alternative<MapError>(result));
    EXPECT_EQ(std::get<MapError>(result).line, 1);
  }
  {
    TempFile file("0,0,1,0\n\n2,2,2,2\n");
    const auto result = loadVectorMap(file.path());
    ASSERT_TRUE(std::holds_alternative<MapError>(result));
    EXPECT_EQ(std::get<MapError>(result).line, 3);
    EXPECT_NE(std::get<MapError>(result).reason.find("zero-length"), std::string::npos);
  }
}

TEST(VectorMap, Ghc4FromSharedData) {
  const std::filesystem::path ghc4 = test::ghc4VectorMap();
  if (!std::filesystem::exists(ghc4)) GTEST_SKIP() << ghc4 << " is absent";
  const auto result = loadVectorMap(ghc4);
  ASSERT_TRUE(std::holds_alternative<Map>(result)) << std::get<MapError>(result).message();
  const Map& map = std::get<Map>(result);
  EXPECT_EQ(map.walls().size(), 2509u);
  EXPECT_EQ(map.name(), "GHC4_vector");
  EXPECT_GT(map.bounds().max.x() - map.bounds().min.x(), 50.0);
}

}  // namespace
}  // namespace cobot
