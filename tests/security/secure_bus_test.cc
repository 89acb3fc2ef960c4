// The secure bus with real processes: a fleet's keys made by deploy/cobot-keys, a real
// cobot-server on the `secure` profile, and participants in this test process that hold one
// identity each (or none). What DDS Security with the fleet's permissions must guarantee:
// a participant without a certificate of the fleet's CA matches nothing and changes nothing;
// a robot's certificate cannot write another robot's status or any schedule; a client's cannot
// write schedules or events, nor read another identity's replies; and the fleet still works
// for those who hold the right identity.
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "tests/testing/process.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace cobot {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using testing::ChildProcess;
using testing::TempDir;

// deploy/cobot-keys into `dir`; false when it failed.
bool makeKeys(const fs::path& dir, const std::string& identities) {
  const std::string command = (fs::path(COBOT_SOURCE_DIR) / "deploy/cobot-keys").string() + " " + dir.string() + " " +
                              identities + " >" + (dir.string() + ".log") + " 2>&1";
  return std::system(command.c_str()) == 0;
}

class SecureBus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("secure-bus");
    ASSERT_TRUE(makeKeys(keys(), "--server server --robot cobot1,cobot2 --client alice,bob --operator opal"));
    // Another fleet's CA: well-formed DDS Security credentials that this fleet never trusted.
    ASSERT_TRUE(makeKeys(dir_->path() / "other-keys", "--operator mallory"));
    server_ = new ChildProcess(testing::binDir() / "cobot-server",
                               {"--data-dir", (dir_->path() / "data").string(), "--profile", "secure", "--keys",
                                keys().string(), "--domain", std::to_string(testing::testDomain()), "--robot",
                                "cobot1@elevator", "--robot", "cobot2@lobby", "--users",
                                (fs::path(COBOT_SOURCE_DIR) / "deploy/users.yaml").string()},
                               dir_->path() / "server.log");
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }

  static fs::path keys() { return dir_->path() / "keys"; }
  static dds::DdsOptions as(const std::string& identity, const fs::path& keys_dir = keys()) {
    dds::DdsOptions o = dds::defaultDdsOptions();
    o.profile = "secure";
    o.keys_dir = keys_dir.string();
    o.identity = identity;
    return o;
  }
  static std::string serverLog() { return server_->output(); }

  // A ping through `node`'s identity, retried while discovery and authentication settle.
  static std::optional<QueryReply> ping(dds::Node& node, std::chrono::milliseconds within = 20s) {
    dds::FleetClient client(node, "secure-test");
    if (!client.waitForServer(within)) return std::nullopt;
    return client.query({.kind = QueryKind::Ping}, 10s);
  }

  static TempDir* dir_;
  static ChildProcess* server_;
};
TempDir* SecureBus::dir_ = nullptr;
ChildProcess* SecureBus::server_ = nullptr;

TEST_F(SecureBus, AClientWithItsOwnIdentityIsServed) {
  dds::Node alice(as("alice"), "alice");
  const auto pong = ping(alice);
  ASSERT_TRUE(pong) << serverLog();
  EXPECT_EQ(pong->status, ReplyStatus::Success);
  EXPECT_EQ(pong->robots, (std::vector<std::string>{"cobot1", "cobot2"}));
}

TEST_F(SecureBus, AParticipantWithoutTheFleetsCertificateMatchesNothing) {
  // First make sure the server is up, so that "no match" below means refused, not absent.
  dds::Node alice(as("alice"), "alice");
  ASSERT_TRUE(ping(alice)) << serverLog();

  dds::DdsOptions plain = dds::defaultDdsOptions();
  plain.profile = "loopback";
  dds::Node intruder(plain, "intruder");
  dds::Node stranger(as("mallory", dir_->path() / "other-keys"), "mallory");
  for (dds::Node* node : {&intruder, &stranger}) {
    auto requests = node->writer<msg::QueryRequest>(dds::topics::request(dds::topics::kQuery), dds::qos::kRequest);
    auto schedules = node->reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule,
                                                      [](const msg::RobotSchedule&) {});
    EXPECT_FALSE(requests->waitForReaders(1, 3s)) << "the server's request reader matched a participant it cannot trust";
    EXPECT_FALSE(schedules->waitForWriters(1, 1s)) << "a robot's schedule reached an untrusted participant";
    EXPECT_FALSE(ping(*node, 2s));
  }
  // What an intruder writes never reaches the server: a forged completion is not even heard.
  auto events = intruder.writer<msg::TaskEvent>(dds::topics::robot("cobot1", dds::topics::kTaskEvent), dds::qos::kRequest);
  EXPECT_FALSE(events->waitForReaders(1, 1s));
  EXPECT_EQ(serverLog().find("refused"), std::string::npos) << serverLog();
}

