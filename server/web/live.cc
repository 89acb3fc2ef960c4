#include "server/web/live.h"

#include "server/web/api.h"

namespace cobot::web {

using nlohmann::json;

std::string sseMessage(const std::string& event, const json& data) {
  return "event: " + event + "\ndata: " + dump(data) + "\n\n";
}

std::optional<std::string> Subscription::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return std::nullopt;
  std::string m = std::move(queue_.front());
  queue_.pop_front();
  return m;
}

void Subscription::push(std::string message) {
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(std::move(message));
  }
  ready_.notify_one();
}

std::size_t Subscription::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::shared_ptr<Subscription> LiveHub::subscribe(TimeMs now) {
  auto s = std::make_shared<Subscription>(capacity_);
  s->push(sseMessage("snapshot", snapshot(now)));
  std::lock_guard lock(mutex_);
  subscribers_.push_back(s);
  return s;
}

void LiveHub::onStatus(const RobotStatus& status) {
  std::lock_guard lock(mutex_);
  statuses_[status.robot] = status;
  silent_.erase(status.robot);
  dirty_ = true;
}

void LiveHub::onStatusLost(const std::string& robot) {
  std::lock_guard lock(mutex_);
  dirty_ = silent_.insert(robot).second || dirty_;
}

void LiveHub::onPerson(const Person& person) {
  std::lock_guard lock(mutex_);
  people_[person.id] = person;
  dirty_ = true;
}

void LiveHub::onPersonGone(const std::string& id) {
  std::lock_guard lock(mutex_);
  dirty_ = people_.erase(id) > 0 || dirty_;
}

void LiveHub::onSchedule(const RobotSchedule& schedule) {
  {
    std::lock_guard lock(mutex_);
    auto it = schedules_.find(schedule.robot);
    if (it != schedules_.end() && it->second.revision > schedule.revision) return;
    schedules_[schedule.robot] = schedule;
  }
  broadcast(sseMessage("schedule", toJson(schedule)));
}

void LiveHub::onServer(bool up, const std::vector<std::string>& robots, TimeMs now) {
  bool changed = false;
  {
    std::lock_guard lock(mutex_);
    changed = up != server_up_ || (up && robots != robots_);
    server_up_ = up;
    if (up) robots_ = robots;
  }
  if (changed) broadcast(sseMessage("server", {{"up", up}, {"robots", robots}, {"now", now}}));
}

void LiveHub::onTaskChanged(TaskId id, const std::string& what) {
  broadcast(sseMessage("task", {{"id", id}, {"change", what}}));
}

json LiveHub::posesJson(TimeMs now) const {
  json robots = json::array(), people = json::array();
  for (const auto& [id, s] : statuses_) {
    json r = toJson(s);
    r["reporting"] = !silent_.count(id);
    robots.push_back(std::move(r));
  }
  for (const auto& [id, p] : people_)
    people.push_back(
        {{"id", p.id}, {"x", p.pose.x}, {"y", p.pose.y}, {"theta", p.pose.theta}, {"activity", p.activity}});
  return {{"now", now}, {"robots", robots}, {"people", people}};
}

void LiveHub::tick(TimeMs now) {
  std::string message;
  {
    std::lock_guard lock(mutex_);
    if (dirty_) {
      message = sseMessage("poses", posesJson(now));
      dirty_ = false;
      last_tick_ = now;
    } else if (now - last_tick_ >= kSecondMs || now < last_tick_) {
      message = sseMessage("tick", {{"now", now}, {"server", server_up_}});
      last_tick_ = now;
    }
  }
  if (!message.empty()) broadcast(message);
}

json LiveHub::snapshot(TimeMs now) const {
  std::lock_guard lock(mutex_);
  json j = posesJson(now);
  json schedules = json::array();
  for (const auto& [id, s] : schedules_) schedules.push_back(toJson(s));
  j["schedules"] = schedules;
  j["server"] = server_up_;
  j["fleet"] = robots_;
  return j;
}

std::vector<RobotStatus> LiveHub::statuses() const {
  std::lock_guard lock(mutex_);
  std::vector<RobotStatus> out;
  for (const auto& [id, s] : statuses_) out.push_back(s);
  return out;
}

std::vector<RobotSchedule> LiveHub::schedules() const {
  std::lock_guard lock(mutex_);
  std::vector<RobotSchedule> out;
  for (const auto& [id, s] : schedules_) out.push_back(s);
  return out;
}

bool LiveHub::serverUp() const {
  std::lock_guard lock(mutex_);
  return server_up_;
}

std::vector<std::string> LiveHub::robots() const {
  std::lock_guard lock(mutex_);
  return robots_;
}

std::size_t LiveHub::subscribers() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& w : subscribers_) n += !w.expired();
  return n;
}

void LiveHub::broadcast(const std::string& message) {
  std::vector<std::shared_ptr<Subscription>> live;
  {
    std::lock_guard lock(mutex_);
    std::erase_if(subscribers_, [](const auto& w) { return w.expired(); });
    for (const auto& w : subscribers_)
      if (auto s = w.lock()) live.push_back(std::move(s));
  }
  for (const auto& s : live) s->push(message);
}

}  // namespace cobot::web
