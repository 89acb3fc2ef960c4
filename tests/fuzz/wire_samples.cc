#include "tests/fuzz/wire_samples.h"

#include "common/dds/limits.h"

#include <cmath>
#include <limits>

namespace cobot::fuzz {
namespace {

using namespace dds::limits;

// UTF-8 the JSON writer rejects, and other bytes that have broken text handling somewhere.
const std::vector<std::string> kNastyBytes{"\xC0\xAF",
                                           "\xE0\x80\xAF",
                                           "\xF0\x80\x80\xAF",
                                           "\xED\xA0\x80",
                                           "\xED\xBF\xBF",
                                           "\xF4\x90\x80\x80",
                                           "\xF5\x80",
                                           "\xFF",
                                           "\x80",
                                           "\xE2\x82",
                                           std::string("\0", 1),
                                           "\x1b[2J",
                                           "\r\n",
                                           "\t",
                                           "%s%n",
                                           "'; DROP TABLE tasks; --",
                                           "\xEF\xBB\xBF",
                                           "\xE2\x80\xAE",
                                           "\xF0\x9F\xA4\x96",
                                           "{\"a\":",
                                           "\\u0000",
                                           "..",
                                           "/etc/passwd"};

const std::vector<std::string> kWords{"cobot1",
                                      "cobot2",
                                      "7405",
                                      "kitchen",
                                      "Ann",
                                      "Manuela Veloso",
                                      "pending",
                                      "what are you doing",
                                      "cancel your task",
                                      "go to the kitchen",
                                      "yes",
                                      "no",
                                      "coffee",
                                      "navigate",
                                      "ask",
                                      "thanks",
                                      "deliver the cups to 7412"};

}  // namespace

struct SampleSource::Prototypes {
  msg::TaskDescriptor task;
  msg::TaskStop stop;
  msg::SpeechHypothesis hypothesis;
  msg::BookingRequest booking;
  msg::CancelRequest cancel;
  msg::QueryRequest query;
  msg::SessionRequest session;
  msg::UserRequest user;
  msg::AuditRequest audit;
  msg::RobotStatus status;
  msg::TaskEvent event;
  msg::RobotSchedule schedule;
  msg::LaserScan scan;
  msg::Odometry odometry;
  msg::DialogInput dialog;
  msg::SetPoseRequest set_pose;
  msg::SimClock clock;
};

SampleSource::SampleSource(std::uint64_t seed, SampleOptions options)
    : proto_(std::make_shared<const Prototypes>()), rng_(seed), options_(std::move(options)) {}

bool SampleSource::chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
std::uint64_t SampleSource::pick(std::uint64_t n) { return n == 0 ? 0 : rng_() % n; }

SampleSource::Kind SampleSource::kind() {
  switch (pick(3)) {
    case 0: return Kind::Good;
    case 1: return Kind::Mutated;
    default: return Kind::Hostile;
  }
}

std::string SampleSource::wellFormed(std::size_t max) {
  std::string s = kWords[pick(kWords.size())];
  if (chance(0.3)) s += " " + std::to_string(pick(1000));
  if (s.size() > max) s.resize(max);
  return s;
}

std::string SampleSource::text() {
  switch (pick(10)) {
    case 0: return {};
    case 1: return wellFormed(64);
    case 2: {  // a good word with something nasty inside
      std::string s = wellFormed(64);
      s.insert(pick(s.size() + 1), kNastyBytes[pick(kNastyBytes.size())]);
      return s;
    }
    case 3: {  // just at or past a limit
      const std::size_t limits[] = {kMaxRobotId, kMaxName, kMaxEmail, kMaxMessage, kMaxShort, kMaxSpeech, kMaxClientId};
      return std::string(limits[pick(std::size(limits))] + pick(3), 'a' + static_cast<char>(pick(26)));
    }
    case 4: {  // random bytes, short
      std::string s(pick(40), '\0');
      for (auto& c : s) c = static_cast<char>(rng_());
      return s;
    }
    case 5: {  // long, rarely very long: a random printable block over and over (cheap to make)
      const std::size_t n = chance(0.05) ? options_.max_text : pick(3000);
      char block[61];
      for (auto& c : block) c = static_cast<char>(0x20 + pick(95));
      std::string s(n, '\0');
      for (std::size_t i = 0; i < n; ++i) s[i] = block[i % sizeof block];
      return s;
    }
    case 6: {  // valid multi-byte text
      std::string s;
      for (std::size_t i = 0, n = 1 + pick(12); i < n; ++i) s += i % 2 ? "\xC3\xAB" : "\xE5\xB1\xB1";
      return s;
    }
    case 7: return kNastyBytes[pick(kNastyBytes.size())];
    default: return wellFormed(200);
  }
}

double SampleSource::number() {
  switch (pick(12)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return std::numeric_limits<double>::max();
    case 4: return -std::numeric_limits<double>::max();
    case 5: return std::numeric_limits<double>::denorm_min();
    case 6: return -0.0;
    case 7: return 1e12 * (chance(0.5) ? 1 : -1);
    case 8: return std::uniform_real_distribution<double>(-1.0, 2.0)(rng_);
    default: return std::uniform_real_distribution<double>(-100.0, 100.0)(rng_);
  }
}

std::int64_t SampleSource::integer() {
  switch (pick(10)) {
    case 0: return std::numeric_limits<std::int64_t>::max();
    case 1: return std::numeric_limits<std::int64_t>::min();
    case 2: return 0;
    case 3: return -1;
    case 4: return static_cast<std::int64_t>(pick(100));
    case 5: return options_.now + static_cast<std::int64_t>(pick(4 * kHourMs)) - kHourMs;
    case 6: return kLatestTime + static_cast<std::int64_t>(pick(3)) - 1;
    case 7: return kEarliestTime - static_cast<std::int64_t>(pick(2));
    case 8: return std::numeric_limits<std::int64_t>::max() - static_cast<std::int64_t>(pick(kHourMs));
    default: return static_cast<std::int64_t>(rng_());
  }
}

std::size_t SampleSource::count(std::size_t limit) {
  switch (pick(6)) {
    case 0: return 0;
    case 1: return limit;
    case 2: return limit + 1;
    case 3: return std::min(options_.max_sequence, limit * 2 + pick(options_.max_sequence));
    default: return pick(std::min<std::size_t>(limit, 6) + 1);
  }
}

std::uint32_t SampleSource::enumeration(std::uint32_t values) {
  if (chance(0.85)) return static_cast<std::uint32_t>(pick(values));
  return chance(0.5) ? values + static_cast<std::uint32_t>(pick(3)) : static_cast<std::uint32_t>(rng_());
}

std::int64_t SampleSource::taskId() {
  if (!tasks_.empty() && chance(0.8)) return tasks_[pick(tasks_.size())];
  return chance(0.5) ? static_cast<std::int64_t>(pick(50)) : integer();
}

std::string SampleSource::robot() {
  if (chance(0.85)) return options_.robots[pick(options_.robots.size())];
  return chance(0.5) ? "mallory" : text();
}

std::string SampleSource::place() {
  if (chance(0.9)) return options_.places[pick(options_.places.size())];
  return text();
}

msg::TaskDescriptor SampleSource::task(bool hostile) {
  msg::TaskDescriptor t = proto_->task;
  t.task_type(static_cast<msg::TaskType>(pick(5)));
  t.destination(place());
  t.start_location(place());
  t.object_name("coffee");
  t.owner_name(chance(0.5) ? "Ann" : "Manuela Veloso");
  t.owner_email("ann@example.org");
  t.message("Lunch is at noon.");
  const TimeMs start = options_.now + static_cast<TimeMs>(pick(30 * kMinuteMs));
  t.start_time_ms(start);
  t.end_time_ms(start + kHourMs + static_cast<TimeMs>(pick(kHourMs)));
  t.priority(1 + static_cast<int>(pick(10)));
  if (t.task_type() == msg::TASK_MULTI_OBJECT_DELIVER) {
    for (int i = 0; i < 2; ++i) {
      msg::TaskStop s = proto_->stop;
      s.place(place());
      s.action(i == 0 ? msg::STOP_PICKUP : msg::STOP_DROPOFF);
      s.object_name("cup");
      t.stops().push_back(s);
    }
  }
  if (hostile)
    for (int i = 0; i < 16; ++i) mutate(t);
  return t;
}

void SampleSource::mutate(msg::TaskDescriptor& t) {
  switch (pick(16)) {
    case 0: t.id(integer()); break;
    case 1: t.task_type(static_cast<msg::TaskType>(enumeration(5))); break;
    case 2: t.start_location(text()); break;
    case 3: t.destination(text()); break;
    case 4: t.start_time_ms(integer()); break;
    case 5: t.end_time_ms(integer()); break;
    case 6: t.object_name(text()); break;
    case 7: t.owner_name(text()); break;
    case 8: t.owner_email(text()); break;
    case 9: t.message(text()); break;
    case 10: {
      t.stops().assign(count(kMaxStops), proto_->stop);
      for (auto& s : t.stops()) {
        s.place(chance(0.5) ? place() : text());
        s.action(static_cast<msg::StopAction>(enumeration(2)));
        s.object_name(chance(0.7) ? "cup" : text());
      }
      break;
    }
    case 11: t.priority(static_cast<std::int32_t>(integer())); break;
    case 12: t.status(static_cast<msg::TaskStatus>(enumeration(6))); break;
    case 13: t.robot_id(text()); break;
    case 14: t.planned_start_ms(integer()); break;
    default: t.planned_end_ms(integer()); break;
  }
}

msg::BookingRequest SampleSource::booking() {
  const Kind k = kind();
  msg::BookingRequest b = proto_->booking;
  b.client_id("fuzz-client");
  b.request_id("fuzz-" + std::to_string(++counter_));
  b.mode(static_cast<msg::BookingMode>(pick(3)));
  b.robot_id(robot());
  b.task(task(k == Kind::Hostile));
  if (b.mode() != msg::BOOK_WINDOW && chance(0.5)) {
    b.task().start_time_ms(0);
    b.task().end_time_ms(0);
  }
  if (chance(0.05)) b.request_id("fuzz-" + std::to_string(pick(counter_ + 1)));  // an id used before
  if (k != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(4); i < n; ++i) {
      switch (pick(5)) {
        case 0: b.client_id(text()); break;
        case 1: b.request_id(text()); break;
        case 2: b.mode(static_cast<msg::BookingMode>(enumeration(3))); break;
        case 3: b.robot_id(text()); break;
        default: mutate(b.task()); break;
      }
    }
  }
  return b;
}