TEST_F(SecureBus, ARobotsCertificateWritesOnlyItsOwnTopicsAndNoSchedule) {
  dds::Node cobot1(as("cobot1"), "cobot1");
  // Its own status and events: allowed, and the server reads them.
  auto own = cobot1.writer<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus);
  EXPECT_TRUE(own->waitForReaders(1, 20s)) << serverLog();
  EXPECT_NO_THROW(cobot1.writer<msg::TaskEvent>(dds::topics::robot("cobot1", dds::topics::kTaskEvent), dds::qos::kRequest));
  // Another robot's status or events, any schedule, anybody's replies: refused when made.
  EXPECT_THROW(cobot1.writer<msg::RobotStatus>(dds::topics::robot("cobot2", dds::topics::kStatus), dds::qos::kStatus),
               dds::DdsError);
  EXPECT_THROW(cobot1.writer<msg::TaskEvent>(dds::topics::robot("cobot2", dds::topics::kTaskEvent), dds::qos::kRequest),
               dds::DdsError);
  EXPECT_THROW(cobot1.writer<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule),
               dds::DdsError);
  EXPECT_THROW(cobot1.writer<msg::BookingReply>(dds::topics::reply(dds::topics::kBooking, "alice"), dds::qos::kReply),
               dds::DdsError);
  // It reads its own schedule, not another robot's.
  EXPECT_NO_THROW(cobot1.reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule,
                                                    [](const msg::RobotSchedule&) {}));
  EXPECT_THROW(cobot1.reader<msg::RobotSchedule>(dds::topics::robot("cobot2", dds::topics::kSchedule), dds::qos::kSchedule,
                                                 [](const msg::RobotSchedule&) {}),
               dds::DdsError);
}

TEST_F(SecureBus, AClientsCertificateCannotWriteSchedulesOrEventsNorReadOthersReplies) {
  dds::Node alice(as("alice"), "alice");
  EXPECT_THROW(alice.writer<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule),
               dds::DdsError);
  EXPECT_THROW(alice.writer<msg::TaskEvent>(dds::topics::robot("cobot1", dds::topics::kTaskEvent), dds::qos::kRequest),
               dds::DdsError);
  EXPECT_THROW(alice.writer<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus),
               dds::DdsError);
  EXPECT_THROW(alice.reader<msg::BookingReply>(dds::topics::reply(dds::topics::kBooking, "bob"), dds::qos::kReply,
                                               [](const msg::BookingReply&) {}),
               dds::DdsError);
  // Nor read schedules (owners, e-mail addresses): an operator may.
  EXPECT_THROW(alice.reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule,
                                                [](const msg::RobotSchedule&) {}),
               dds::DdsError);
  dds::Node opal(as("opal"), "opal");
  EXPECT_NO_THROW(opal.reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule,
                                                  [](const msg::RobotSchedule&) {}));
}

TEST_F(SecureBus, RepliesGoOnlyToTheIdentityThatAsked) {
  dds::Node alice(as("alice"), "alice");
  dds::Node bob(as("bob"), "bob");
  std::atomic<int> bob_heard{0};
  // Bob listens on his own reply topic; Alice's pings must not come there, whatever her
  // request says its reply_to is (the server answers on the topic her request names, and only
  // she may read hers).
  auto bobs = bob.reader<msg::QueryReply>(dds::topics::reply(dds::topics::kQuery, "bob"), dds::qos::kReply,
                                          [&](const msg::QueryReply&) { ++bob_heard; });
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(ping(alice)) << serverLog();
  EXPECT_EQ(bob_heard.load(), 0);
}

}  // namespace
}  // namespace cobot
