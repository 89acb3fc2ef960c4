#include "sim/dds/convert.h"

#include "common/dds/convert.h"
#include "common/dds/node.h"

namespace cobot::sim {
namespace {

Activity activityFromName(const std::string& name) {
  for (auto a : {Activity::Standing, Activity::Walking, Activity::Approaching, Activity::InFront, Activity::Leaving})
    if (toString(a) == name) return a;
  return Activity::Standing;
}

}  // namespace

void convert(const Odometry& in, msg::Odometry& out) {
  dds::setId(out.robot_id(), in.robot_id);
  out.stamp_ms(in.stamp);
  dds::convert(in.pose, out.pose());
  out.vx(in.twist.vx);
  out.vy(in.twist.vy);
  out.omega(in.twist.omega);
}

void convert(const msg::Odometry& in, Odometry& out) {
  out.robot_id = in.robot_id();
  out.stamp = in.stamp_ms();
  dds::convert(in.pose(), out.pose);
  out.twist = {in.vx(), in.vy(), in.omega()};
}

void convert(const LaserScan& in, msg::LaserScan& out) {
  dds::setId(out.robot_id(), in.robot_id);
  out.stamp_ms(in.stamp);
  out.angle_min(in.angle_min);
  out.angle_increment(in.angle_increment);
  out.range_min(in.range_min);
  out.range_max(in.range_max);
  out.ranges(in.ranges);
}

void convert(const msg::LaserScan& in, LaserScan& out) {
  out.robot_id = in.robot_id();
  out.stamp = in.stamp_ms();
  out.angle_min = in.angle_min();
  out.angle_increment = in.angle_increment();
  out.range_min = in.range_min();
  out.range_max = in.range_max();
  out.ranges = in.ranges();
}

void convert(const VelocityCommand& in, msg::VelocityCommand& out) {
  dds::setId(out.robot_id(), in.robot_id);
  out.stamp_ms(in.stamp);
  out.vx(in.twist.vx);
  out.vy(in.twist.vy);
  out.omega(in.twist.omega);
}

void convert(const msg::VelocityCommand& in, VelocityCommand& out) {
  out.robot_id = in.robot_id();
  out.stamp = in.stamp_ms();
  out.twist = {in.vx(), in.vy(), in.omega()};
}

void convert(const GroundTruth& in, msg::GroundTruthPose& out) {
  dds::setId(out.robot_id(), in.robot_id);
  out.stamp_ms(in.stamp);
  dds::convert(in.pose, out.pose());
}

void convert(const msg::GroundTruthPose& in, GroundTruth& out) {
  out.robot_id = in.robot_id().to_string();
  out.stamp = in.stamp_ms();
  dds::convert(in.pose(), out.pose);
}

void convert(const PersonState& in, msg::PasserbyState& out) {
  dds::setId(out.person_id(), in.id);
  out.stamp_ms(in.stamp);
  dds::convert(in.pose, out.pose());
  out.radius(in.radius);
  out.activity(std::string(toString(in.activity)));
}

void convert(const msg::PasserbyState& in, PersonState& out) {
  out.id = in.person_id().to_string();
  out.stamp = in.stamp_ms();
  dds::convert(in.pose(), out.pose);
  out.radius = in.radius();
  out.activity = activityFromName(in.activity());
}

}  // namespace cobot::sim
