// RobotInputs over real DDS (loopback, this test's domain): each hosted robot gets the
// schedules, odometry, scans, set-pose requests and dialog input of its own topics, a sample
// that names another robot than its topic's is refused, and a robot removed gets nothing more.
// The schedule is transient-local: one written before the readers exist still arrives.
#include "robot/dds/robot_inputs.h"
#include "common/dds/convert.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace cobot {
namespace {

using namespace std::chrono_literals;

// Which robot each sample named, per topic, as it arrived.
class Recorder final : public robot::RobotInputHandler {
 public:
  struct Seen {
    std::vector<std::string> schedules, odometry, scans, set_pose, dialog;
  };
  void onSchedule(const msg::RobotSchedule& w) override { note(seen_.schedules, w.robot_id()); }
  void onOdometry(const msg::Odometry& w) override { note(seen_.odometry, w.robot_id()); }
  void onScan(const msg::LaserScan& w) override { note(seen_.scans, w.robot_id()); }
  void onSetPose(const msg::SetPoseRequest& w) override { note(seen_.set_pose, w.robot_id()); }
  void onDialogInput(const msg::DialogInput& w) override { note(seen_.dialog, w.robot_id()); }
  Seen seen() const {
    std::lock_guard lock(mutex_);
    return seen_;
  }

 private:
  void note(std::vector<std::string>& list, std::string id) {
    std::lock_guard lock(mutex_);
    list.push_back(std::move(id));
  }
  mutable std::mutex mutex_;
  Seen seen_;
};

bool eventually(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return done();
}

// The samples of the simulator, the server, an operator and a microphone, on one robot's
// topics (whatever robot the samples themselves name).
class Fleet {
 public:
  Fleet(dds::Node& node, const std::string& topic_robot) {
    using namespace dds;
    auto topic = [&](const char* leaf) { return topics::robot(topic_robot, leaf); };
    schedules = node.writer<msg::RobotSchedule>(topic(topics::kSchedule), qos::kSchedule);
    odometry = node.writer<msg::Odometry>(topic(topics::kOdometry), qos::kStream);
    scans = node.writer<msg::LaserScan>(topic(topics::kLaserScan), qos::kStream);
    set_pose = node.writer<msg::SetPoseRequest>(topic(topics::kSetPoseRequest), qos::kRequest);
    dialog = node.writer<msg::DialogInput>(topic(topics::kDialogInput), qos::kRequest);
  }

  void schedule(const std::string& robot) {
    RobotSchedule s;
    s.robot = robot;
    s.revision = 1;
    ASSERT_TRUE(schedules->write(dds::toWire<msg::RobotSchedule>(s)));
  }
  bool waitForReaders() {
    return odometry->waitForReaders(1, 10s) && scans->waitForReaders(1, 10s) && set_pose->waitForReaders(1, 10s) &&
           dialog->waitForReaders(1, 10s);
  }
  // One sample of every sensor and request topic, naming `robot`.
  void sendAll(const std::string& robot) {
    msg::Odometry o;
    o.robot_id() = robot;
    ASSERT_TRUE(odometry->write(o));
    msg::LaserScan s;  // a well-formed one: readers refuse others (common/dds/validate.h)
    s.robot_id() = robot;
    s.angle_increment(0.0175f);
    s.range_min(0.05f);
    s.range_max(10.0f);
    s.ranges(std::vector<float>(181, 5.0f));
    ASSERT_TRUE(scans->write(s));
    msg::SetPoseRequest p;
    p.robot_id(robot);
    ASSERT_TRUE(set_pose->write(p));
    msg::DialogInput d;
    d.robot_id() = robot;
    d.text("hello");
    ASSERT_TRUE(dialog->write(d));
  }

