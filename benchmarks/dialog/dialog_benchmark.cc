// Dialog understanding on a held-out set of phrasings (heldout_phrasings.tsv, written before the
// parser and grounding were tuned and never used by the unit tests), over its own floor
// (bench_floor.tsv). Reports intent accuracy, first-guess and after-dialog grounding accuracy,
// and the questions the robot asks per task when a simulated user answers truthfully; then the
// speed of parsing and grounding (Google Benchmark).
//
//   dialog_benchmark [--data DIR] [google benchmark flags]
#include "benchmarks/dialog/bench_data.h"
#include "robot/dialog/dialog_manager.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cobot::dialog {
namespace {

// Books everything; records the last booking.
class RecordingAgent final : public SchedulingAgent {
 public:
  std::optional<Task> booked;
  BookResult book(const Task& task, BookingMode, const std::string&) override {
    booked = task;
    return {true, "", 1};
  }
  CancelResult cancelCurrent(const std::string&, const std::string&, const std::string&) override {
    return {CancelStatus::Cancelled, ""};
  }
  CompleteResult completeCarriedDelivery(const std::string&, const std::string&) override {
    return {CompleteStatus::Completed, ""};
  }
};

bool isTask(Intent i) { return i == Intent::NewTaskNow || i == Intent::NewTaskLater; }

// What a truthful user says to the robot's question.
std::string answer(const DialogManager& dialog, const Example& ex, const Map& map) {
  const Question& q = dialog.question();
  const std::string& expected = q.slot == Slot::Start ? ex.start : ex.destination;
  auto say_place = [&](const std::string& id) {
    if (id.empty()) return std::string("never mind");
    const auto i = map.indexOf(id);
    return i ? map.places()[*i].name : id;
  };
  switch (dialog.state()) {
    case DialogState::Confirming: return expected.empty() || q.options.front() == expected ? "yes" : "no";
    case DialogState::Choosing: {
      static const char* kOrdinal[] = {"the first one", "the second one", "the third one", "the fourth one",
                                       "the fifth one"};
      for (std::size_t i = 0; i < q.options.size() && i < 5; ++i)
        if (q.options[i] == expected) return kOrdinal[i];
      return "none of them";
    }
    case DialogState::AskingSlot:
      switch (q.slot) {
        case Slot::PlaceOf:
        case Slot::Destination:
        case Slot::Start: return say_place(expected);
        case Slot::Object: return ex.object.empty() ? "a box" : ex.object;
        case Slot::Recipient: return ex.recipient.empty() ? "never mind" : ex.recipient;
        case Slot::Message: return "the seminar is at noon";
        case Slot::UserName: return "Alex";
        case Slot::Pin: return "one two three four";
        case Slot::None: return "never mind";
      }
      return "never mind";
    default: return "no";
  }
}

int runAccuracy(const std::string& dir) {
  const Map map = loadFloor(dir + "/bench_floor.tsv");
  const auto examples = loadExamples(dir + "/heldout_phrasings.tsv");
  constexpr TimeMs kT0 = 1'800'000'000'000;

  int intent_ok = 0, tasks = 0, type_ok = 0, grounded = 0, first_ok = 0, final_ok = 0, questions = 0, names = 0,
      booked = 0;
  std::vector<std::string> misses;
  for (const auto& ex : examples) {
    KnowledgeBase kb(map);  // fresh: nothing learned from earlier examples
    const Parse p = parse(ex.text, Lexicon{kb.personWords()});
    const bool intent_right = p.intent == ex.intent;
    intent_ok += intent_right;
    if (!intent_right) misses.push_back("intent  " + ex.text + "  -> " + std::string(toString(p.intent)));
    if (!isTask(ex.intent)) continue;
    ++tasks;
    const bool type_right = p.task.type && toString(*p.task.type) == ex.type;
    type_ok += type_right;
    if (!type_right && intent_right) misses.push_back("type    " + ex.text);

    if (ex.destination.empty()) continue;
    ++grounded;
    const std::string phrase = p.task.type == TaskType::DeliverMessage ? p.task.recipient : p.task.destination;
    const Grounding g = kb.groundPlace(phrase);
    const bool first_right = g.best() && g.best()->target == ex.destination;
    first_ok += first_right;
    if (!first_right)
      misses.push_back("first   " + ex.text + "  -> '" + phrase + "' " + (g.best() ? g.best()->target : "(none)"));

    RecordingAgent agent;
    RequestHandler handler(agent, map);
    RobotContext robot{"cobot1", Task{}, false, "lobby"};
    robot.current->destination = "elevator";
    robot.current->owner_name = "Someone";
    robot.current->planned_end = kT0 + kMinuteMs;
    DialogManager dialog(kb, handler, [&] { return robot; });
    TimeMs t = kT0;
    dialog.start(t);
    dialog.hear(ex.text, t += kSecondMs);
    for (int turn = 0; turn < 8 && dialog.active() && !agent.booked; ++turn) {
      const DialogState s = dialog.state();
      if (s != DialogState::Confirming && s != DialogState::Choosing && s != DialogState::AskingSlot) break;
      // The booker's name is asked once per conversation, whatever the phrasing: counted apart.
      ++(dialog.question().slot == Slot::UserName ? names : questions);
      dialog.hear(answer(dialog, ex, map), t += kSecondMs);
    }
    booked += agent.booked.has_value();
    const bool right = agent.booked && agent.booked->destination == ex.destination &&
                       (ex.start.empty() || agent.booked->start_location == ex.start);
    final_ok += right;
    if (!right)
      misses.push_back("ground  " + ex.text + "  -> " + (agent.booked ? agent.booked->destination : "(not booked)"));
  }
  const auto pct = [](int a, int b) { return b ? 100.0 * a / b : 0.0; };
  std::printf("held-out phrasings: %zu (%d task requests, %d with a destination to ground)\n", examples.size(), tasks,
              grounded);
  std::printf("intent accuracy:                    %5.1f %% (%d/%zu)\n",
              pct(intent_ok, static_cast<int>(examples.size())), intent_ok, examples.size());
  std::printf("task type accuracy (task requests): %5.1f %% (%d/%d)\n", pct(type_ok, tasks), type_ok, tasks);
  std::printf("grounding, first guess:             %5.1f %% (%d/%d)\n", pct(first_ok, grounded), first_ok, grounded);
  std::printf("grounding, after the dialog:        %5.1f %% (%d/%d)\n", pct(final_ok, grounded), final_ok, grounded);
  std::printf(
      "questions asked per task:           %5.2f (%d questions, %d tasks booked; and %d for the booker's name)\n",
      grounded ? static_cast<double>(questions) / grounded : 0.0, questions, booked, names);
  std::printf("misses:\n");
  for (const auto& m : misses) std::printf("  %s\n", m.c_str());
  std::fflush(stdout);
  return 0;
}

std::string g_dir = COBOT_SOURCE_DIR "/benchmarks/dialog";

void BM_Parse(benchmark::State& state) {
  const auto examples = loadExamples(g_dir + "/heldout_phrasings.tsv");
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(parse(examples[i++ % examples.size()].text));
}
BENCHMARK(BM_Parse);

void BM_GroundPlace(benchmark::State& state) {
  const Map map = loadFloor(g_dir + "/bench_floor.tsv");
  const KnowledgeBase kb(map);
  const char* phrases[] = {"the meeting room", "room 7405", "manuela's office", "the kitchn", "the lounge"};
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(kb.groundPlace(phrases[i++ % 5]));
}
BENCHMARK(BM_GroundPlace);

}  // namespace
}  // namespace cobot::dialog

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--data") == 0) cobot::dialog::g_dir = argv[i + 1];
  try {
    cobot::dialog::runAccuracy(cobot::dialog::g_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dialog_benchmark: %s\n", e.what());
    return 1;
  }
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--data") == 0) {
      ++i;
      continue;
    }
    args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
