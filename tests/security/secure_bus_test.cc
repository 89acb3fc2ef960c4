// The secure bus with real processes: a fleet's keys made by deploy/cobot-keys, a real
// cobot-server on the `secure` profile, and participants in this test process that hold one
// identity each (or none). What DDS Security with the fleet's permissions must guarantee:
// a participant without a certificate of the fleet's CA matches nothing and changes nothing;
// a robot's certificate cannot write another robot's status or any schedule; a client's cannot
// write schedules or events, nor read another identity's replies; and the fleet still works
// for those who hold the right identity. On top of the bus, the server's own checks: a robot's
// completion of a task that is not its own is refused and audited; people act as the account
// they signed in to: a wrong password, and a cancel of another's task, are refused.
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/map.h"
#include "tests/testing/accounts.h"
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
    accounts_ = new testing::TestAccounts(dir_->path() / "accounts",
                                          {{"Alice Able", "alice@example.org", false, "alice-password"},
                                           {"Bob Baker", "bob@example.org", false, "bob-password"}});
    std::vector<std::string> args{
        "--data-dir", (dir_->path() / "data").string(),      "--profile", "secure",          "--keys",  keys().string(),
        "--domain",   std::to_string(testing::testDomain()), "--robot",   "cobot1@elevator", "--robot", "cobot2@lobby"};
    for (const auto& a : accounts_->serverArgs()) args.push_back(a);
    server_ = new ChildProcess(testing::binDir() / "cobot-server", args, dir_->path() / "server.log");
  }
  static void TearDownTestSuite() {
    delete server_;
    delete accounts_;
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

  // A client of `node` signed in as `user`; empty when the server refused or never answered.
  static std::unique_ptr<dds::FleetClient> signedIn(dds::Node& node, const std::string& user) {
    auto client = std::make_unique<dds::FleetClient>(node, "secure-test");
    if (!client->waitForServer(20s) || !accounts_->signIn(*client, user)) return nullptr;
    return client;
  }
  // A delivery of a message for whoever is signed in on `client`, within the next hour.
  static std::optional<BookingReply> bookMessage(dds::FleetClient& client, const std::string& text) {
    const auto pong = client.query({.kind = QueryKind::Ping}, 10s);
    if (!pong) return std::nullopt;
    BookingRequest request;
    request.task.type = TaskType::DeliverMessage;
    request.task.destination = "7405";
    request.task.message = text;
    request.task.window_start = pong->server_time;
    request.task.window_end = pong->server_time + kHourMs;
    return client.book(request, 20s);
  }
  static std::optional<Task> taskOf(dds::FleetClient& client, TaskId id) {
    const auto reply = client.query({.kind = QueryKind::Tasks}, 10s);
    if (!reply) return std::nullopt;
    for (const auto& t : reply->tasks)
      if (t.id == id) return t;
    return std::nullopt;
  }
  // The robots, each with its own identity, report in (a robot never heard from gets no task);
  // they stay on the bus while the returned nodes live.
  struct Robots {
    std::vector<std::unique_ptr<dds::Node>> nodes;
    std::vector<std::unique_ptr<dds::Writer<msg::RobotStatus>>> statuses;
  };
  static Robots reportIn(TimeMs now) {
    const Map map = std::get<Map>(loadMap(defaultMapPath()));
    Robots robots;
    for (const auto& [id, place] : {std::pair<std::string, std::string>{"cobot1", "elevator"}, {"cobot2", "lobby"}}) {
      robots.nodes.push_back(std::make_unique<dds::Node>(as(id), id));
      robots.statuses.push_back(robots.nodes.back()->writer<msg::RobotStatus>(
          dds::topics::robot(id, dds::topics::kStatus), dds::qos::kStatus));
      EXPECT_TRUE(robots.statuses.back()->waitForReaders(1, 20s)) << serverLog();
      RobotStatus status;
      status.robot = id;
      status.stamp = now;
      status.pose = map.findPlace(place)->pose;
      status.pose_confidence = 1.0;
      status.mode = RobotMode::Idle;
      robots.statuses.back()->write(dds::toWire<msg::RobotStatus>(status));
    }
    return robots;
  }

  // The audit entries of `kind`, as an administrator reads them.
  static std::vector<AuditEntry> audited(dds::FleetClient& admin, const std::string& kind) {
    std::vector<AuditEntry> out;
    if (const auto reply = admin.audit({}, 10s))
      for (const auto& e : reply->entries)
        if (e.kind == kind) out.push_back(e);
    return out;
  }

  static TempDir* dir_;
  static ChildProcess* server_;
  static testing::TestAccounts* accounts_;
};
TempDir* SecureBus::dir_ = nullptr;
ChildProcess* SecureBus::server_ = nullptr;
testing::TestAccounts* SecureBus::accounts_ = nullptr;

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
    auto schedules = node->reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule),
                                                      dds::qos::kSchedule, [](const msg::RobotSchedule&) {});
    EXPECT_FALSE(requests->waitForReaders(1, 3s))
        << "the server's request reader matched a participant it cannot trust";
    EXPECT_FALSE(schedules->waitForWriters(1, 1s)) << "a robot's schedule reached an untrusted participant";
    EXPECT_FALSE(ping(*node, 2s));
  }
  // What an intruder writes never reaches the server: a forged completion is not even heard.
  auto events =
      intruder.writer<msg::TaskEvent>(dds::topics::robot("cobot1", dds::topics::kTaskEvent), dds::qos::kRequest);
  EXPECT_FALSE(events->waitForReaders(1, 1s));
  EXPECT_EQ(serverLog().find("refused"), std::string::npos) << serverLog();
}

