// The intent model and its corpus: features with the building's words as classes, training that
// learns a small corpus and gives the same model every time, the model's text form, the corpus
// file's errors, and placeholders filled from a map.
#include "robot/dialog/intent_model.h"
#include "robot/dialog/corpus.h"

#include "dialog_world.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace cobot::dialog {
namespace {

using testing::testMap;

bool has(const std::vector<std::string>& features, const std::string& f) {
  return std::find(features.begin(), features.end(), f) != features.end();
}

TEST(IntentModel, FeaturesSeeTheBuildingsWordsAsClasses) {
  const WordClasses classes = wordClassesOf(testMap());
  const auto f = intentFeatures("take this to seventy four twelve for Manuela", classes);
  EXPECT_TRUE(has(f, "to <number>")) << "a room number in words is a number";
  EXPECT_TRUE(has(f, "for <person>"));
  EXPECT_TRUE(has(f, "^take"));
  EXPECT_TRUE(has(f, "<person>$"));
  EXPECT_TRUE(has(intentFeatures("go to the kitchen", classes), "the <place>"));
  EXPECT_FALSE(has(intentFeatures("go to the kitchen", classes), "kitchen"));
}

std::vector<IntentExample> small(const WordClasses& c) {
  std::vector<IntentExample> out;
  const auto add = [&](const char* text, Intent intent) { out.push_back({intentFeatures(text, c), intent}); };
  for (const char* t : {"go to 7412", "take me to the kitchen", "bring the stapler to 7401", "go to room 7405 now"})
    add(t, Intent::NewTaskNow);
  for (const char* t : {"go to 7412 when you are done", "after your task go to 7405", "no hurry, go to 7401 later"})
    add(t, Intent::NewTaskLater);
  for (const char* t : {"never mind that", "call it off", "stop what you are doing", "cancel your task"})
    add(t, Intent::CancelTask);
  for (const char* t : {"what are you doing", "where are you going", "who is that for"}) add(t, Intent::Inquiry);
  for (const char* t : {"yes", "yep", "sure", "that is right"}) add(t, Intent::Yes);
  return out;
}

TEST(IntentModel, LearnsItsCorpusAndGeneralizesAcrossPlaces) {
  const WordClasses c = wordClassesOf(testMap());
  const IntentModel model = IntentModel::train(small(c));
  EXPECT_EQ(model.best(intentFeatures("call it off", c)).first, Intent::CancelTask);
  EXPECT_EQ(model.best(intentFeatures("go to 7420", c)).first, Intent::NewTaskNow) << "a place it never saw";
  EXPECT_EQ(model.best(intentFeatures("go to 7420 when you are done", c)).first, Intent::NewTaskLater);
  EXPECT_EQ(model.best(intentFeatures("yep", c)).first, Intent::Yes);
  const auto p = model.predict(intentFeatures("what are you doing", c));
  double sum = 0;
  for (double v : p) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

TEST(IntentModel, TrainingIsDeterministicAndTheTextFormReadsBack) {
  const WordClasses c = wordClassesOf(testMap());
  std::ostringstream a, b;
  IntentModel::train(small(c)).save(a);
  IntentModel::train(small(c)).save(b);
  EXPECT_EQ(a.str(), b.str());
  std::istringstream in(a.str());
  const IntentModel loaded = IntentModel::load(in);
  const auto f = intentFeatures("never mind that", c);
  const IntentModel trained = IntentModel::train(small(c));
  EXPECT_NEAR(loaded.predict(f)[static_cast<std::size_t>(Intent::CancelTask)],
              trained.predict(f)[static_cast<std::size_t>(Intent::CancelTask)], 1e-6);
}

TEST(IntentModel, ABrokenModelFileIsRefusedByLine) {
  for (const auto& [text, line] : std::vector<std::pair<std::string, std::string>>{
           {"", "line 1"},
           {"cobot-intent-model 9 10\n", "line 1"},
           {"cobot-intent-model 1 10\nbias 1 2\n", "line 2"},
           {"cobot-intent-model 1 10\nbias 0 0 0 0 0 0 0 0 0 0\nno tab here\n", "line 3"},
           {"cobot-intent-model 1 10\nbias 0 0 0 0 0 0 0 0 0 0\nf\t1 2 nan 0 0 0 0 0 0 0\n", "line 3"}}) {
    std::istringstream in(text);
    try {
      IntentModel::load(in);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(line), std::string::npos) << e.what();
    }
  }
}

TEST(Corpus, PlaceholdersAreFilledFromTheMapAndBadLinesNamed) {
  const Map map = testMap();
  std::mt19937 rng(3);
  for (int i = 0; i < 20; ++i) {
    const std::string filled =
        fillIn({"bring {object} to {place} for {person}", Intent::NewTaskNow, "", "", 1}, map, rng);
    EXPECT_EQ(filled.find('{'), std::string::npos) << filled;
  }
  EXPECT_EQ(roomNumberInWords("7412", false), "seventy four twelve");
  EXPECT_EQ(roomNumberInWords("7405", false), "seventy four oh five");
  EXPECT_EQ(roomNumberInWords("7412", true), "seven four one two");
  EXPECT_EQ(roomNumberInWords("lobby", true), "lobby");

  const auto file = std::filesystem::temp_directory_path() / ("corpus-" + std::to_string(::getpid()) + ".tsv");
  const auto errorOf = [&](const std::string& text) {
    std::ofstream(file) << text;
    try {
      loadPhrasings(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(errorOf("# c\ngo to {place}\tNEW_TASK_NOW\tGoToLocation\tterse\n").find("accepted"), std::string::npos);
  EXPECT_NE(errorOf("go to {place}\tNEW_TASK_NOW\tGoToLocation\n").find(":1: expected 4"), std::string::npos);
  EXPECT_NE(errorOf("x\ty\tz\tw\ngo\tPLEASE\t-\tterse\n").find("unknown intent 'y'"), std::string::npos);
  EXPECT_NE(errorOf("go to {room}\tNEW_TASK_NOW\t-\tterse\n").find("unknown placeholder '{room}'"), std::string::npos);
  std::filesystem::remove(file);
}

// A model that cannot tell whether "go to <number>" is for now or for later, and is only half sure
// that "scrap the job" is a cancel: the dialog asks instead of guessing.
std::shared_ptr<const IntentModel> unsureModel() {
  const WordClasses c = wordClassesOf(testMap());
  std::vector<IntentExample> examples;
  const auto add = [&](const char* text, Intent intent, int times) {
    for (int i = 0; i < times; ++i) examples.push_back({intentFeatures(text, c), intent});
  };
  add("go to 7412", Intent::NewTaskNow, 5);
  add("go to 7412", Intent::NewTaskLater, 5);
  add("scrap the job", Intent::CancelTask, 6);
  add("scrap the job", Intent::Unknown, 4);
  add("yes", Intent::Yes, 5);
  add("no", Intent::No, 5);
  add("after you are done", Intent::NewTaskLater, 5);
  add("now", Intent::NewTaskNow, 5);
  return std::make_shared<const IntentModel>(IntentModel::train(examples));
}

class UnsureModel : public ::testing::Test {
 protected:
  void SetUp() override {
    w.dialog.useIntentModel(unsureModel());
    w.agent.robot.current = testing::goTo("7405", "Manuela Veloso", kT0 + 5 * kMinuteMs);
    w.meet(kT0);
  }
  testing::World w;
  static constexpr TimeMs kT0 = 1'800'000'000'000;
};

TEST_F(UnsureModel, AskNowOrAfterTheCurrentTaskAndBookWhatIsAnswered) {
  DialogStep s = w.dialog.hear("go to 7412", kT0 + 1);
  EXPECT_EQ(s.say, (std::vector<std::string>{"Do you want me to do that now, or after my current task?"}));
  EXPECT_EQ(s.state, DialogState::Clarifying);
  EXPECT_EQ(w.dialog.question().slot, Slot::Timing);
  EXPECT_TRUE(w.agent.bookings.empty());
  s = w.dialog.hear("after you are done", kT0 + 2);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].mode, BookingMode::AfterCurrent);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7412");

  w.dialog.hear("go to 7412", kT0 + 3);
  w.dialog.hear("now please", kT0 + 4);
  ASSERT_EQ(w.agent.bookings.size(), 2u);
  EXPECT_EQ(w.agent.bookings[1].mode, BookingMode::Now);
}

TEST_F(UnsureModel, AskWhetherToCancelAndDoWhatIsAnswered) {
  DialogStep s = w.dialog.hear("scrap the job", kT0 + 1);
  EXPECT_EQ(s.say, (std::vector<std::string>{"Should I cancel my current task?"}));
  s = w.dialog.hear("no", kT0 + 2);
  EXPECT_EQ(s.say.front(), "OK, I will go on with it.");
  EXPECT_TRUE(w.agent.cancel_requests.empty());
  w.dialog.hear("scrap the job", kT0 + 3);
  s = w.dialog.hear("yes", kT0 + 4);
  EXPECT_EQ(w.agent.cancel_requests, (std::vector<std::string>{"Alex"}));
}

TEST_F(UnsureModel, AnIdleRobotDoesNotAskWhen) {
  w.agent.robot.current.reset();
  w.dialog.hear("go to 7412", kT0 + 1);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].mode, BookingMode::Now);
}

