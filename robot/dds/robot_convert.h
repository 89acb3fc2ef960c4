// Conversions of the robot's sensor and dialog samples (idl/) into its cores' types, shared by
// RobotNode and the tests that feed the cores as it does (tests/fuzz).
#pragma once

#include "common/dds/types.h"
#include "robot/dialog/parser.h"
#include "robot/localization/scan.h"

#include <vector>

namespace cobot::robot {

localization::ScanData toScanData(const msg::LaserScan& in);

// The recognizer's n-best list when it gave one, else the text alone (confidence 1); empty when
// nothing was said.
std::vector<dialog::Hypothesis> nbestOf(const msg::DialogInput& in);

}  // namespace cobot::robot
