// cobot-dds-fuzz: joins a DDS domain and writes seeded random and mutated samples
// (tests/fuzz/wire_samples.h) on every topic a real cobot-server and a real cobot-robot read: the
// request topics of every kind (cobot/<kind>/request and cobot/<kind>/request/<robot>), each
// robot's status, event, schedule, dialog_in, scan, odometry and set_pose_request, and the fleet
// clock, each with the QoS profile its readers use. Flags -> DDS node -> writers -> N samples at a
// chosen rate -> a summary per topic. It never checks the processes it fuzzes: bus_fuzz_test does.
// Exit code 0 when every topic matched a reader (with --wait-readers) and samples went out, 1 on
// an error, 2 on bad flags.
#include "common/dds/node.h"
#include "common/dds/options.h"
#include "common/dds/topics.h"
#include "tests/fuzz/bus_topics.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace cobot::fuzz {
namespace {

using Steady = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

struct Flags {
  std::uint64_t samples = 20'000;
  double rate = 0;  // samples per second over all topics; 0: as fast as the writers take them
  std::uint64_t seed = 1;
  std::vector<std::string> robots{"cobot1"};
  bool clock = true;
  double wait_readers_s = 20;
  std::int64_t now_ms = SampleOptions{}.now;
  std::size_t max_text = SampleOptions{}.max_text;
  std::size_t max_sequence = SampleOptions{}.max_sequence;
  std::string only;  // only the topics whose name contains this
};

int run(const Flags& flags, const dds::DdsOptions& dds_options) {
  dds::Node node(dds_options, "cobot-dds-fuzz");
  auto topics = busTopics(flags.robots, flags.clock);
  if (!flags.only.empty())
    std::erase_if(topics, [&](const BusTopic& t) { return t.name.find(flags.only) == std::string::npos; });
  if (topics.empty()) throw std::runtime_error("no topic contains '" + flags.only + "'");
  std::vector<std::unique_ptr<BusWriter>> targets;
  for (const auto& t : topics) targets.push_back(t.open(node));

  // A sample written before a volatile reader matched is lost: wait for every topic's reader.
  int unmatched = 0;
  if (flags.wait_readers_s > 0) {
    const auto deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                              std::chrono::duration<double>(flags.wait_readers_s));
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Steady::now());
      if (!targets[k]->waitForReaders(std::max(left, std::chrono::milliseconds(0)))) {
        std::cerr << "cobot-dds-fuzz: no reader on " << topics[k].name << "\n";
        ++unmatched;
      }
    }
  }

  SampleOptions options;
  options.now = flags.now_ms;
  options.robots = flags.robots;
  options.robots.push_back("intruder");  // samples naming a robot other than the topic's
  options.max_text = flags.max_text;
  options.max_sequence = flags.max_sequence;
  SampleSource source(flags.seed, options);
  const auto started = Steady::now();
  std::uint64_t sent = 0;
  for (; sent < flags.samples && !g_stop; ++sent) {
    const auto elapsed = Steady::now() - started;
    source.setNow(flags.now_ms + std::chrono::duration_cast<std::chrono::milliseconds>(elapsed).count());
    if (flags.rate > 0) {
      const auto due =
          started + std::chrono::duration_cast<Steady::duration>(std::chrono::duration<double>(sent / flags.rate));
      std::this_thread::sleep_until(due);
    }
    targets[source.pick(targets.size())]->write(source);
  }
  const double seconds = std::chrono::duration<double>(Steady::now() - started).count();

  std::uint64_t written = 0, failed = 0;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const auto& t = targets[k];
    std::printf("%-40s %7llu written %5llu not written %5llu unsendable\n", topics[k].name.c_str(),
                static_cast<unsigned long long>(t->written), static_cast<unsigned long long>(t->not_written),
                static_cast<unsigned long long>(t->unsendable));
    written += t->written;
    failed += t->not_written + t->unsendable;
  }
  std::printf("cobot-dds-fuzz: %llu samples on %zu topics in %.1f s (%.0f/s): %llu written, %llu not\n",
              static_cast<unsigned long long>(sent), targets.size(), seconds, seconds > 0 ? sent / seconds : 0.0,
              static_cast<unsigned long long>(written), static_cast<unsigned long long>(failed));
  std::fflush(stdout);
  return unmatched == 0 && written > 0 ? 0 : 1;
}

}  // namespace
}  // namespace cobot::fuzz

int main(int argc, char** argv) {
  CLI::App app{"cobot-dds-fuzz: seeded random and mutated samples on every topic cobot-server and cobot-robot read."};
  cobot::fuzz::Flags flags;
  cobot::dds::DdsOptions dds;
  cobot::dds::addDdsOptions(app, dds, "fuzz");
  app.add_option("-n,--samples", flags.samples, "how many samples in all")->capture_default_str();
  app.add_option("--rate", flags.rate, "samples per second over all topics (0: as fast as the writers take them)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", flags.seed, "the same seed writes the same samples")->capture_default_str();
  app.add_option("--robot", flags.robots, "a robot whose topics get samples (repeatable)")->capture_default_str();
  app.add_flag("!--no-clock", flags.clock, "leave the fleet clock alone");
  app.add_option("--wait-readers", flags.wait_readers_s, "seconds to wait for a reader on every topic first (0: none)")
      ->capture_default_str();
  app.add_option("--now-ms", flags.now_ms, "fleet time the well-formed samples start at")->capture_default_str();
  app.add_option("--max-text", flags.max_text, "longest string drawn")->capture_default_str();
  app.add_option("--max-sequence", flags.max_sequence, "longest sequence drawn")->capture_default_str();
  app.add_option("--only", flags.only, "only the topics whose name contains this text");
  CLI11_PARSE(app, argc, argv);
  for (const auto& robot : flags.robots) {
    if (!cobot::dds::topics::validTopicPart(robot)) {
      std::cerr << "cobot-dds-fuzz: robot id '" << robot << "' cannot name a topic\n";
      return 2;
    }
  }
  std::signal(SIGINT, cobot::fuzz::onSignal);
  std::signal(SIGTERM, cobot::fuzz::onSignal);
  try {
    return cobot::fuzz::run(flags, dds);
  } catch (const std::exception& e) {
    std::cerr << "cobot-dds-fuzz: " << e.what() << "\n";
    return 1;
  }
}
