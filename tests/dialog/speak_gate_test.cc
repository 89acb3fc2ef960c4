// The robot takes a Speak press from one speaker at most every SpeakPolicy::per_speaker and
// from anybody at most every SpeakPolicy::overall; the rest are ignored and counted.
#include "robot/dialog/speak_gate.h"

#include <gtest/gtest.h>

namespace cobot::dialog {
namespace {

constexpr TimeMs kT0 = 1'800'000'000'000;

TEST(SpeakGate, OnePressPerSpeakerPerIntervalAndOnePerOverallInterval) {
  const SpeakPolicy p{.per_speaker = 3 * kSecondMs, .overall = kSecondMs};
  SpeakGate gate(p);
  EXPECT_TRUE(gate.admit("ann", kT0));
  EXPECT_FALSE(gate.admit("ann", kT0 + 100));            // a double press
  EXPECT_FALSE(gate.admit("bob", kT0 + p.overall - 1));  // anybody, too soon
  EXPECT_TRUE(gate.admit("bob", kT0 + p.overall));
  EXPECT_FALSE(gate.admit("ann", kT0 + p.per_speaker - 1));  // ann, too soon
  EXPECT_TRUE(gate.admit("ann", kT0 + p.per_speaker));
  EXPECT_EQ(gate.ignored(), 3u);
}

TEST(SpeakGate, AFloodUnderManySpeakerIdsGetsOnePressPerOverallInterval) {
  SpeakGate gate;  // the defaults
  int taken = 0;
  for (int i = 0; i < 10'000; ++i)  // 10,000 presses in 10 s, each under a new name
    taken += gate.admit("speaker-" + std::to_string(i), kT0 + i);
  EXPECT_EQ(taken, 10);  // one a second
  EXPECT_EQ(gate.ignored(), 9'990u);
}

TEST(SpeakGate, RefusesANegativePolicy) {
  EXPECT_THROW(SpeakGate({.per_speaker = -1}), std::invalid_argument);
  EXPECT_THROW(SpeakGate({.overall = -1}), std::invalid_argument);
}

}  // namespace
}  // namespace cobot::dialog
