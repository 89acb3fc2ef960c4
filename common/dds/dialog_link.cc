#include "common/dds/dialog_link.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <atomic>
#include <map>

namespace cobot::dds {

struct DialogLink::Impl {
  struct Robot {
    std::unique_ptr<Writer<msg::DialogInput>> input;
    std::unique_ptr<Reader<msg::DialogOutput>> output;
  };
  std::string speaker;
  // Utterance numbers rise from the wall clock in microseconds at the start, so that another
  // process speaking as the same speaker later (a second `cobotctl say`) uses new ones.
  std::atomic<std::int64_t> next_utterance{
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count()};
  std::function<void(const RobotWords&)> on_words;
  std::map<std::string, Robot> robots;  // last: their readers' callbacks use the members above
};

DialogLink::DialogLink(Node& node, std::string speaker, const std::vector<std::string>& robots,
                       std::function<void(const RobotWords&)> on_words)
    : impl_(std::make_unique<Impl>()) {
  impl_->speaker = std::move(speaker);
  impl_->on_words = std::move(on_words);
  for (const auto& id : robots) {
    auto& robot = impl_->robots[id];
    robot.input = node.writer<msg::DialogInput>(topics::robot(id, topics::kDialogInput), qos::kRequest);
    robot.output = node.reader<msg::DialogOutput>(
        topics::robot(id, topics::kDialogOutput), qos::kRequest, [impl = impl_.get(), id](const msg::DialogOutput& o) {
          // Its topic says whose words these are.
          if (!impl->on_words || o.robot_id() != id) return;
          impl->on_words({id, o.stamp_ms(), o.text(), o.dialog_state(), o.end_of_dialog(), o.speaker_id(),
                          o.in_reply_to(), o.reply_complete()});
        });
  }
}

DialogLink::~DialogLink() = default;

bool DialogLink::waitForRobots(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  };
  for (const auto& [id, robot] : impl_->robots) {
    if (!robot.input->waitForReaders(1, left()) || !robot.output->waitForWriters(1, left())) return false;
  }
  return true;
}

std::int64_t DialogLink::pressSpeak(const std::string& robot, TimeMs stamp) { return send(robot, "", true, stamp); }

std::int64_t DialogLink::say(const std::string& robot, const std::string& text, TimeMs stamp) {
  return send(robot, text, false, stamp);
}

std::int64_t DialogLink::send(const std::string& robot, const std::string& text, bool speak_button, TimeMs stamp) {
  auto it = impl_->robots.find(robot);
  if (it == impl_->robots.end()) return 0;
  const std::int64_t utterance = impl_->next_utterance++;
  msg::DialogInput in;
  in.robot_id(robot);
  in.speaker_id(impl_->speaker);
  in.stamp_ms(stamp);
  in.speak_button(speak_button);
  in.text(text);
  in.utterance_id(utterance);
  return it->second.input->write(in) ? utterance : 0;
}

}  // namespace cobot::dds
