// The live picture of the fleet the website pushes to browsers with Server-Sent Events: the
// latest status of every robot, its schedule, the people of a simulated fleet and whether the
// server answers; and the fan-out of changes to every open stream. Poses are sent in batches
// (one "poses" event with every robot and person) at the rate tick() is called; schedules,
// task changes and the server's state as they happen. A slow browser loses its oldest events,
// never blocks the others. Pure: the DDS adapter feeds it, the HTTP adapter drains it.
#pragma once

#include "common/fleet.h"
#include "common/time.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cobot::web {

struct Person {
  std::string id;
  Pose2 pose;
  std::string activity;
};

// One SSE message: "event: NAME\ndata: JSON\n\n".
std::string sseMessage(const std::string& event, const nlohmann::json& data);

class LiveHub;

// One browser's stream: the messages queued for it, oldest first.
class Subscription {
 public:
  explicit Subscription(std::size_t capacity) : capacity_(capacity) {}
  // The next message, waiting up to `timeout`; nullopt when none came (send a keep-alive).
  std::optional<std::string> next(std::chrono::milliseconds timeout);
  void push(std::string message);
  std::size_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::string> queue_;
  std::size_t capacity_;
  std::size_t dropped_ = 0;
};

class LiveHub {
 public:
  explicit LiveHub(std::size_t queue_capacity = 256) : capacity_(queue_capacity) {}

  // A new stream; its first message is a "snapshot" of everything known. It stops receiving
  // when the last shared_ptr to it goes.
  std::shared_ptr<Subscription> subscribe(TimeMs now);

  void onStatus(const RobotStatus& status);
  // The robot's status writer went away or lost its liveliness (a killed robot): its last status
  // stays, marked "reporting": false, until it reports again.
  void onStatusLost(const std::string& robot);
  void onPerson(const Person& person);
  void onPersonGone(const std::string& id);
  void onSchedule(const RobotSchedule& schedule);
  // The server answered (or stopped answering); `robots` are the fleet's robots as it names them.
  void onServer(bool up, const std::vector<std::string>& robots, TimeMs now);
  // A task was booked or cancelled through this website.
  void onTaskChanged(TaskId id, const std::string& what);
  // Sends a "poses" event when any pose changed since the last tick, and a "tick" with the
  // fleet's time once a second otherwise (the Gantt chart's "now", and a sign of life).
  void tick(TimeMs now);

  nlohmann::json snapshot(TimeMs now) const;
  std::vector<RobotStatus> statuses() const;
  std::vector<RobotSchedule> schedules() const;
  bool serverUp() const;
  std::vector<std::string> robots() const;
  std::size_t subscribers() const;

 private:
  void broadcast(const std::string& message);
  nlohmann::json posesJson(TimeMs now) const;  // under mutex_

  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::map<std::string, RobotStatus> statuses_;
  std::set<std::string> silent_;
  std::map<std::string, RobotSchedule> schedules_;
  std::map<std::string, Person> people_;
  std::vector<std::string> robots_;
  bool server_up_ = false;
  bool dirty_ = false;
  TimeMs last_tick_ = 0;
  std::vector<std::weak_ptr<Subscription>> subscribers_;
};

}  // namespace cobot::web