TEST_F(SecureBus, ARobotsCertificateWritesOnlyItsOwnTopicsAndNoSchedule) {
  dds::Node cobot1(as("cobot1"), "cobot1");
  // Its own status and events: allowed, and the server reads them.
  auto own = cobot1.writer<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus);
  EXPECT_TRUE(own->waitForReaders(1, 20s)) << serverLog();
  EXPECT_NO_THROW(
      cobot1.writer<msg::TaskEvent>(dds::topics::robot("cobot1", dds::topics::kTaskEvent), dds::qos::kRequest));
  // Another robot's status or events, any schedule, anybody's replies: refused when made.
  EXPECT_THROW(cobot1.writer<msg::RobotStatus>(dds::topics::robot("cobot2", dds::topics::kStatus), dds::qos::kStatus),
               dds::DdsError);
  EXPECT_THROW(cobot1.writer<msg::TaskEvent>(dds::topics::robot("cobot2", dds::topics::kTaskEvent), dds::qos::kRequest),
               dds::DdsError);
  EXPECT_THROW(
      cobot1.writer<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule),
      dds::DdsError);
  EXPECT_THROW(cobot1.writer<msg::BookingReply>(dds::topics::reply(dds::topics::kBooking, "alice"), dds::qos::kReply),
               dds::DdsError);
  // It reads its own schedule, not another robot's.
  EXPECT_NO_THROW(cobot1.reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule),
                                                    dds::qos::kSchedule, [](const msg::RobotSchedule&) {}));
  EXPECT_THROW(cobot1.reader<msg::RobotSchedule>(dds::topics::robot("cobot2", dds::topics::kSchedule),
                                                 dds::qos::kSchedule, [](const msg::RobotSchedule&) {}),
               dds::DdsError);
}

TEST_F(SecureBus, AClientsCertificateCannotWriteSchedulesOrEventsNorReadOthersReplies) {
  dds::Node alice(as("alice"), "alice");
  EXPECT_THROW(
      alice.writer<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule), dds::qos::kSchedule),
      dds::DdsError);
  EXPECT_THROW(alice.writer<msg::TaskEvent>(dds::topics::robot("cobot1", dds::topics::kTaskEvent), dds::qos::kRequest),
               dds::DdsError);
  EXPECT_THROW(alice.writer<msg::RobotStatus>(dds::topics::robot("cobot1", dds::topics::kStatus), dds::qos::kStatus),
               dds::DdsError);
  EXPECT_THROW(alice.reader<msg::BookingReply>(dds::topics::reply(dds::topics::kBooking, "bob"), dds::qos::kReply,
                                               [](const msg::BookingReply&) {}),
               dds::DdsError);
  // Nor read schedules (owners, e-mail addresses): an operator may.
  EXPECT_THROW(alice.reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule),
                                                dds::qos::kSchedule, [](const msg::RobotSchedule&) {}),
               dds::DdsError);
  dds::Node opal(as("opal"), "opal");
  EXPECT_NO_THROW(opal.reader<msg::RobotSchedule>(dds::topics::robot("cobot1", dds::topics::kSchedule),
                                                  dds::qos::kSchedule, [](const msg::RobotSchedule&) {}));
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