  std::unique_ptr<dds::Writer<msg::RobotSchedule>> schedules;
  std::unique_ptr<dds::Writer<msg::Odometry>> odometry;
  std::unique_ptr<dds::Writer<msg::LaserScan>> scans;
  std::unique_ptr<dds::Writer<msg::SetPoseRequest>> set_pose;
  std::unique_ptr<dds::Writer<msg::DialogInput>> dialog;
};

using Ids = std::vector<std::string>;

bool allIn(const Recorder& r) {
  const auto s = r.seen();
  return !s.schedules.empty() && !s.odometry.empty() && !s.scans.empty() && !s.set_pose.empty() && !s.dialog.empty();
}

TEST(RobotInputs, EachRobotOfAProcessGetsWhatComesOnItsOwnTopicsOnly) {
  dds::Node fleet_node(dds::defaultDdsOptions(), "robot-inputs-test-fleet");
  dds::Node robot_node(dds::defaultDdsOptions(), "robot-inputs-test-robots");
  Fleet to_one(fleet_node, "cobot1"), to_two(fleet_node, "cobot2"), elsewhere(fleet_node, "elsewhere");
  to_one.schedule("cobot1");  // before the readers: transient-local, it still arrives
  to_two.schedule("cobot2");
  elsewhere.schedule("elsewhere");

  robot::RobotInputs inputs(robot_node);
  Recorder one, two;
  inputs.add("cobot1", one);
  inputs.add("cobot2", two);
  EXPECT_THROW(inputs.add("cobot2", one), std::invalid_argument);
  EXPECT_THROW(inputs.add("no/slashes", one), std::invalid_argument);
  inputs.listen();
  inputs.listen();  // again: no second set of readers (each sample would arrive twice)
  ASSERT_TRUE(to_one.waitForReaders() && to_two.waitForReaders());
  EXPECT_FALSE(elsewhere.odometry->waitForReaders(1, 200ms));  // nobody here reads a robot hosted elsewhere

  // On cobot1's topics, first a sample that claims to be cobot2's: refused, not handed to either.
  to_one.sendAll("cobot2");
  to_one.sendAll("cobot1");
  to_two.sendAll("cobot2");
  ASSERT_TRUE(eventually([&] { return allIn(one) && allIn(two); }));
  // Per topic one writer, so samples arrive in the order written: the forged ones came first.
  ASSERT_TRUE(eventually([&] { return inputs.misaddressed() == 4; })) << inputs.misaddressed();

  for (const auto& [recorder, id] : {std::pair{&one, "cobot1"}, std::pair{&two, "cobot2"}}) {
    const auto s = recorder->seen();
    EXPECT_EQ(s.schedules, Ids{id});
    EXPECT_EQ(s.odometry, Ids{id});
    EXPECT_EQ(s.scans, Ids{id});
    EXPECT_EQ(s.set_pose, Ids{id});
    EXPECT_EQ(s.dialog, Ids{id});
  }
}

TEST(RobotInputs, ARemovedRobotGetsNothingMore) {
  dds::Node fleet_node(dds::defaultDdsOptions(), "robot-inputs-test-fleet");
  dds::Node robot_node(dds::defaultDdsOptions(), "robot-inputs-test-robots");
  Fleet to_one(fleet_node, "cobot1"), to_two(fleet_node, "cobot2");
  robot::RobotInputs inputs(robot_node);
  Recorder one, two;
  inputs.add("cobot1", one);
  inputs.add("cobot2", two);
  inputs.listen();
  ASSERT_TRUE(to_one.waitForReaders() && to_two.waitForReaders());

  inputs.remove("cobot2");
  to_two.sendAll("cobot2");
  to_one.sendAll("cobot1");
  ASSERT_TRUE(eventually([&] { return !one.seen().dialog.empty() && !one.seen().scans.empty(); }));
  ASSERT_TRUE(eventually([&] { return !one.seen().odometry.empty() && !one.seen().set_pose.empty(); }));
  const auto s = two.seen();
  EXPECT_TRUE(s.odometry.empty());
  EXPECT_TRUE(s.scans.empty());
  EXPECT_TRUE(s.set_pose.empty());
  EXPECT_TRUE(s.dialog.empty());
}

}  // namespace
}  // namespace cobot
