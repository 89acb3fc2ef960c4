// Talking to robots over the dialog topics, for whoever stands in for a person at a robot:
// cobotctl's say / interrupt / dialog and the end-to-end tests. Writes DialogInput as one
// speaker (the "Speak" button, or an utterance) and hands each DialogOutput a robot publishes
// (its words in a dialog, and what it says while executing: asks, messages) to a callback.
#pragma once

#include "common/dds/node.h"
#include "common/time.h"

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cobot::dds {

// One line a robot said (a DialogOutput).
struct RobotWords {
  std::string robot;
  TimeMs stamp = 0;        // the robot's clock when it said it
  std::string text;        // may be empty on the line that only ends a dialog
  std::string state;       // the dialog state it rests in ("asking", "anything_else", ...), or
                           // "executing" for what its tasks make it say outside a dialog
  bool end_of_dialog = false;
};

class DialogLink {
 public:
  // Talks with `robots` (each on its own dialog topics). `on_words` runs on the middleware's
  // thread for every line of theirs: keep it quick.
  DialogLink(Node& node, std::string speaker, const std::vector<std::string>& robots,
             std::function<void(const RobotWords&)> on_words);
  ~DialogLink();

  // True once every robot listens to its input and speaks on its output: a word sent before a
  // robot matched is lost.
  bool waitForRobots(std::chrono::milliseconds timeout) const;

  // The robot's "Speak" button: it stops and greets. `stamp`: the sender's clock (0: none).
  // False for a robot not given to the constructor, or when the write failed.
  bool pressSpeak(const std::string& robot, TimeMs stamp = 0);
  // One utterance to the robot (in a dialog, or the answer to the ask it is making).
  bool say(const std::string& robot, const std::string& text, TimeMs stamp = 0);

 private:
  bool send(const std::string& robot, const std::string& text, bool speak_button, TimeMs stamp);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::dds
