#include "robot/dialog/parser.h"
#include "robot/dialog/text.h"

#include <gtest/gtest.h>

namespace cobot::dialog {
namespace {

struct Case {
  const char* text;
  Intent intent;
  std::optional<TaskType> type = std::nullopt;
  const char* destination = "";
  const char* start = "";
  const char* object = "";
};

class ParserPhrasings : public ::testing::TestWithParam<Case> {};

TEST_P(ParserPhrasings, IntentTypeAndSlots) {
  const Case& c = GetParam();
  const Parse p = parse(c.text, Lexicon{{"manuela", "veloso", "brian", "coltin"}});
  EXPECT_EQ(toString(p.intent), toString(c.intent)) << c.text;
  EXPECT_EQ(p.task.type, c.type) << c.text;
  EXPECT_EQ(p.task.destination, c.destination) << c.text;
  EXPECT_EQ(p.task.start, c.start) << c.text;
  EXPECT_EQ(p.task.object, c.object) << c.text;
}

using TT = TaskType;
INSTANTIATE_TEST_SUITE_P(
    Issue6, ParserPhrasings,
    ::testing::Values(
        Case{"could you take me to the kitchen", Intent::NewTaskNow, TT::DeliverObject, "the kitchen", "here"},
        Case{"Go to the meeting room.", Intent::NewTaskNow, TT::GoToLocation, "the meeting room"},
        Case{"what are you doing", Intent::Inquiry}, Case{"Where are you going?", Intent::Inquiry},
        Case{"bring this to Room 7412 once you are done", Intent::NewTaskLater, TT::DeliverObject, "room 7412", "here"},
        Case{"after your current task take the stapler from 7401 to 7420", Intent::NewTaskLater, TT::DeliverObject,
             "7420", "7401", "stapler"},
        Case{"never mind, cancel that", Intent::CancelTask}, Case{"cancel your task", Intent::CancelTask},
        Case{"thanks, I got the package", Intent::ThanksGotIt}, Case{"yes", Intent::Yes},
        Case{"yeah that's right", Intent::Yes}, Case{"no", Intent::No}, Case{"my name is Adam", Intent::Name},
        Case{"I'm Adam", Intent::Name}));

INSTANTIATE_TEST_SUITE_P(
    MorePhrasings, ParserPhrasings,
    ::testing::Values(
        Case{"CoBot, please go to 7405 right now", Intent::NewTaskNow, TT::GoToLocation, "7405"},
        Case{"go to room 7402 later", Intent::NewTaskLater, TT::GoToLocation, "room 7402"},
        Case{"when you are done go to the elevator", Intent::NewTaskLater, TT::GoToLocation, "the elevator"},
        Case{"escort me to the elevator", Intent::NewTaskNow, TT::DeliverObject, "the elevator", "here"},
        Case{"I need to go to the kitchen, can you guide me", Intent::NewTaskNow, TT::DeliverObject, "the kitchen",
             "here"},
        Case{"bring me the stapler from the supply closet", Intent::NewTaskNow, TT::DeliverObject, "here",
             "the supply closet", "stapler"},
        Case{"drop off the mail at room 7410", Intent::NewTaskNow, TT::DeliverObject, "room 7410", "here", "mail"},
        Case{"what’s your task", Intent::Inquiry}, Case{"are you busy right now?", Intent::Inquiry},
        Case{"abort", Intent::CancelTask}, Case{"I don't need you anymore, please cancel", Intent::CancelTask},
        Case{"thank you", Intent::Thanks}, Case{"no thanks", Intent::No}, Case{"that is not right", Intent::No},
        Case{"of course", Intent::Yes}, Case{"I am looking for the kitchen", Intent::Unknown},
        Case{"do it after your current task then", Intent::NewTaskLater},
        Case{"start telepresence in the meeting room", Intent::NewTaskNow, TT::Telepresence, "the meeting room"}));

TEST(Parser, MessageHasRecipientAndTextAsWritten) {
  const Parse p = parse("tell Manuela that the meeting moved to 3 PM", Lexicon{{"manuela", "veloso"}});
  EXPECT_EQ(p.intent, Intent::NewTaskNow);
  EXPECT_EQ(p.task.type, TaskType::DeliverMessage);
  EXPECT_EQ(p.task.recipient, "manuela");
  EXPECT_EQ(p.task.message, "the meeting moved to 3 PM");
}

TEST(Parser, LexiconSplitsAFullNameFromAMessageWithoutThat) {
  const Parse p = parse("tell brian coltin lunch is ready", Lexicon{{"brian", "coltin"}});
  EXPECT_EQ(p.task.recipient, "brian coltin");
  EXPECT_EQ(p.task.message, "lunch is ready");
}

TEST(Parser, MultiObjectDeliverHasLegs) {
  const Parse p = parse("take the stapler to 7401 and the mug to 7420");
  ASSERT_EQ(p.task.type, TaskType::MultiObjectDeliver);
  EXPECT_EQ(p.task.legs, (std::vector<Leg>{{"stapler", "7401"}, {"mug", "7420"}}));
}

TEST(Parser, NameAlongsideARequest) {
  const Parse p = parse("I'm Adam, could you go to the kitchen");
  EXPECT_EQ(p.intent, Intent::NewTaskNow);
  EXPECT_EQ(p.name, "Adam");
  EXPECT_EQ(parse("i am adam").name, "Adam");
  EXPECT_EQ(parse("I am going to the kitchen").name, "");
}

TEST(Parser, GarbageEmptyHugeAndNonAsciiAreUnknownOrSafe) {
  EXPECT_EQ(parse("").intent, Intent::Unknown);
  EXPECT_EQ(parse("   \t\n").intent, Intent::Unknown);
  EXPECT_EQ(parse("%$#@!&*(){}[]").intent, Intent::Unknown);
  EXPECT_EQ(parse(std::string("\0\x01\x02", 3)).intent, Intent::Unknown);
  EXPECT_EQ(parse("\xff\xfe\xfd garbage \xc3").intent, Intent::Unknown);
  EXPECT_EQ(parse("日本語のテキスト").intent, Intent::Unknown);
  const Parse umlaut = parse("geh zum Büro 7405");
  EXPECT_EQ(umlaut.intent, Intent::Unknown);

  std::string huge;
  while (huge.size() < 100 * 1024) huge += "go to the kitchen and ";
  const Parse big = parse(huge);
  EXPECT_LE(big.raw.size(), kMaxUtteranceBytes);
  EXPECT_EQ(big.intent, Intent::NewTaskNow);  // the first sentence still counts
}

TEST(Parser, NonAsciiNameIsKept) { EXPECT_EQ(parse("my name is José").name, "José"); }

TEST(Parser, NBestPrefersTheHypothesisThatParses) {
  const Parse p = parseBest({{"go to the kitten", 0.5}, {"goat of the kitchen", 0.45}, {"who tooth kitchen", 0.6}});
  EXPECT_EQ(p.intent, Intent::NewTaskNow);
  EXPECT_EQ(p.task.destination, "the kitten");
  const Parse unknown = parseBest({{"blah blah", 0.9}});
  EXPECT_EQ(unknown.intent, Intent::Unknown);
  EXPECT_EQ(unknown.raw, "blah blah");
  EXPECT_EQ(parseBest({}).intent, Intent::Unknown);
}

TEST(Parser, IntentNamesRoundTrip) {
  for (Intent i : {Intent::Inquiry, Intent::NewTaskNow, Intent::NewTaskLater, Intent::CancelTask, Intent::Yes,
                   Intent::No, Intent::Name, Intent::Thanks, Intent::ThanksGotIt, Intent::Unknown})
    EXPECT_EQ(parseIntent(toString(i)), i);
  EXPECT_FALSE(parseIntent("MAYBE"));
}

TEST(Parser, Choices) {
  EXPECT_EQ(parseChoice("the first one", 3), 0u);
  EXPECT_EQ(parseChoice("number 2 please", 3), 1u);
  EXPECT_EQ(parseChoice("the last one", 3), 2u);
  EXPECT_EQ(parseChoice("third", 2), std::nullopt);
  EXPECT_EQ(parseChoice("7405", 3), std::nullopt);
}

TEST(Text, TokenizerNormalises) {
  const auto w = tokenize("I'm at Manuela's office, don't wait!");
  std::vector<std::string> words;
  for (const auto& x : w) words.push_back(x.text);
  EXPECT_EQ(words, (std::vector<std::string>{"i", "am", "at", "manuela", "office", "do", "not", "wait"}));
  EXPECT_EQ(w[3].raw, "Manuela");
}

TEST(Text, RoomNumbersSaidInWordsReadAsDigits) {
  const auto read = [](std::string_view said) {
    std::string out;
    for (const auto& w : readSpokenNumbers(tokenize(said))) out += (out.empty() ? "" : " ") + w.text;
    return out;
  };
  EXPECT_EQ(read("go to seventy four twelve"), "go to 7412");
  EXPECT_EQ(read("seven four one two please"), "7412 please");
  EXPECT_EQ(read("room seventy four oh five"), "room 7405");
  EXPECT_EQ(read("seventy four zero five"), "7405");
  EXPECT_EQ(read("seventy four hundred"), "7400");
  EXPECT_EQ(read("seven hundred twelve"), "712");
  EXPECT_EQ(read("seven hundred forty two"), "742");
  EXPECT_EQ(read("74 12"), "7412");
  // Short runs are words, not room numbers.
  EXPECT_EQ(read("bring two coffees to seventy four twelve"), "bring two coffees to 7412");
  EXPECT_EQ(read("oh go to the kitchen"), "oh go to the kitchen");
  EXPECT_EQ(read("twenty one"), "twenty one");
}

TEST(Parser, ARoomNumberSaidInWordsIsTheDestination) {
  EXPECT_EQ(parse("go to seventy four oh five").task.destination, "7405");
  EXPECT_EQ(parse("uh take me to room seven four one two").task.destination, "room 7412");
}

TEST(Text, APinIsEveryDigitSaid) {
  EXPECT_EQ(spokenDigits("1 2 3 4"), "1234");
  EXPECT_EQ(spokenDigits("my PIN is oh seven 1 1"), "0711");
  EXPECT_EQ(spokenDigits("four seven one 1"), "4711");
  EXPECT_EQ(spokenDigits("hm"), "");
}

TEST(Text, CapNeverSplitsACharacter) {
  const std::string s = "ab\xc3\xa9";  // "abé"
  EXPECT_EQ(capUtf8(s, 3), "ab");
  EXPECT_EQ(capUtf8(s, 4), s);
}

}  // namespace
}  // namespace cobot::dialog
