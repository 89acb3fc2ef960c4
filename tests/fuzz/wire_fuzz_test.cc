// In-process fuzzing of every wire type the server and the robots read, through the path their
// DDS adapters take: the boundary check (dds::admit, as every Reader does), the conversion, and
// the core's handler -- BookingService for BookingRequest, CancelRequest, QueryRequest,
// RobotStatus and TaskEvent (as ServerNode feeds it); the executive, the pose sources (odometry
// and the localizer), the operator's pose check, the Speak gate and the dialog manager, and the
// fleet clock for RobotSchedule, Odometry, LaserScan, SetPoseRequest, DialogInput and SimClock
// (as RobotNode and ClockFollower feed them). Seeded (the seed is printed; COBOT_FUZZ_SEED and
// COBOT_FUZZ_SAMPLES change it and the count), 100,000+ samples per run. Nothing may throw, crash
// or hang, and afterwards each core still answers a normal request.
#include "tests/dialog/dialog_world.h"
#include "tests/fuzz/wire_samples.h"

#include "common/dds/convert.h"
#include "common/dds/validate.h"
#include "common/map.h"
#include "common/travel_oracle.h"
#include "robot/core/pose_source.h"
#include "robot/dds/robot_convert.h"
#include "robot/dialog/dialog_manager.h"
#include "robot/dialog/speak_gate.h"
#include "robot/executive/executive.h"
#include "server/booking/booking_service.h"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace cobot::fuzz {
namespace {

namespace fs = std::filesystem;
constexpr TimeMs kT0 = 1'800'000'000'000;

std::uint64_t envOr(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

const Map& officeMap() {
  static const Map map = std::get<Map>(loadMap(defaultMapPath()));
  return map;
}
const TravelOracle& oracle() {
  static const TravelOracle o(officeMap());
  return o;
}

// Where a throwaway database goes: memory-backed when the machine has /dev/shm (every booking
// commits, and synchronous=FULL on a disk would make the run minutes long).
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  return dir / ("cobot_fuzz_" + std::to_string(::getpid()) + "_" + name);
}

void removeDatabase(const fs::path& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path.string() + suffix);
}

// Counts, per wire type, the samples drawn and the ones the boundary let through.
struct Tally {
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> by_type;
  std::uint64_t total() const {
    std::uint64_t n = 0;
    for (const auto& [type, c] : by_type) n += c.first;
    return n;
  }
  void print(const std::string& who) const {
    std::cout << who << ":";
    for (const auto& [type, c] : by_type) std::cout << " " << type << " " << c.first << " (" << c.second << " passed)";
    std::cout << "\n";
  }
};

// The boundary as a Reader applies it; true when the sample may be used.
template <typename T>
bool passes(const T& sample, const std::string& type, Tally& tally) {
  static std::atomic<std::uint64_t> refused{0};
  auto& [drawn, passed] = tally.by_type[type];
  ++drawn;
  if (dds::admit(sample, "fuzz/" + type, refused)) return false;
  ++passed;
  return true;
}

