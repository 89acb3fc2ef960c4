// How often the robot takes a press of its "Speak" button (or words that would start a dialog):
// from one speaker at most once every `per_speaker`, from anybody at most once every `overall`.
// Presses in between are ignored and counted, so that pressing again and again (or a flood of
// dialog input under many speaker ids) cannot keep restarting the dialog and hold the robot.
// Together with the dialog's session cap and rest (dialog_manager.h) this is the robot's whole
// policy against being frozen by dialog. Pure: time is passed in.
#pragma once

#include "common/time.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace cobot::dialog {

struct SpeakPolicy {
  TimeMs per_speaker = 3 * kSecondMs;  // a double press, or a press on each word, is one
  TimeMs overall = 1 * kSecondMs;      // many speaker ids do not flood it either
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

class SpeakGate {
 public:
  explicit SpeakGate(SpeakPolicy policy = {});
  // Whether a press by `speaker` at `now` is taken (and counted as the latest one).
  bool admit(std::string_view speaker, TimeMs now);
  std::uint64_t ignored() const { return ignored_; }

 private:
  SpeakPolicy policy_;
  std::map<std::string, TimeMs, std::less<>> last_by_speaker_;  // presses taken within per_speaker
  std::optional<TimeMs> last_;
  std::uint64_t ignored_ = 0;
};

}  // namespace cobot::dialog