TEST_F(SecureBus, ARobotsCompletionOfAnotherRobotsTaskIsRefusedAndAudited) {
  dds::Node alice_node(as("alice"), "alice");
  auto alice = signedIn(alice_node, "Alice Able");
  ASSERT_TRUE(alice) << serverLog();
  const auto robots = reportIn(alice->query({.kind = QueryKind::Ping}, 10s)->server_time);
  const auto booked = bookMessage(*alice, "the forged completion's task");
  ASSERT_TRUE(booked && booked->status == ReplyStatus::Success)
      << (booked ? booked->reason : "no reply") << serverLog();
  const std::string other = booked->robot == "cobot1" ? "cobot2" : "cobot1";

  // The other robot's certificate may write its own event topic; the server checks the task.
  dds::Node& forger = *robots.nodes[other == "cobot1" ? 0 : 1];
  auto events = forger.writer<msg::TaskEvent>(dds::topics::robot(other, dds::topics::kTaskEvent), dds::qos::kEvents);
  ASSERT_TRUE(events->waitForReaders(1, 20s)) << serverLog();
  msg::TaskEvent completed;
  completed.robot_id(other);
  completed.task_id(booked->task_id);
  completed.kind(msg::EVENT_COMPLETED);
  completed.stamp_ms(booked->planned_start);
  ASSERT_TRUE(events->write(completed));

  dds::Node opal(as("opal"), "opal");
  auto admin = signedIn(opal, testing::kTestAdmin.name);
  ASSERT_TRUE(admin) << serverLog();
  std::vector<AuditEntry> forgeries;
  for (int i = 0; i < 100 && forgeries.empty(); ++i) {
    forgeries = audited(*admin, "forgery");
    if (forgeries.empty()) std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(forgeries.size(), 1u) << serverLog();
  EXPECT_EQ(forgeries[0].identity, other);
  EXPECT_NE(forgeries[0].detail.find("task " + std::to_string(booked->task_id)), std::string::npos)
      << forgeries[0].detail;
  const auto task = taskOf(*alice, booked->task_id);
  ASSERT_TRUE(task);
  EXPECT_FALSE(isTerminal(task->status)) << toString(task->status);
  EXPECT_NE(serverLog().find("refused a forged task event from " + other), std::string::npos) << serverLog();
}

TEST_F(SecureBus, PeopleActAsTheirAccountOnlyTheOwnerOrAnAdministratorCancels) {
  dds::Node alice_node(as("alice"), "alice");
  dds::Node bob_node(as("bob"), "bob");
  dds::Node opal(as("opal"), "opal");
  // A wrong password gets no token.
  {
    dds::FleetClient guess(bob_node, "secure-test");
    ASSERT_TRUE(guess.waitForServer(20s));
    const auto refused = guess.login("Alice Able", "not-alices-password", 10s);
    ASSERT_TRUE(refused) << serverLog();
    EXPECT_NE(refused->status, ReplyStatus::Success);
    EXPECT_TRUE(refused->token.empty());
  }
  auto alice = signedIn(alice_node, "Alice Able");
  auto bob = signedIn(bob_node, "Bob Baker");
  auto admin = signedIn(opal, testing::kTestAdmin.name);
  ASSERT_TRUE(alice && bob && admin) << serverLog();
  const auto robots = reportIn(alice->query({.kind = QueryKind::Ping}, 10s)->server_time);
  const auto first = bookMessage(*alice, "first");
  const auto second = bookMessage(*alice, "second");
  ASSERT_TRUE(first && first->status == ReplyStatus::Success) << serverLog();
  ASSERT_TRUE(second && second->status == ReplyStatus::Success) << serverLog();
  EXPECT_EQ(taskOf(*alice, first->task_id)->owner_name, "Alice Able");

  // Bob cannot, whatever name he types; the refusal is audited with his account and identity.
  const auto by_bob = bob->cancel({.task_id = first->task_id, .requester = "Alice Able"}, 10s);
  ASSERT_TRUE(by_bob);
  EXPECT_EQ(by_bob->status, ReplyStatus::Unauthorized) << by_bob->reason;
  EXPECT_FALSE(isTerminal(taskOf(*alice, first->task_id)->status));
  bool audited_bob = false;
  for (const auto& e : audited(*admin, "cancel-refused"))
    audited_bob = audited_bob || (e.who == "Bob Baker" && e.identity == "bob");
  EXPECT_TRUE(audited_bob) << serverLog();

  const auto by_owner = alice->cancel({.task_id = first->task_id}, 10s);
  ASSERT_TRUE(by_owner);
  EXPECT_EQ(by_owner->status, ReplyStatus::Success) << by_owner->reason;
  const auto by_admin = admin->cancel({.task_id = second->task_id}, 10s);
  ASSERT_TRUE(by_admin);
  EXPECT_EQ(by_admin->status, ReplyStatus::Success) << by_admin->reason;
  EXPECT_EQ(taskOf(*alice, first->task_id)->status, TaskStatus::Cancelled);
  EXPECT_EQ(taskOf(*alice, second->task_id)->status, TaskStatus::Cancelled);
}

}  // namespace
}  // namespace cobot