msg::CancelRequest SampleSource::cancel() {
  msg::CancelRequest c = proto_->cancel;
  c.client_id("fuzz-client");
  c.request_id("fuzz-" + std::to_string(++counter_));
  c.task_id(chance(0.3) ? 0 : taskId());
  c.robot_id(robot());
  c.requester(chance(0.5) ? "Ann" : chance(0.5) ? "Manuela Veloso" : "mallory");
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(5)) {
        case 0: c.client_id(text()); break;
        case 1: c.request_id(text()); break;
        case 2: c.task_id(integer()); break;
        case 3: c.robot_id(text()); break;
        default: c.requester(text()); break;
      }
    }
  }
  return c;
}

msg::QueryRequest SampleSource::query() {
  msg::QueryRequest q = proto_->query;
  q.client_id("fuzz-client");
  q.request_id("fuzz-" + std::to_string(++counter_));
  q.kind(static_cast<msg::QueryKind>(pick(3)));
  if (chance(0.3)) q.robot_filter(robot());
  if (chance(0.3)) q.status_filter(chance(0.7) ? "pending" : "bogus");
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(5)) {
        case 0: q.client_id(text()); break;
        case 1: q.request_id(text()); break;
        case 2: q.kind(static_cast<msg::QueryKind>(enumeration(3))); break;
        case 3: q.robot_filter(text()); break;
        default: q.status_filter(text()); break;
      }
    }
  }
  return q;
}

