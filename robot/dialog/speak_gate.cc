#include "robot/dialog/speak_gate.h"

#include <stdexcept>

namespace cobot::dialog {

void SpeakPolicy::validate() const {
  if (per_speaker < 0) throw std::invalid_argument("SpeakPolicy.per_speaker: must not be negative");
  if (overall < 0) throw std::invalid_argument("SpeakPolicy.overall: must not be negative");
}

SpeakGate::SpeakGate(SpeakPolicy policy) : policy_(policy) { policy_.validate(); }

bool SpeakGate::admit(std::string_view speaker, TimeMs now) {
  // Speakers whose last press is old enough no longer need remembering: the map stays as small
  // as the presses taken within per_speaker (at most per_speaker / overall + 1).
  std::erase_if(last_by_speaker_, [&](const auto& entry) { return now - entry.second >= policy_.per_speaker; });
  const auto it = last_by_speaker_.find(speaker);
  if ((last_ && now - *last_ < policy_.overall) || it != last_by_speaker_.end()) {
    ++ignored_;
    return false;
  }
  last_ = now;
  last_by_speaker_.emplace(std::string(speaker), now);
  return true;
}

}  // namespace cobot::dialog
