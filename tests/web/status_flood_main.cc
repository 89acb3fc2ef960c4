// web-status-flood: a load for the website's live map without 50 robot processes. Publishes a
// RobotStatus for each of N robots (r01..rN) on its own topic at a given rate, each driving a
// small circle around a place of the map, on the test's DDS domain, until killed.
#include "common/dds/convert.h"
#include "common/dds/node.h"
#include "common/dds/options.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/map.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"web-status-flood: RobotStatus of N simulated robots for the website's map benchmark"};
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds, "flood");
  int robots = 50;
  double hz = 10.0;
  app.add_option("--robots", robots)->capture_default_str();
  app.add_option("--hz", hz)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const auto loaded = cobot::loadMap(cobot::defaultMapPath());
  const auto& map = std::get<cobot::Map>(loaded);
  cobot::dds::Node node(dds, "web-status-flood");
  std::vector<std::unique_ptr<cobot::dds::Writer<cobot::msg::RobotStatus>>> writers;
  std::vector<std::string> ids;
  for (int i = 1; i <= robots; ++i) {
    char id[16];
    std::snprintf(id, sizeof id, "r%02d", i);
    ids.push_back(id);
    writers.push_back(node.writer<cobot::msg::RobotStatus>(cobot::dds::topics::robot(id, cobot::dds::topics::kStatus),
                                                           cobot::dds::qos::kStatus));
  }
  std::printf("web-status-flood: %d robots at %.1f Hz\n", robots, hz);
  std::fflush(stdout);
  const auto period = std::chrono::microseconds(static_cast<long>(1e6 / hz));
  auto next = std::chrono::steady_clock::now();
  for (long tick = 0;; ++tick) {
    const auto now =
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    for (int i = 0; i < robots; ++i) {
      const auto& place = map.places()[static_cast<std::size_t>(i) % map.places().size()];
      const double a = 0.05 * static_cast<double>(tick) + i;
      cobot::RobotStatus s;
      s.robot = ids[static_cast<std::size_t>(i)];
      s.stamp = now;
      s.pose = {place.pose.x + 0.8 * std::cos(a), place.pose.y + 0.8 * std::sin(a), a + M_PI / 2};
      s.pose_confidence = 1.0;
      s.mode = cobot::RobotMode::Executing;
      s.current_action = "navigate";
      writers[static_cast<std::size_t>(i)]->write(cobot::dds::toWire<cobot::msg::RobotStatus>(s));
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
}