TEST(WireFuzz, TheServerCoreTakesAnySampleAndStillBooks) {
  const std::uint64_t seed = envOr("COBOT_FUZZ_SEED", 12);
  const std::uint64_t samples = envOr("COBOT_FUZZ_SAMPLES", 40'000);
  std::cout << "server fuzz: seed " << seed << ", " << samples << " samples\n";
  spdlog::set_level(spdlog::level::err);  // the cores log every refusal (at a limited rate)

  const fs::path db = scratch("server.sqlite");
  server::ServiceOptions options;
  options.booking_budget = std::chrono::milliseconds(5);
  options.replan_budget = std::chrono::milliseconds(20);
  const std::vector<server::RobotState> robots{{.id = "cobot1", .pose = officeMap().findPlace("elevator")->pose},
                                               {.id = "cobot2", .pose = officeMap().findPlace("lobby")->pose}};
  std::unique_ptr<store::TaskStore> store;
  std::unique_ptr<server::BookingService> service;
  SampleSource source(seed, {.now = kT0});
  Tally tally;
  std::vector<std::int64_t> booked;
  std::size_t accepted = 0;
  TimeMs now = kT0;
  // The open tasks a fuzzed server piles up make every re-plan slower: a fresh database every
  // `epoch` samples keeps the run short (the first of each epoch also restores a service).
  constexpr std::uint64_t kEpoch = 2'000;
  const auto fresh = [&] {
    service.reset();
    store.reset();
    removeDatabase(db);
    store = std::make_unique<store::TaskStore>(store::TaskStore::open(db));
    store->upsertUser({"Manuela Veloso", "mmv@example.org", store::UserRole::Administrator});
    service = std::make_unique<server::BookingService>(oracle(), *store, robots, options);
    service->restore(now);
    booked.clear();
    source.setKnownTasks(booked);
  };
  const auto started = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < samples; ++i) {
    now += 200;
    source.setNow(now);
    if (i % kEpoch == 0) fresh();
    SCOPED_TRACE("seed " + std::to_string(seed) + ", sample " + std::to_string(i));
    try {
      switch (source.pick(5)) {
        case 0: {
          const auto w = source.booking();
          if (!passes(w, "BookingRequest", tally)) break;
          const auto reply = service->book(dds::fromWire<BookingRequest>(w), now);
          EXPECT_NE(reply.status, ReplyStatus::Error) << reply.reason;  // an internal error, not an answer
          if (reply.status == ReplyStatus::Success) {
            ++accepted;
            booked.push_back(reply.task_id);
            source.setKnownTasks(booked);
          }
          break;
        }
        case 1: {
          const auto w = source.cancel();
          if (!passes(w, "CancelRequest", tally)) break;
          // Who may cancel is the accounts' to decide (RequestGate): here the owner's name.
          const auto request = dds::fromWire<CancelRequest>(w);
          service->cancel(request, now, [&](const Task& task) {
            const bool owner = !request.requester.empty() && request.requester == task.owner_name;
            return server::CancelVerdict{owner, request.requester, owner ? "" : "not the owner", ""};
          });
          break;
        }
        case 2: {
          const auto w = source.query();
          if (passes(w, "QueryRequest", tally)) service->query(dds::fromWire<QueryRequest>(w), now);
          break;
        }
        case 3: {
          const auto w = source.status();
          if (passes(w, "RobotStatus", tally)) service->onStatus(dds::fromWire<RobotStatus>(w), now);
          break;
        }
        default: {
          const auto w = source.event();
          if (passes(w, "TaskEvent", tally)) service->onEvent(dds::fromWire<TaskEvent>(w), now);
        }
      }
      // What the adapter's loop does between requests.
      if (i % 50 == 0) {
        service->tick(now);
        service->takeChangedSchedules(now);
      }
      if (i % 2000 == 0) service->improve(now);
    } catch (const std::exception& e) {
      FAIL() << "threw: " << e.what();
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  tally.print("server");
  std::cout << "server fuzz: " << tally.total() << " samples in " << seconds << " s, " << accepted
            << " bookings accepted\n";
  EXPECT_EQ(tally.total(), samples);
  EXPECT_GT(accepted, samples / 1000) << "the fuzzer hardly reached the scheduler";
  for (const auto& [type, c] : tally.by_type)
    EXPECT_GT(c.second, c.first / 10) << type << ": the boundary let almost nothing in";

  // It still answers, books and publishes.
  now += kMinuteMs;
  const auto pong = service->query({.kind = QueryKind::Ping}, now);
  EXPECT_EQ(pong.status, ReplyStatus::Success);
  for (const auto& id : {"cobot1", "cobot2"})
    service->onStatus(RobotStatus{.robot = id, .stamp = now, .pose = robots[id == std::string("cobot1") ? 0 : 1].pose},
                      now);
  BookingRequest normal;
  normal.task.type = TaskType::GoToLocation;
  normal.task.destination = "7405";
  normal.task.owner_name = "Ann";
  normal.task.window_start = now;
  normal.task.window_end = now + 6 * kHourMs;
  const auto reply = service->book(normal, now);
  EXPECT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  service.reset();
  store.reset();
  removeDatabase(db);
}

// One robot's cores, fed as RobotNode feeds them; a body that arrives wherever it is sent.
struct Robot {
  Robot()
      : executive("cobot1", oracle()),
        odometry_pose(robot::makeOdometryPose(officeMap().findPlace("elevator")->pose)),
        localizer_pose(robot::makeLocalizerPose(officeMap(), officeMap().findPlace("elevator")->pose, kT0)),
        kb(officeMap()),
        handler(agent, officeMap()),
        dialog(kb, handler, [this] { return agent.robot; }) {}

  // One control step, as RobotNode's; the task events it gives.
  std::vector<TaskEvent> step(TimeMs now) {
    const executive::Directive d = executive.tick(now, odometry_pose->pose(), feedback);
    if (d.kind == executive::Directive::Kind::Navigate)
      feedback = {d.goal_id, executive::NavFeedback::State::Arrived, ""};
    if (executive.status().asking && now % 3 == 0) executive.respond(now);
    executive.setInDialog(dialog.active(), now);
    executive.takeUtterances();
    dialog.tick(now);
    return executive.takeEvents();
  }

  executive::Executive executive;
  executive::NavFeedback feedback;
  std::unique_ptr<robot::PoseSource> odometry_pose;
  std::unique_ptr<robot::PoseSource> localizer_pose;
  dialog::testing::FakeAgent agent;
  dialog::KnowledgeBase kb;
  dialog::RequestHandler handler;
  dialog::DialogManager dialog;
  dialog::SpeakGate gate;
  SimClock clock;
};

TEST(WireFuzz, TheRobotCoresTakeAnySampleAndStillWork) {
  const std::uint64_t seed = envOr("COBOT_FUZZ_SEED", 34);
  const std::uint64_t samples = envOr("COBOT_FUZZ_SAMPLES", 65'000);
  std::cout << "robot fuzz: seed " << seed << ", " << samples << " samples\n";
  spdlog::set_level(spdlog::level::err);

  Robot r;
  SampleSource source(seed + 1, {.now = kT0});
  Tally tally;
  std::uint64_t localized = 0;
  std::int64_t highest_revision = 0;
  TimeMs now = kT0;
  const auto started = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; i < samples; ++i) {
    now += 50;
    source.setNow(now);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", sample " + std::to_string(i));
    try {
      switch (source.pick(6)) {
        case 0: {
          const auto w = source.schedule();
          if (!passes(w, "RobotSchedule", tally)) break;
          auto schedule = dds::fromWire<RobotSchedule>(w);
          if (r.executive.setSchedule(schedule, now)) highest_revision = std::max(highest_revision, schedule.revision);
          break;
        }
        case 1: {
          const auto w = source.odometry();
          if (!passes(w, "Odometry", tally)) break;
          const Pose2 odom = dds::fromWire<Pose2>(w.pose());
          r.odometry_pose->addOdometry(odom, w.stamp_ms());
          r.localizer_pose->addOdometry(odom, w.stamp_ms());
          break;
        }
        case 2: {
          const auto w = source.scan();
          if (!passes(w, "LaserScan", tally)) break;
          const auto scan = robot::toScanData(w);
          r.odometry_pose->addScan(scan, now);
          // The localizer costs milliseconds a scan: every 40th well-formed one goes to it.
          if (localized * 40 < tally.by_type["LaserScan"].second) {
            r.localizer_pose->addScan(scan, now);
            ++localized;
          }
          break;
        }
        case 3: {
          const auto w = source.setPose();
          if (!passes(w, "SetPoseRequest", tally)) break;
          const auto request = dds::fromWire<SetPoseRequest>(w);
          if (!robot::checkGivenPose(officeMap(), request.pose, request.sigma_xy, request.sigma_theta)) {
            r.odometry_pose->setPose(request.pose, now, request.sigma_xy, request.sigma_theta);
            r.localizer_pose->setPose(request.pose, now, request.sigma_xy, request.sigma_theta);
          }
          break;
        }
        case 4: {
          const auto w = source.dialog();
          if (!passes(w, "DialogInput", tally)) break;
          const auto nbest = robot::nbestOf(w);
          if ((w.speak_button() || (!r.dialog.active() && !nbest.empty())) && !r.gate.admit(w.speaker_id(), now)) break;
          if (w.speak_button()) r.dialog.start(now);
          if (nbest.size() == 1) r.dialog.hear(nbest.front().text, now);
          if (nbest.size() > 1) r.dialog.hear(nbest, now);
          break;
        }
        default: {
          const auto w = source.clock();
          if (passes(w, "SimClock", tally)) r.clock.set(w.sim_time_ms(), w.rate());
        }
      }
      r.step(now);
    } catch (const std::exception& e) {
      FAIL() << "threw: " << e.what();
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  tally.print("robot");
  std::cout << "robot fuzz: " << tally.total() << " samples in " << seconds << " s, " << localized
            << " scans localized, " << r.gate.ignored() << " Speak presses ignored\n";
  EXPECT_EQ(tally.total(), samples);
  for (const auto& [type, c] : tally.by_type)
    EXPECT_GT(c.second, c.first / 10) << type << ": the boundary let almost nothing in";

  // Still a robot: a normal schedule is carried out, the pose is a pose, and it answers a
  // passer-by (after any rest its dialog cap imposed).
  now += 10 * kMinuteMs;
  EXPECT_TRUE(std::isfinite(r.localizer_pose->pose().x) && std::isfinite(r.odometry_pose->pose().theta));
  Task go;
  go.id = 999'999;
  go.type = TaskType::GoToLocation;
  go.destination = "7405";
  go.owner_name = "Ann";
  go.window_start = now;
  go.window_end = now + kHourMs;
  go.robot = "cobot1";
  go.planned_start = now;
  go.planned_end = now + kMinuteMs;
  ASSERT_TRUE(r.executive.setSchedule({"cobot1", highest_revision + 1, now, {go}}, now));
  bool started_it = false, completed = false;
  for (int k = 0; k < 2000 && !completed; ++k) {
    for (const auto& e : r.step(now += 100)) {
      started_it = started_it || (e.task_id == go.id && e.kind == TaskEventKind::Started);
      completed = completed || (e.task_id == go.id && e.kind == TaskEventKind::Completed);
    }
  }
  EXPECT_TRUE(started_it);
  EXPECT_TRUE(completed);
  while (r.dialog.active()) r.dialog.tick(now += kSecondMs);
  now += 10 * kMinuteMs;  // past a rest after a capped session
  ASSERT_TRUE(r.gate.admit("after-fuzz", now));
  const auto hello = r.dialog.start(now);
  ASSERT_FALSE(hello.say.empty());
  EXPECT_EQ(hello.say.front(), "Hello, what can I do for you?");
  EXPECT_FALSE(r.dialog.hear("what are you doing", now + kSecondMs).say.empty());
}

}  // namespace
}  // namespace cobot::fuzz