// The model the build trains from the shipped corpus, in the dialog: the families the grammar
// alone missed (issue 15) are understood, and what the grammar got right stays right.
class ShippedModel : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream in(defaultIntentModelPath());
    ASSERT_TRUE(in) << defaultIntentModelPath() << " (the build trains it)";
    w.dialog.useIntentModel(std::make_shared<const IntentModel>(IntentModel::load(in)));
  }
  testing::World w;
  static constexpr TimeMs kT0 = 1'800'000'000'000;
};

TEST_F(ShippedModel, ACancelThatNeverSaysCancel) {
  w.agent.robot.current = testing::goTo("7405", "Manuela Veloso", kT0 + kMinuteMs);
  w.meet(kT0, "Manuela Veloso");
  const DialogStep s = w.dialog.hear("you can call it off, it's no longer needed", kT0 + 1);
  EXPECT_EQ(s.say, (std::vector<std::string>{"Task has been cancelled. Anything else I can do for you?"}));
  EXPECT_EQ(w.agent.cancel_requests, (std::vector<std::string>{"Manuela Veloso"}));
}

TEST_F(ShippedModel, ALaterTaskSaidAsNoHurry) {
  w.agent.robot.current = testing::goTo("7405", "Manuela Veloso", kT0 + 5 * kMinuteMs);
  w.meet(kT0);
  w.dialog.hear("no hurry, but could you go to room 7412 once you are finished", kT0 + 1);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].mode, BookingMode::AfterCurrent);
}