msg::SessionRequest SampleSource::session() {
  msg::SessionRequest s = proto_->session;
  s.client_id("fuzz-client");
  s.request_id("fuzz-" + std::to_string(++counter_));
  s.op(static_cast<msg::SessionOp>(pick(2)));
  s.user(chance(0.5) ? "Demo Operator" : wellFormed(24));
  s.password(wellFormed(32));
  s.token(wellFormed(48));
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(6)) {
        case 0: s.client_id(text()); break;
        case 1: s.reply_to(text()); break;
        case 2: s.op(static_cast<msg::SessionOp>(enumeration(2))); break;
        case 3: s.user(text()); break;
        case 4: s.password(text()); break;
        default: s.token(text()); break;
      }
    }
  }
  return s;
}

msg::UserRequest SampleSource::users() {
  msg::UserRequest u = proto_->user;
  u.client_id("fuzz-client");
  u.request_id("fuzz-" + std::to_string(++counter_));
  u.token(wellFormed(48));
  u.op(static_cast<msg::UserOp>(pick(5)));
  u.name(wellFormed(24));
  u.email(wellFormed(16) + "@example.org");
  u.administrator(chance(0.5));
  u.secret(wellFormed(16));
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(6)) {
        case 0: u.request_id(text()); break;
        case 1: u.token(text()); break;
        case 2: u.op(static_cast<msg::UserOp>(enumeration(5))); break;
        case 3: u.name(text()); break;
        case 4: u.email(text()); break;
        default: u.secret(text()); break;
      }
    }
  }
  return u;
}

