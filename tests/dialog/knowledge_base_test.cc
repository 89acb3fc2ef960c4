#include "robot/dialog/knowledge_base.h"

#include "dialog_world.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

namespace cobot::dialog {
namespace {

using testing::testMap;

class KnowledgeBaseTest : public ::testing::Test {
 protected:
  Map map = testMap();
  KnowledgeBase kb{map};
};

TEST_F(KnowledgeBaseTest, RoomNumbersAreAcceptedWithoutAsking) {
  for (const char* said : {"7405", "Room 7405", "room 7405", "the room 7405"}) {
    const Grounding g = kb.groundPlace(said);
    ASSERT_TRUE(g.best()) << said;
    EXPECT_EQ(g.best()->target, "7405") << said;
    EXPECT_EQ(g.decision, Decision::Accept) << said;
  }
}

TEST_F(KnowledgeBaseTest, RoomNumbersSaidInWordsAreAcceptedWithoutAsking) {
  for (const char* said : {"seventy four oh five", "seven four oh five", "room seventy four zero five",
                           "the room seven four zero five", "74 05"}) {
    const Grounding g = kb.groundPlace(said);
    ASSERT_TRUE(g.best()) << said;
    EXPECT_EQ(g.best()->target, "7405") << said;
    EXPECT_EQ(g.decision, Decision::Accept) << said;
  }
  EXPECT_EQ(kb.groundPlace("seventy four twelve").best()->target, "7412");
  EXPECT_EQ(kb.groundPlace("seventy four hundred and six").decision, Decision::Unknown) << "7406 is not on this floor";
}

TEST_F(KnowledgeBaseTest, AnUnknownNumberIsNotANeighbour) {
  const Grounding g = kb.groundPlace("room 7406");
  EXPECT_EQ(g.decision, Decision::Unknown);
  EXPECT_TRUE(g.candidates.empty());
}

TEST_F(KnowledgeBaseTest, AliasIsConfirmedBelowTheThreshold) {
  const Grounding g = kb.groundPlace("the meeting room");
  ASSERT_TRUE(g.best());
  EXPECT_EQ(g.best()->target, "7405");
  EXPECT_EQ(g.decision, Decision::Confirm);
  EXPECT_LT(g.best()->probability, kb.options().confirm_below);
  EXPECT_GE(g.best()->probability, kb.options().offer_below);
}

TEST_F(KnowledgeBaseTest, ProbabilitiesAreAdistribution) {
  const Grounding g = kb.groundPlace("meeting room");
  double sum = 0;
  for (const auto& c : g.candidates) {
    EXPECT_GT(c.probability, 0);
    sum += c.probability;
  }
  EXPECT_LT(sum, 1.0);  // the rest is "a place I do not know"
  ASSERT_GE(g.candidates.size(), 2u);
  EXPECT_GE(g.candidates[0].probability, g.candidates[1].probability);
}

TEST_F(KnowledgeBaseTest, PersonLeadsToTheirOffice) {
  for (const char* said : {"manuela", "Manuela's office", "the office of manuela veloso", "veloso"}) {
    const Grounding g = kb.groundPlace(said);
    ASSERT_TRUE(g.best()) << said;
    EXPECT_EQ(g.best()->target, "7401") << said;
    EXPECT_EQ(g.best()->via_person, "Manuela Veloso") << said;
  }
  EXPECT_EQ(kb.groundPlace("manuela veloso").decision, Decision::Accept);
  EXPECT_EQ(kb.officeOf("Brian Coltin"), "7402");
  EXPECT_EQ(kb.groundPerson("brian").best()->target, "Brian Coltin");
}

TEST_F(KnowledgeBaseTest, FuzzyMatchesAreFoundButNeverAccepted) {
  const Grounding g = kb.groundPlace("the kitchn");
  ASSERT_TRUE(g.best());
  EXPECT_EQ(g.best()->target, "7404");
  EXPECT_NE(g.decision, Decision::Accept);
  EXPECT_EQ(kb.groundPlace("the suply closet").best()->target, "7420");
}

TEST_F(KnowledgeBaseTest, AmbiguousPhraseOffersCandidates) {
  const Grounding g = kb.groundPlace("a meeting room");
  // Two meeting rooms: the robot cannot tell, and offers both.
  EXPECT_EQ(g.decision, Decision::Confirm);  // 7405 has the alias "the meeting room"
  KnowledgeOptions strict;
  strict.offer_below = 0.6;
  KnowledgeBase unsure(map, strict);
  const Grounding u = unsure.groundPlace("meeting room");
  EXPECT_EQ(u.decision, Decision::Choose);
  ASSERT_EQ(u.candidates.size(), 2u);
  EXPECT_EQ(u.candidates[0].target, "7405");
  EXPECT_EQ(u.candidates[1].target, "7410");
}

TEST_F(KnowledgeBaseTest, NonsenseIsUnknown) {
  EXPECT_EQ(kb.groundPlace("the moon").decision, Decision::Unknown);
  EXPECT_EQ(kb.groundPlace("").decision, Decision::Unknown);
  EXPECT_EQ(kb.groundPlace("\xff\xfe").decision, Decision::Unknown);
  EXPECT_EQ(kb.groundPlace(std::string(100 * 1024, 'k')).decision, Decision::Unknown);
}

TEST_F(KnowledgeBaseTest, ConfirmationRaisesTheWeightSoThePhraseIsNotAskedAgain) {
  const double before = kb.weight(RelationKind::PlaceName, "the meeting room", "7405");
  kb.confirm(RelationKind::PlaceName, "the meeting room", "7405");
  EXPECT_GT(kb.weight(RelationKind::PlaceName, "the meeting room", "7405"), before);
  EXPECT_EQ(kb.groundPlace("the meeting room").decision, Decision::Accept);
}

TEST_F(KnowledgeBaseTest, ANewPhraseIsLearned) {
  EXPECT_EQ(kb.groundPlace("the lounge").decision, Decision::Unknown);
  kb.confirm(RelationKind::PlaceName, "the lounge", "7404");
  const Grounding g = kb.groundPlace("the lounge");
  EXPECT_EQ(g.decision, Decision::Accept);
  EXPECT_EQ(g.best()->target, "7404");
}

TEST_F(KnowledgeBaseTest, RejectionLowersTheWeight) {
  const double before = kb.groundPlace("the meeting room").best()->probability;
  kb.reject(RelationKind::PlaceName, "the meeting room", "7405");
  EXPECT_LT(kb.groundPlace("the meeting room").best()->probability, before);
}

TEST_F(KnowledgeBaseTest, PlaceLabels) {
  EXPECT_EQ(placeLabel(map, "7405"), "Room 7405");
  EXPECT_EQ(placeLabel(map, "elevator"), "Elevator");
  EXPECT_EQ(normalizePhrase("The Room 7405!"), "7405");
}

TEST(KnowledgeOptionsTest, InvalidOptionsAreRejected) {
  KnowledgeOptions o;
  o.offer_below = 0.9;  // above confirm_below
  EXPECT_THROW(o.validate(), std::invalid_argument);
  const Map map = testMap();
  EXPECT_THROW(KnowledgeBase(map, o), std::invalid_argument);
}

class KnowledgeBaseFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path = std::filesystem::temp_directory_path() / ("cobot_kb_test_" + std::to_string(::getpid()) + ".sqlite");
    std::filesystem::remove(path);
  }
  void TearDown() override { std::filesystem::remove(path); }
  std::filesystem::path path;
  Map map = testMap();
};