TEST_F(ShippedModel, ABarePlaceIsATripThere) {
  w.meet(kT0);
  w.dialog.hear("seventy four twelve please", kT0 + 1);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.type, TaskType::GoToLocation);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7412");
}

// Words neither the grammar nor the model is sure of are not understood (the model's guess for an
// unknown word is its prior, "maybe" -> YES at 0.39), and neither is a lone filler.
TEST_F(ShippedModel, WhatNeitherIsSureOfIsNotUnderstood) {
  for (const char* unsure : {"maybe", "well", "uh", "blorp zzz qux", "%%%###"}) {
    w.dialog.start(kT0);
    const DialogStep s = w.dialog.hear(unsure, kT0 + 1);
    ASSERT_FALSE(s.say.empty()) << unsure;
    EXPECT_NE(s.say.front().find("Sorry, I did not understand"), std::string::npos) << unsure << ": " << s.say.front();
    EXPECT_TRUE(w.agent.bookings.empty()) << unsure;
  }
}

TEST_F(ShippedModel, TheGrammarsDemonstrationsStand) {
  w.dialog.start(kT0);
  EXPECT_EQ(w.dialog.hear("Go to the meeting room.", kT0 + 1).state, DialogState::Confirming);
  w.dialog.hear("Yes.", kT0 + 2);
  w.dialog.hear("Ana Lima", kT0 + 3);
  ASSERT_EQ(w.agent.bookings.size(), 1u);
  EXPECT_EQ(w.agent.bookings[0].task.destination, "7405");
  EXPECT_TRUE(w.dialog.hear("No, thank you.", kT0 + 4).ended);
}

}  // namespace
}  // namespace cobot::dialog