msg::AuditRequest SampleSource::audit() {
  msg::AuditRequest a = proto_->audit;
  a.client_id("fuzz-client");
  a.request_id("fuzz-" + std::to_string(++counter_));
  a.token(wellFormed(48));
  a.since_ms(chance(0.5) ? 0 : options_.now - static_cast<TimeMs>(pick(kHourMs)));
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(2); i < n; ++i) {
      switch (pick(3)) {
        case 0: a.reply_to(text()); break;
        case 1: a.token(text()); break;
        default: a.since_ms(integer()); break;
      }
    }
  }
  return a;
}

msg::RobotStatus SampleSource::status() {
  msg::RobotStatus s = proto_->status;
  // Statuses name a few robots only (any name joins the fleet, and each costs the planner), and
  // mostly at one spot each (a robot that moves costs it a new row of travel times).
  const std::uint64_t who = pick(options_.robots.size() + 2);
  s.robot_id() = who < options_.robots.size()    ? options_.robots[who]
                 : who == options_.robots.size() ? "mallory"
                                                 : "intruder";
  s.stamp_ms(options_.now);
  const bool moved = chance(0.03);
  s.pose().x(moved ? std::uniform_real_distribution<double>(5.0, 60.0)(rng_) : 10.0 + 5.0 * static_cast<double>(who));
  s.pose().y(moved ? std::uniform_real_distribution<double>(5.0, 25.0)(rng_) : 21.0);
  s.pose().theta(moved ? std::uniform_real_distribution<double>(-3.0, 3.0)(rng_) : 0.0);
  s.pose_confidence(chance(0.8) ? 1.0 : 0.5);
  s.mode(static_cast<msg::RobotMode>(pick(6)));
  s.current_task_id(chance(0.5) ? 0 : taskId());
  s.current_action("navigate");
  s.eta_ms(chance(0.5) ? 0 : options_.now + static_cast<TimeMs>(pick(kHourMs)));
  if (chance(0.2)) s.objects_carried({"coffee"});
  s.schedule_revision(static_cast<std::int64_t>(pick(10)));
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(4); i < n; ++i) {
      switch (pick(12)) {
        case 0: s.robot_id() = text().substr(0, kMaxRobotId); break;
        case 1: s.stamp_ms(integer()); break;
        case 2: s.pose().x(number()); break;
        case 3: s.pose().y(number()); break;
        case 4: s.pose().theta(number()); break;
        case 5: s.pose_confidence(number()); break;
        case 6: s.mode(static_cast<msg::RobotMode>(enumeration(6))); break;
        case 7: s.current_task_id(integer()); break;
        case 8: s.current_task_type(static_cast<msg::TaskType>(enumeration(5))); break;
        case 9: s.current_action(text()); break;
        case 10: s.eta_ms(integer()); break;
        default: {
          s.objects_carried().assign(count(kMaxObjectsCarried), std::string());
          for (auto& o : s.objects_carried()) o = chance(0.5) ? "cup" : text();
        }
      }
    }
  }
  return s;
}

