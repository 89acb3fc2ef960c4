// Seeded random and mutated samples of the wire types the server and the robots read, for the
// fuzz tests (in-process, and over DDS against real processes). A third of the samples are a
// well-formed one as the fleet sends it, slightly varied, so that they reach deep into the cores;
// a third are such a sample with one to four fields replaced by something hostile (random bytes
// of any length, strings just past their limit, UTF-8 the JSON writer rejects, control characters,
// NaN, infinities and huge numbers, extreme integers and times, enums out of range, sequences of
// any size); a third are hostile throughout. The same seed gives the same samples.
#pragma once

#include "common/dds/types.h"
#include "common/time.h"

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace cobot::fuzz {

struct SampleOptions {
  TimeMs now = 1'800'000'000'000;  // well-formed samples are stamped around this time
  std::vector<std::string> robots{"cobot1", "cobot2"};
  // Places of the map, for well-formed tasks.
  std::vector<std::string> places{"7405", "7412", "kitchen", "lobby", "the meeting room", "elevator"};
  // The longest string and sequence drawn (a few are this long): memory and time per sample.
  std::size_t max_text = 100'000;
  std::size_t max_sequence = 6'000;
};

class SampleSource {
 public:
  explicit SampleSource(std::uint64_t seed, SampleOptions options = {});

  msg::BookingRequest booking();
  msg::CancelRequest cancel();
  msg::QueryRequest query();
  msg::SessionRequest session();  // sign-ins mostly with wrong passwords, sign-outs of made-up tokens
  msg::UserRequest users();
  msg::AuditRequest audit();
  msg::RobotStatus status();
  msg::TaskEvent event();
  msg::RobotSchedule schedule();
  msg::LaserScan scan();
  msg::Odometry odometry();
  msg::DialogInput dialog();
  msg::SetPoseRequest setPose();
  msg::SimClock clock();

  // The time well-formed samples are stamped with; advance it as the fuzz run goes on.
  void setNow(TimeMs now) { options_.now = now; }
  // Task ids that well-formed events, cancels and statuses name (the ones booked so far).
  void setKnownTasks(std::vector<std::int64_t> ids) { tasks_ = std::move(ids); }

  // The building blocks, for other generators.
  std::string text();                               // any bytes, any length
  std::string wellFormed(std::size_t max);          // short printable UTF-8
  double number();                                  // NaN, infinities, huge, tiny, ordinary
  std::int64_t integer();                           // extremes, times, small
  std::size_t count(std::size_t limit);             // around 0, around `limit`, or large
  std::uint32_t enumeration(std::uint32_t values);  // in range mostly
  bool chance(double p);
  std::uint64_t pick(std::uint64_t n);

 private:
  enum class Kind { Good, Mutated, Hostile };
  Kind kind();
  std::int64_t taskId();
  std::string robot();
  std::string place();
  msg::TaskDescriptor task(bool hostile);
  void mutate(msg::TaskDescriptor& t);

  // Constructing a generated type registers its IDL's type objects again (tens of microseconds,
  // node.h); copies do not. Every sample starts as a copy of one of these.
  struct Prototypes;
  std::shared_ptr<const Prototypes> proto_;
  std::mt19937_64 rng_;
  SampleOptions options_;
  std::vector<std::int64_t> tasks_;
  std::uint64_t counter_ = 0;
};

}  // namespace cobot::fuzz
