#include "common/dds/dialog_link.h"

#include "common/dds/qos.h"
#include "common/dds/topics.h"

namespace cobot::dds {

struct DialogLink::Impl {
  std::string speaker;
  std::function<void(const RobotWords&)> on_words;
  std::unique_ptr<Writer<msg::DialogInput>> input;
  std::unique_ptr<Reader<msg::DialogOutput>> output;  // last: its callback uses the members above
};

DialogLink::DialogLink(Node& node, std::string speaker, std::function<void(const RobotWords&)> on_words)
    : impl_(std::make_unique<Impl>()) {
  impl_->speaker = std::move(speaker);
  impl_->on_words = std::move(on_words);
  impl_->input = node.writer<msg::DialogInput>(topics::kDialogInput, qos::kRequest);
  impl_->output = node.reader<msg::DialogOutput>(topics::kDialogOutput, qos::kRequest,
                                                 [impl = impl_.get()](const msg::DialogOutput& o) {
                                                   if (!impl->on_words) return;
                                                   impl->on_words({o.robot_id().to_string(), o.stamp_ms(), o.text(),
                                                                   o.dialog_state(), o.end_of_dialog()});
                                                 });
}

DialogLink::~DialogLink() = default;

bool DialogLink::waitForRobots(int robots, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  };
  return impl_->input->waitForReaders(robots, timeout) && impl_->output->waitForWriters(robots, left());
}

bool DialogLink::pressSpeak(const std::string& robot, TimeMs stamp) { return send(robot, "", true, stamp); }

bool DialogLink::say(const std::string& robot, const std::string& text, TimeMs stamp) {
  return send(robot, text, false, stamp);
}

bool DialogLink::send(const std::string& robot, const std::string& text, bool speak_button, TimeMs stamp) {
  msg::DialogInput in;
  in.robot_id(robot);
  in.speaker_id(impl_->speaker);
  in.stamp_ms(stamp);
  in.speak_button(speak_button);
  in.text(text);
  return impl_->input->write(in);
}

}  // namespace cobot::dds
