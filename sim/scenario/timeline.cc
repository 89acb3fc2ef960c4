#include "sim/scenario/scenario.h"

#include "common/text.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace cobot::sim {
namespace {

std::string lower(std::string_view s) { return asciiLower(s); }

std::string describe(const Expectation& e) {
  struct {
    std::string operator()(const TaskCompletes& x) const {
      return "task '" + x.label + "' completes by " + formatSimTime(x.by);
    }
    std::string operator()(const ReplyContains& x) const {
      return "a reply of " + x.robot + " contains '" + x.phrase + "'" + (x.by ? " by " + formatSimTime(*x.by) : "");
    }
    std::string operator()(const ReachesPlace& x) const {
      return x.robot + " reaches " + x.place + " by " + formatSimTime(x.by);
    }
  } visitor;
  return std::visit(visitor, e);
}

std::optional<TimeMs> deadlineOf(const Expectation& e) {
  if (const auto* r = std::get_if<ReplyContains>(&e)) return r->by;
  if (const auto* t = std::get_if<TaskCompletes>(&e)) return t->by;
  return std::get<ReachesPlace>(e).by;
}

std::string metres(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", d);
  return buf;
}

}  // namespace

ScenarioTimeline::ScenarioTimeline(std::vector<TimedAction> actions) : actions_(std::move(actions)) {
  std::stable_sort(actions_.begin(), actions_.end(),
                   [](const TimedAction& a, const TimedAction& b) { return a.at < b.at; });
}

std::vector<TimedAction> ScenarioTimeline::due(TimeMs now) {
  std::vector<TimedAction> out;
  while (next_ < actions_.size() && actions_[next_].at <= now) out.push_back(actions_[next_++]);
  return out;
}

std::optional<TimeMs> ScenarioTimeline::nextAt() const {
  if (done()) return std::nullopt;
  return actions_[next_].at;
}

std::string_view toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::Pending: return "pending";
    case Verdict::Passed: return "passed";
    case Verdict::Failed: return "failed";
  }
  return "pending";
}

Expectations::Expectations(std::vector<ExpectationItem> items, const Map& map) {
  for (auto& item : items) {
    Tracked t;
    t.item = std::move(item);
    if (const auto* r = std::get_if<ReachesPlace>(&t.item.what)) {
      if (const Place* p = map.findPlace(r->place)) {
        t.place = p->pose.position();
      } else {
        t.failure = "unknown place '" + r->place + "'";
      }
    }
    tracked_.push_back(std::move(t));
  }
}

void Expectations::taskEnded(std::string_view label, TaskStatus status, TimeMs t) {
  for (auto& x : tracked_) {
    const auto* e = std::get_if<TaskCompletes>(&x.item.what);
    if (!e || e->label != label || x.passed_at || !x.failure.empty()) continue;
    if (status != TaskStatus::Completed) {
      x.failure = "task ended " + std::string(toString(status)) + " at " + formatSimTime(t);
    } else if (t > e->by) {
      x.failure = "completed late, at " + formatSimTime(t);
    } else {
      x.passed_at = t;
      x.evidence = "completed at " + formatSimTime(t);
    }
  }
}

void Expectations::reply(std::string_view robot, std::string_view text, TimeMs t) {
  for (auto& x : tracked_) {
    const auto* e = std::get_if<ReplyContains>(&x.item.what);
    if (!e || e->robot != robot || x.passed_at || (e->by && t > *e->by)) continue;
    x.evidence = std::string(text);
    if (lower(text).find(lower(e->phrase)) != std::string::npos) x.passed_at = t;
  }
}

void Expectations::robotPose(std::string_view robot, const Pose2& pose, TimeMs t) {
  for (auto& x : tracked_) {
    const auto* e = std::get_if<ReachesPlace>(&x.item.what);
    if (!e || e->robot != robot || !x.place || x.passed_at || t > e->by) continue;
    const double d = (pose.position() - *x.place).norm();
    if (x.closest < 0.0 || d < x.closest) x.closest = d;
    if (d <= e->within) {
      x.passed_at = t;
      x.evidence = "within " + metres(d) + " at " + formatSimTime(t);
    }
  }
}

std::vector<ExpectationResult> Expectations::results(TimeMs now, bool final) const {
  std::vector<ExpectationResult> out;
  for (const auto& x : tracked_) {
    ExpectationResult r{x.item.line, describe(x.item.what), Verdict::Pending, {}};
    const auto deadline = deadlineOf(x.item.what);
    if (x.passed_at) {
      r.verdict = Verdict::Passed;
      r.reason = std::holds_alternative<ReplyContains>(x.item.what)
                     ? "replied at " + formatSimTime(*x.passed_at) + ": '" + x.evidence + "'"
                     : x.evidence;
    } else if (!x.failure.empty()) {
      r.verdict = Verdict::Failed;
      r.reason = x.failure;
    } else if (final || (deadline && now > *deadline)) {
      r.verdict = Verdict::Failed;
      const std::string by = deadline ? formatSimTime(*deadline) : "the end";
      if (std::holds_alternative<TaskCompletes>(x.item.what)) {
        r.reason = "not completed by " + by;
      } else if (std::holds_alternative<ReplyContains>(x.item.what)) {
        r.reason = x.evidence.empty() ? "no reply by " + by : "no such reply by " + by + "; last: '" + x.evidence + "'";
      } else {
        r.reason = x.closest < 0.0 ? "no pose of the robot seen by " + by
                                   : "not there by " + by + "; closest " + metres(x.closest);
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

bool allPassed(const std::vector<ExpectationResult>& results) {
  return std::all_of(results.begin(), results.end(), [](const auto& r) { return r.verdict == Verdict::Passed; });
}

}  // namespace cobot::sim
