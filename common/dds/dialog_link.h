// Talking to robots over the dialog topics, for whoever stands in for a person at a robot:
// cobotctl's say / interrupt / dialog and the end-to-end tests. Writes DialogInput as one
// speaker (the "Speak" button, or an utterance) and hands each DialogOutput a robot publishes
// (its words in a dialog, and what it says while executing: asks, messages) to a callback.
#pragma once

#include "common/dds/node.h"
#include "common/time.h"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cobot::dds {

// One line a robot said (a DialogOutput).
struct RobotWords {
  std::string robot;
  TimeMs stamp = 0;   // the robot's clock when it said it
  std::string text;   // may be empty on the line that only ends a dialog
  std::string state;  // the dialog state it rests in ("asking", "anything_else", ...), or
                      // "executing" for what its tasks make it say outside a dialog
  bool end_of_dialog = false;
  std::string to;                // the speaker addressed; empty: nobody
  std::int64_t in_reply_to = 0;  // the utterance (DialogLink's number) this line answers; 0: none
  bool reply_complete = false;   // the last line of that reply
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

  // The robot's "Speak" button: it stops and greets (or says it is talking with someone else).
  // `stamp`: the sender's clock (0: none). The utterance's number, which the robot's reply
  // carries in RobotWords::in_reply_to; 0 for a robot not given to the constructor, or when the
  // write failed.
  std::int64_t pressSpeak(const std::string& robot, TimeMs stamp = 0);
  // One utterance to the robot: it continues the speaker's conversation, starts one when the
  // robot is free, or answers the ask it is making. Its number, as pressSpeak's.
  std::int64_t say(const std::string& robot, const std::string& text, TimeMs stamp = 0);

 private:
  std::int64_t send(const std::string& robot, const std::string& text, bool speak_button, TimeMs stamp);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cobot::dds