TEST_F(KnowledgeBaseFile, LearnedWeightsSurviveARestart) {
  {
    auto opened = KnowledgeBase::open(path, map);
    ASSERT_TRUE(std::holds_alternative<KnowledgeBase>(opened)) << std::get<std::string>(opened);
    auto& kb = std::get<KnowledgeBase>(opened);
    EXPECT_EQ(kb.groundPlace("the meeting room").decision, Decision::Confirm);
    kb.confirm(RelationKind::PlaceName, "the meeting room", "7405");
    kb.confirm(RelationKind::PlaceName, "the lounge", "7404");
    EXPECT_FALSE(kb.storageError());
  }
  auto reopened = KnowledgeBase::open(path, map);
  ASSERT_TRUE(std::holds_alternative<KnowledgeBase>(reopened));
  const auto& kb = std::get<KnowledgeBase>(reopened);
  // Seeds did not overwrite what was learned.
  EXPECT_EQ(kb.groundPlace("the meeting room").decision, Decision::Accept);
  EXPECT_EQ(kb.groundPlace("the lounge").best()->target, "7404");
  EXPECT_EQ(kb.groundPlace("the lounge").decision, Decision::Accept);
}

TEST_F(KnowledgeBaseFile, RelationsToPlacesNoLongerOnTheMapAreIgnored) {
  {
    auto opened = KnowledgeBase::open(path, map);
    std::get<KnowledgeBase>(opened).confirm(RelationKind::PlaceName, "the lounge", "7404");
  }
  const Map smaller("smaller", {}, {testing::place("7405", "Meeting room 7405", PlaceKind::MeetingRoom)});
  auto reopened = KnowledgeBase::open(path, smaller);
  ASSERT_TRUE(std::holds_alternative<KnowledgeBase>(reopened));
  EXPECT_EQ(std::get<KnowledgeBase>(reopened).groundPlace("the lounge").decision, Decision::Unknown);
}

TEST_F(KnowledgeBaseFile, AnUnopenableFileIsAnError) {
  auto opened = KnowledgeBase::open("/nonexistent-dir/kb.sqlite", map);
  ASSERT_TRUE(std::holds_alternative<std::string>(opened));
  EXPECT_NE(std::get<std::string>(opened).find("/nonexistent-dir/kb.sqlite"), std::string::npos);
}

}  // namespace
}  // namespace cobot::dialog