msg::TaskEvent SampleSource::event() {
  msg::TaskEvent e = proto_->event;
  e.robot_id(robot());
  e.task_id(taskId());
  e.kind(static_cast<msg::TaskEventKind>(pick(6)));
  e.action_index(static_cast<std::int32_t>(pick(4)));
  e.action("navigate");
  e.stamp_ms(options_.now);
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(7)) {
        case 0: e.robot_id(text()); break;
        case 1: e.task_id(integer()); break;
        case 2: e.kind(static_cast<msg::TaskEventKind>(enumeration(6))); break;
        case 3: e.action_index(static_cast<std::int32_t>(integer())); break;
        case 4: e.action(text()); break;
        case 5: e.detail(text()); break;
        default: e.stamp_ms(integer()); break;
      }
    }
  }
  return e;
}

msg::RobotSchedule SampleSource::schedule() {
  const Kind k = kind();
  msg::RobotSchedule s = proto_->schedule;
  s.robot_id() = robot().substr(0, kMaxRobotId);
  s.revision(static_cast<std::int64_t>(++counter_));
  s.computed_at_ms(options_.now);
  for (std::uint64_t i = 0, n = pick(4); i < n; ++i) {
    msg::TaskDescriptor t = task(k == Kind::Hostile);
    t.id(1 + static_cast<std::int64_t>(pick(40)));
    t.robot_id(std::string(s.robot_id().c_str()));
    t.planned_start_ms(options_.now + static_cast<TimeMs>(pick(kMinuteMs)));
    t.planned_end_ms(t.planned_start_ms() + kMinuteMs);
    s.tasks().push_back(t);
  }
  if (k != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(5)) {
        case 0: s.robot_id() = text().substr(0, kMaxRobotId); break;
        case 1: s.revision(integer()); break;
        case 2: s.computed_at_ms(integer()); break;
        case 3: s.tasks().resize(count(kMaxTasksPerSchedule), proto_->task); break;
        default:
          if (!s.tasks().empty()) mutate(s.tasks()[pick(s.tasks().size())]);
      }
    }
  }
  return s;
}

msg::LaserScan SampleSource::scan() {
  msg::LaserScan s = proto_->scan;
  s.robot_id() = robot().substr(0, kMaxRobotId);
  s.stamp_ms(options_.now);
  s.angle_min(-1.5708f);
  s.angle_increment(0.0175f);
  s.range_min(0.05f);
  s.range_max(10.0f);
  std::vector<float> ranges(181);
  for (auto& r : ranges)
    r = chance(0.1) ? std::numeric_limits<float>::infinity() : 0.3f + static_cast<float>(pick(900)) / 100.0f;
  s.ranges(std::move(ranges));
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(4); i < n; ++i) {
      switch (pick(8)) {
        case 0: s.robot_id() = text().substr(0, kMaxRobotId); break;
        case 1: s.stamp_ms(integer()); break;
        case 2: s.angle_min(static_cast<float>(number())); break;
        case 3: s.angle_increment(static_cast<float>(number())); break;
        case 4: s.range_min(static_cast<float>(number())); break;
        case 5: s.range_max(static_cast<float>(number())); break;
        case 6: s.ranges().resize(count(kMaxScanBeams), static_cast<float>(number())); break;
        default:
          if (!s.ranges().empty()) s.ranges()[pick(s.ranges().size())] = static_cast<float>(number());
      }
    }
  }
  return s;
}

