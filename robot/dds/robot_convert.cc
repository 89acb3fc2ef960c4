#include "robot/dds/robot_convert.h"

namespace cobot::robot {

localization::ScanData toScanData(const msg::LaserScan& in) {
  return {in.stamp_ms(), in.angle_min(), in.angle_increment(), in.ranges(), in.range_min(), in.range_max()};
}

std::vector<dialog::Hypothesis> nbestOf(const msg::DialogInput& in) {
  std::vector<dialog::Hypothesis> nbest;
  for (const auto& alt : in.alternatives()) nbest.push_back({alt.text(), alt.confidence()});
  if (nbest.empty() && !in.text().empty()) nbest.push_back({in.text(), 1.0});
  return nbest;
}

}  // namespace cobot::robot