msg::Odometry SampleSource::odometry() {
  msg::Odometry o = proto_->odometry;
  o.robot_id() = robot().substr(0, kMaxRobotId);
  o.stamp_ms(options_.now);
  o.pose().x(std::uniform_real_distribution<double>(-5.0, 5.0)(rng_));
  o.pose().y(std::uniform_real_distribution<double>(-5.0, 5.0)(rng_));
  o.vx(0.5);
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(7)) {
        case 0: o.robot_id() = text().substr(0, kMaxRobotId); break;
        case 1: o.stamp_ms(integer()); break;
        case 2: o.pose().x(number()); break;
        case 3: o.pose().theta(number()); break;
        case 4: o.vx(number()); break;
        case 5: o.vy(number()); break;
        default: o.omega(number()); break;
      }
    }
  }
  return o;
}

msg::DialogInput SampleSource::dialog() {
  msg::DialogInput d = proto_->dialog;
  d.robot_id() = robot().substr(0, kMaxRobotId);
  d.speaker_id(chance(0.5) ? "passerby-" + std::to_string(pick(5)) : "cobotctl");
  d.stamp_ms(options_.now);
  d.speak_button(chance(0.3));
  d.text(chance(0.2) ? std::string() : wellFormed(200));
  if (chance(0.3)) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      msg::SpeechHypothesis h = proto_->hypothesis;
      h.text(wellFormed(200));
      h.confidence(std::uniform_real_distribution<double>(0.0, 1.0)(rng_));
      d.alternatives().push_back(h);
    }
  }
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(6)) {
        case 0: d.robot_id() = text().substr(0, kMaxRobotId); break;
        case 1: d.speaker_id(text()); break;
        case 2: d.stamp_ms(integer()); break;
        case 3: d.text(text()); break;
        case 4: {
          d.alternatives().assign(count(kMaxAlternatives), proto_->hypothesis);
          for (auto& h : d.alternatives()) {
            h.text(chance(0.5) ? wellFormed(100) : text());
            h.confidence(number());
          }
          break;
        }
        default: d.speak_button(!d.speak_button());
      }
    }
  }
  return d;
}

msg::SetPoseRequest SampleSource::setPose() {
  msg::SetPoseRequest r = proto_->set_pose;
  r.client_id("fuzz-client");
  r.request_id("fuzz-" + std::to_string(++counter_));
  r.robot_id(robot());
  r.pose().x(std::uniform_real_distribution<double>(5.0, 60.0)(rng_));
  r.pose().y(std::uniform_real_distribution<double>(5.0, 25.0)(rng_));
  if (chance(0.05)) r.request_id("fuzz-" + std::to_string(pick(counter_ + 1)));
  if (kind() != Kind::Good) {
    for (std::uint64_t i = 0, n = 1 + pick(3); i < n; ++i) {
      switch (pick(8)) {
        case 0: r.client_id(text()); break;
        case 1: r.request_id(text()); break;
        case 2: r.robot_id(text()); break;
        case 3: r.pose().x(number()); break;
        case 4: r.pose().y(number()); break;
        case 5: r.pose().theta(number()); break;
        case 6: r.sigma_xy(number()); break;
        default: r.sigma_theta(number()); break;
      }
    }
  }
  return r;
}

msg::SimClock SampleSource::clock() {
  msg::SimClock c = proto_->clock;
  c.sim_time_ms(options_.now + static_cast<TimeMs>(pick(kSecondMs)));
  c.rate(1.0);
  c.paused(false);
  if (kind() != Kind::Good) {
    switch (pick(3)) {
      case 0: c.sim_time_ms(integer()); break;
      case 1: c.rate(number()); break;
      default: c.paused(true); break;
    }
  }
  return c;
}

}  // namespace cobot::fuzz
