#include "server/notify/dispatcher.h"
#include "server/notify/mailer.h"
#include "server/notify/message.h"
#include "server/notify/notices.h"
#include "server/notify/transport.h"
#include "tests/testing/ports.h"
#include "tests/testing/shell.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <sstream>
#include <thread>

namespace cobot::notify {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using store::Backoff;
using store::NewNotice;
using store::Notice;
using store::TaskStore;

constexpr TimeMs kT0 = 1'800'000'000'000;  // 2027-01-15T08:00:00Z, a Friday

const fs::path kParser = fs::path(COBOT_SOURCE_DIR) / "tests/notify/parse_eml.py";

// The first python3 that can import `module`, or "".
std::string findPython(const std::string& module) {
  for (const std::string candidate : {"/usr/bin/python3", "python3"}) {
    if (testing::runCommand(candidate + " -c 'import " + module + "' >/dev/null 2>&1").code == 0) return candidate;
  }
  return {};
}

// A message file as Python's email package reads it.
json parseEml(const fs::path& file) {
  const std::string python = findPython("email");
  if (python.empty()) return nullptr;
  const auto parsed = testing::runCommand(python + " '" + kParser.string() + "' '" + file.string() + "'", false);
  if (parsed.code != 0) return nullptr;
  return json::parse(parsed.out);
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> crlfLines(const std::string& message) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  for (std::size_t end; (end = message.find("\r\n", begin)) != std::string::npos; begin = end + 2)
    lines.push_back(message.substr(begin, end - begin));
  EXPECT_EQ(begin, message.size()) << "message does not end in CRLF";
  return lines;
}

Task sampleTask() {
  Task t;
  t.id = 12;
  t.type = TaskType::DeliverObject;
  t.start_location = "7401";
  t.destination = "7405";
  t.object = "coffee";
  t.window_start = kT0;
  t.window_end = kT0 + 15 * kMinuteMs;
  t.owner_name = "Zoë Müller";
  t.owner_email = "zoe@example.org";
  t.robot = "cobot2";
  return t;
}

Notice sampleNotice() {
  Notice n;
  n.id = 12;
  n.to_name = "Zoë Müller";
  n.to_address = "zoe@example.org";
  n.subject = "CoBot task #12 was cancelled";
  n.body = "Hello Zoë,\n\nyour task was cancelled.\n";
  n.created = kT0;
  return n;
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("cobot_notify_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// --- composition -------------------------------------------------------------------------

TEST(Message, HasEveryHeaderAndCrlfLines) {
  const std::string message = composeMessage(sampleNotice(), {"CoBot Fleet", "cobot@cs.example.org"});
  const auto lines = crlfLines(message);
  for (std::size_t i = 0; i + 1 < message.size(); ++i)
    if (message[i + 1] == '\n') {
      ASSERT_EQ(message[i], '\r') << "bare LF at " << i;
    }

  const auto header = [&](const std::string& name) -> std::string {
    for (const auto& line : lines) {
      if (line.empty()) break;
      if (line.rfind(name + ": ", 0) == 0) return line.substr(name.size() + 2);
    }
    return "<absent>";
  };
  EXPECT_EQ(header("From"), "CoBot Fleet <cobot@cs.example.org>");
  EXPECT_EQ(header("Subject"), "CoBot task #12 was cancelled");
  EXPECT_EQ(header("Date"), "Fri, 15 Jan 2027 08:00:00 +0000");
  EXPECT_EQ(header("Message-ID"), "<cobot-notice-12-1800000000000@cs.example.org>");
  EXPECT_EQ(header("MIME-Version"), "1.0");
  EXPECT_EQ(header("Content-Type"), "text/plain; charset=UTF-8");
  EXPECT_EQ(header("Content-Transfer-Encoding"), "quoted-printable");
  EXPECT_NE(header("To").find("<zoe@example.org>"), std::string::npos);
  EXPECT_EQ(header("To").find("Zoë"), std::string::npos) << "raw UTF-8 in a header";
  for (const auto& line : lines) EXPECT_LE(line.size(), 78u) << line;
  EXPECT_EQ(composeMessage(sampleNotice(), {}), composeMessage(sampleNotice(), {}));
}

TEST(Message, DateHeaderFollowsRfc5322) {
  EXPECT_EQ(formatRfc5322Date(0), "Thu, 01 Jan 1970 00:00:00 +0000");
  EXPECT_EQ(formatRfc5322Date(kT0 + 999), "Fri, 15 Jan 2027 08:00:00 +0000");
  EXPECT_EQ(formatRfc5322Date(kT0 + 45 * 86400 * 1000LL + 3723000), "Mon, 01 Mar 2027 09:02:03 +0000");
}

TEST(Message, AsciiNamesWithSpecialsAreQuoted) {
  Notice n = sampleNotice();
  n.to_name = "Smith, J. \"Jo\"";
  const std::string message = composeMessage(n, {});
  EXPECT_NE(message.find("To: \"Smith, J. \\\"Jo\\\"\" <zoe@example.org>\r\n"), std::string::npos) << message;
  n.to_name = "";
  EXPECT_NE(composeMessage(n, {}).find("To: <zoe@example.org>\r\n"), std::string::npos);
}

TEST(Message, HeadersCannotBeInjected) {
  Notice n = sampleNotice();
  n.subject = "cancelled\r\nBcc: everyone@example.org";
  n.to_name = "Eve\nCc: x@example.org";
  for (const auto& line : crlfLines(composeMessage(n, {}))) {
    EXPECT_NE(line.rfind("Bcc:", 0), 0u) << line;
    EXPECT_NE(line.rfind("Cc:", 0), 0u) << line;
  }
}

TEST(Message, DeliverableAddresses) {
  EXPECT_TRUE(isDeliverableAddress("zoe@example.org"));
  EXPECT_FALSE(isDeliverableAddress("zoe"));
  EXPECT_FALSE(isDeliverableAddress("@example.org"));
  EXPECT_FALSE(isDeliverableAddress("zoe@"));
  EXPECT_FALSE(isDeliverableAddress("a@b@c"));
  EXPECT_FALSE(isDeliverableAddress("zoe@example.org>\r\nRCPT TO:<x@y.org"));
  EXPECT_FALSE(isDeliverableAddress("zoe @example.org"));
}

TEST(Message, ADecoderReadsBackNamesSubjectAndBody) {
  TempDir dir;
  Notice n = sampleNotice();
  n.to_name = "Zoë Müller-Łukasiewicz 山田太郎 Ünïcödé Ñame Straße";  // more than one encoded-word
  n.subject = "Ihre Aufgabe #12 für Zoë wurde storniert — 取り消されました, and a long tail of words";
  n.body =
      "Grüße, Zoë!\n"
      "a = b and 100% of =3D\n"
      "trailing spaces   \n"
      "tab\tinside\n" +
      std::string(200, 'x') + "\n" + std::string(60, 'y') + "ü" + std::string(60, 'z') +
      "\n"
      ".\n";
  const std::string message = composeMessage(n, {"Fleet Ops", "ops@example.org"});
  for (const auto& line : crlfLines(message)) EXPECT_LE(line.size(), 78u) << line;
  std::ofstream(dir.path() / "m.eml", std::ios::binary) << message;

  const json parsed = parseEml(dir.path() / "m.eml");
  if (parsed.is_null()) GTEST_SKIP() << "no python3 to decode with";
  EXPECT_EQ(parsed["defects"], json::array()) << message;
  EXPECT_EQ(parsed["to_decoded"], n.to_name + " <" + n.to_address + ">");
  EXPECT_EQ(parsed["to_address"], n.to_address);
  EXPECT_EQ(parsed["subject_decoded"], n.subject);
  EXPECT_EQ(parsed["headers"]["Subject"], n.subject);
  EXPECT_EQ(parsed["headers"]["From"], "Fleet Ops <ops@example.org>");
  EXPECT_EQ(parsed["content_type"], "text/plain");
  EXPECT_EQ(parsed["charset"], "utf-8");
  EXPECT_EQ(parsed["body"], n.body);
}

// --- notice texts ------------------------------------------------------------------------

TEST(Notices, CancelSaysWhoCancelledWhichTaskAndWhen) {
  const auto notice = cancelNotice(sampleTask(), "Bob", kT0 + 5 * kMinuteMs);
  ASSERT_TRUE(notice);
  EXPECT_EQ(notice->to_address, "zoe@example.org");
  EXPECT_EQ(notice->to_name, "Zoë Müller");
  EXPECT_EQ(notice->subject, "CoBot task #12 was cancelled");
  EXPECT_NE(notice->body.find("Hello Zoë Müller,"), std::string::npos) << notice->body;
  EXPECT_NE(notice->body.find("cancelled by Bob at 2027-01-15T08:05:00Z"), std::string::npos) << notice->body;
  EXPECT_NE(notice->body.find("deliver 'coffee' from 7401 to 7405"), std::string::npos);
  EXPECT_NE(notice->body.find("cobot2"), std::string::npos);

  const auto self = cancelNotice(sampleTask(), "zoë müller", kT0);  // the owner, in another case
  ASSERT_TRUE(self);
  EXPECT_NE(self->body.find("cancelled by you at"), std::string::npos) << self->body;

  Task anonymous = sampleTask();
  anonymous.owner_email.clear();
  EXPECT_FALSE(cancelNotice(anonymous, "Bob", kT0));
}

TEST(Notices, FailedAndInfeasibleGiveTheReason) {
  const auto failed = failedNotice(sampleTask(), "robot cobot2 stopped responding", kT0);
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->subject, "CoBot task #12 failed");
  EXPECT_NE(failed->body.find("robot cobot2 stopped responding"), std::string::npos);

  const auto infeasible = infeasibleNotice(sampleTask(), "overlaps task #9 on every robot", kT0, kT0 + kHourMs);
  ASSERT_TRUE(infeasible);
  EXPECT_NE(infeasible->subject.find("#12"), std::string::npos);
  EXPECT_NE(infeasible->body.find("overlaps task #9 on every robot"), std::string::npos);
  EXPECT_NE(infeasible->body.find("2027-01-15T09:00:00Z"), std::string::npos) << infeasible->body;
  const auto no_earliest = infeasibleNotice(sampleTask(), "no robot", kT0);
  EXPECT_NE(no_earliest->body.find("Please book another window."), std::string::npos);
}

TEST(Notices, DescribeEveryTaskType) {
  Task t = sampleTask();
  t.type = TaskType::GoToLocation;
  EXPECT_EQ(describeTask(t), "go to 7405");
  t.type = TaskType::DeliverMessage;
  EXPECT_EQ(describeTask(t), "deliver a message to 7405");
  t.type = TaskType::Telepresence;
  EXPECT_EQ(describeTask(t), "telepresence at 7405");
  t.type = TaskType::MultiObjectDeliver;
  t.stops = {{"7401", StopAction::Pickup, "mail"}, {"7410", StopAction::Dropoff, "mail"}};
  EXPECT_EQ(describeTask(t), "deliver 2 stops: pick up 'mail' at 7401, drop off 'mail' at 7410");
}

// --- dispatch ----------------------------------------------------------------------------

// Delivers according to a script of outcomes, one per call, and records what it was handed.
class ScriptedTransport final : public MailTransport {
 public:
  explicit ScriptedTransport(std::deque<DeliveryStatus> script) : script_(std::move(script)) {}
  DeliveryResult deliver(const OutgoingMail& mail) override {
    handed.push_back(mail);
    const DeliveryStatus status = script_.empty() ? DeliveryStatus::Delivered : script_.front();
    if (!script_.empty()) script_.pop_front();
    return {status, status == DeliveryStatus::Delivered ? "" : "scripted failure"};
  }
  std::vector<OutgoingMail> handed;

 private:
  std::deque<DeliveryStatus> script_;
};

class DispatchTest : public ::testing::Test {
 protected:
  TempDir dir_;
  TaskStore store_ = TaskStore::open(dir_.path() / "tasks.db");
  Backoff backoff_{.initial = 10 * kSecondMs, .factor = 2.0, .max = kMinuteMs};

  std::int64_t enqueue(const std::string& to) {
    return store_.enqueueNotice({"Someone", to, "subject for " + to, "body\n"}, kT0);
  }
};

TEST_F(DispatchTest, UnreachableServerStopsTheRoundAndNothingIsLost) {
  const auto a = enqueue("a@example.org");
  const auto b = enqueue("b@example.org");
  const auto c = enqueue("c@example.org");
  ScriptedTransport transport({DeliveryStatus::Rejected, DeliveryStatus::Unreachable});
  NoticeDispatcher dispatcher(store_, transport, {}, backoff_);

  auto summary = dispatcher.dispatchDue(kT0);
  EXPECT_EQ(summary.delivered, 0u);
  EXPECT_EQ(summary.failed, 2u);
  EXPECT_EQ(summary.deferred, 1u);
  ASSERT_EQ(transport.handed.size(), 2u);
  EXPECT_EQ(transport.handed[0].to_address, "a@example.org");
  EXPECT_EQ(transport.handed[0].name, "notice-" + std::to_string(a) + "-" + std::to_string(kT0));
  EXPECT_NE(transport.handed[0].message.find("Subject: subject for a@example.org\r\n"), std::string::npos);
  EXPECT_EQ(store_.getNotice(a)->attempts, 1);
  EXPECT_EQ(store_.getNotice(a)->last_error, "scripted failure");
  EXPECT_EQ(store_.getNotice(b)->next_attempt, kT0 + 10 * kSecondMs);
  EXPECT_EQ(store_.getNotice(c)->attempts, 0);  // deferred, not attempted

  summary = dispatcher.dispatchDue(kT0 + kSecondMs);  // only c is due
  EXPECT_EQ(summary.delivered, 1u);
  EXPECT_TRUE(store_.getNotice(c)->delivered);

  summary = dispatcher.dispatchDue(kT0 + 10 * kSecondMs);
  EXPECT_EQ(summary.delivered, 2u);
  EXPECT_EQ(store_.undeliveredCount(), 0u);
  EXPECT_EQ(store_.getNotice(a)->delivered, kT0 + 10 * kSecondMs);
  EXPECT_EQ(dispatcher.dispatchDue(kT0 + kHourMs).delivered, 0u);
  EXPECT_EQ(transport.handed.size(), 5u);  // each delivered exactly once
}

TEST_F(DispatchTest, BackoffGrowsWithEachFailure) {
  const auto id = enqueue("a@example.org");
  ScriptedTransport transport(
      {DeliveryStatus::Rejected, DeliveryStatus::Rejected, DeliveryStatus::Rejected, DeliveryStatus::Rejected});
  NoticeDispatcher dispatcher(store_, transport, {}, backoff_);
  TimeMs now = kT0;
  std::vector<TimeMs> waits;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(dispatcher.dispatchDue(now).failed, 1u);
    const TimeMs next = store_.getNotice(id)->next_attempt;
    EXPECT_EQ(dispatcher.dispatchDue(next - 1).failed, 0u);  // not due before its time
    waits.push_back(next - now);
    now = next;
  }
  EXPECT_EQ(waits, (std::vector<TimeMs>{10'000, 20'000, 40'000, 60'000}));
  EXPECT_EQ(dispatcher.dispatchDue(now).delivered, 1u);
  EXPECT_EQ(store_.getNotice(id)->attempts, 4);
}

// A transport that throws (not one that reports a failure) fails that notice only.
TEST_F(DispatchTest, ATransportThatThrowsFailsItsNoticeOnly) {
  class Throwing final : public MailTransport {
   public:
    DeliveryResult deliver(const OutgoingMail& mail) override {
      if (mail.to_address == "a@example.org") throw std::runtime_error("the library blew up");
      return {DeliveryStatus::Delivered, ""};
    }
  } transport;
  const auto a = enqueue("a@example.org");
  const auto b = enqueue("b@example.org");
  NoticeDispatcher dispatcher(store_, transport, {}, backoff_);
  const auto summary = dispatcher.dispatchDue(kT0);
  EXPECT_EQ(summary.failed, 1u);
  EXPECT_EQ(summary.delivered, 1u);
  EXPECT_EQ(store_.getNotice(a)->last_error, "transport error: the library blew up");
  EXPECT_EQ(store_.getNotice(a)->next_attempt, kT0 + backoff_.initial);
  EXPECT_TRUE(store_.getNotice(b)->delivered);
}

// The mailer thread's round: a store error is caught (the server lives on), the next round backs
// off, and once the store works again the notices go out and the pace is back to normal.
TEST_F(DispatchTest, TheMailerSurvivesAStoreErrorAndRetriesWithBackoff) {
  const auto id = enqueue("a@example.org");
  ScriptedTransport transport({});
  NoticeDispatcher dispatcher(store_, transport, {}, backoff_);
  const MailerOptions options{.period = std::chrono::milliseconds(1000), .backoff = {1000, 2.0, 8000}};
  Mailer mailer(dispatcher, store_, options);
  // Another program takes the outbox away: every query of it fails with a StoreError.
  const auto sql = [&](const std::string& statement) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir_.path() / "tasks.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
  };
  sql("ALTER TABLE outbox RENAME TO outbox_away");
  std::vector<long> delays;
  for (int i = 0; i < 5; ++i) {
    EXPECT_NO_THROW(EXPECT_FALSE(mailer.round(kT0 + i * kSecondMs)));
    delays.push_back(static_cast<long>(mailer.nextDelay().count()));
  }
  EXPECT_EQ(mailer.failuresInARow(), 5);
  EXPECT_EQ(delays, (std::vector<long>{1000, 2000, 4000, 8000, 8000}));
  EXPECT_TRUE(transport.handed.empty());

  sql("ALTER TABLE outbox_away RENAME TO outbox");
  EXPECT_TRUE(mailer.round(kT0 + 10 * kSecondMs));
  EXPECT_EQ(mailer.failuresInARow(), 0);
  EXPECT_EQ(mailer.nextDelay(), options.period);
  EXPECT_TRUE(store_.getNotice(id)->delivered);
  EXPECT_EQ(transport.handed.size(), 1u);
}

TEST_F(DispatchTest, AnUndeliverableAddressIsNeverHandedOn) {
  const auto id = enqueue("not an address");
  ScriptedTransport transport({});
  NoticeDispatcher dispatcher(store_, transport, {}, backoff_);
  EXPECT_EQ(dispatcher.dispatchDue(kT0).failed, 1u);
  EXPECT_TRUE(transport.handed.empty());
  EXPECT_NE(store_.getNotice(id)->last_error.find("not a deliverable address"), std::string::npos);
}

TEST_F(DispatchTest, SpoolWritesAValidEmlAtomically) {
  const auto notice = cancelNotice(sampleTask(), "Bob", kT0);
  ASSERT_TRUE(notice);
  const auto id = store_.enqueueNotice(*notice, kT0);
  SpoolTransport spool(dir_.path() / "spool" / "notices");
  NoticeDispatcher dispatcher(store_, spool, {"CoBot Fleet", "cobot@example.org"}, backoff_);
  EXPECT_EQ(dispatcher.dispatchDue(kT0).delivered, 1u);

  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(spool.folder())) files.push_back(entry.path());
  ASSERT_EQ(files.size(), 1u) << "a temporary file was left behind";
  EXPECT_EQ(files[0].filename(), "notice-" + std::to_string(id) + "-" + std::to_string(kT0) + ".eml");
  EXPECT_EQ(readFile(files[0]), composeMessage(*store_.getNotice(id), {"CoBot Fleet", "cobot@example.org"}));

  const json parsed = parseEml(files[0]);
  if (parsed.is_null()) GTEST_SKIP() << "no python3 to decode with";
  EXPECT_EQ(parsed["defects"], json::array());
  EXPECT_EQ(parsed["to_name"], "Zoë Müller");
  EXPECT_EQ(parsed["to_address"], "zoe@example.org");
  EXPECT_EQ(parsed["headers"]["Subject"], "CoBot task #12 was cancelled");
  EXPECT_EQ(parsed["body"], notice->body);
}

TEST_F(DispatchTest, AnUnwritableSpoolKeepsTheNotice) {
  const auto id = enqueue("a@example.org");
  std::ofstream(dir_.path() / "blocker") << "a file where the folder should be";
  SpoolTransport spool(dir_.path() / "blocker" / "notices");
  NoticeDispatcher dispatcher(store_, spool, {}, backoff_);
  EXPECT_EQ(dispatcher.dispatchDue(kT0).failed, 1u);
  const auto notice = store_.getNotice(id);
  EXPECT_EQ(notice->attempts, 1);
  EXPECT_FALSE(notice->delivered);
  EXPECT_NE(notice->last_error.find("blocker"), std::string::npos) << notice->last_error;
}

// --- options -----------------------------------------------------------------------------

TEST(NotifyOptions, ReadsEveryKeyAndPicksTheTransport) {
  const ConfigNode root = ConfigNode::parse(R"(
notify:
  from_name: Fleet
  from_address: fleet@example.org
  spool_dir: /var/spool/cobot
  max_per_round: 5
  smtp: {url: "smtp://mail.example.org:587", user: u, password: p, tls: required,
         connect_timeout_ms: 500, timeout_ms: 4000}
  retry: {initial_ms: 1000, factor: 3, max_ms: 9000}
)");
  const NotifyOptions o = readNotifyOptions(root.child("notify"));
  root.finish();
  EXPECT_EQ(o.from.name, "Fleet");
  EXPECT_EQ(o.from.address, "fleet@example.org");
  EXPECT_EQ(o.spool_dir, "/var/spool/cobot");
  EXPECT_EQ(o.max_per_round, 5u);
  EXPECT_EQ(o.smtp.url, "smtp://mail.example.org:587");
  EXPECT_EQ(o.smtp.user, "u");
  EXPECT_EQ(o.smtp.password, "p");
  EXPECT_EQ(o.smtp.tls, TlsMode::Required);
  EXPECT_EQ(o.smtp.connect_timeout_ms, 500);
  EXPECT_EQ(o.smtp.timeout_ms, 4000);
  EXPECT_EQ(o.retry.initial, 1000);
  EXPECT_EQ(o.retry.factor, 3.0);
  EXPECT_EQ(o.retry.max, 9000);
  EXPECT_NE(dynamic_cast<SmtpTransport*>(makeTransport(o).get()), nullptr);
  EXPECT_NE(dynamic_cast<SpoolTransport*>(makeTransport(NotifyOptions{}).get()), nullptr);
}

TEST(NotifyOptions, RejectsBadValuesAndUnknownKeys) {
  const auto rejected = [](const std::string& yaml, const std::string& expected) {
    try {
      const ConfigNode root = ConfigNode::parse(yaml);
      readNotifyOptions(root.child("notify"));
      root.finish();
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  rejected("notify: {smtp: {tls: maybe}}", "maybe");
  rejected("notify: {smtp: {url: 'http://x'}}", "smtp://");
  rejected("notify: {from_address: nobody}", "from_address");
  rejected("notify: {retry: {initial_ms: 0}}", "initial_ms");
  rejected("notify: {retry: {initial_ms: 5000, max_ms: 10}}", "max_ms");
  rejected("notify: {retry: {factor: 0.5}}", "factor");
  rejected("notify: {smtp: {hots: x}}", "hots");
}

// --- SMTP against a real server ------------------------------------------------------------

// aiosmtpd in a child process, saving every message it accepts into a Maildir.
class SmtpServer {
 public:
  SmtpServer(const std::string& python, int port, const fs::path& maildir, const fs::path& log)
      : port_(port), maildir_(maildir) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(out, 2);
      const std::string listen = "127.0.0.1:" + std::to_string(port);
      ::execlp(python.c_str(), python.c_str(), "-m", "aiosmtpd", "-n", "-l", listen.c_str(), "-c",
               "aiosmtpd.handlers.Mailbox", maildir.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~SmtpServer() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }

  // Polls until the port accepts connections; false if the child died or 20 s passed.
  bool waitUntilListening() {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < give_up) {
      if (testing::acceptsConnections(port_)) return true;
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  std::vector<fs::path> messages() const {
    std::vector<fs::path> files;
    if (fs::exists(maildir_ / "new"))
      for (const auto& entry : fs::directory_iterator(maildir_ / "new")) files.push_back(entry.path());
    return files;
  }

 private:
  int port_;
  fs::path maildir_;
  pid_t pid_ = -1;
};

class SmtpTest : public DispatchTest {
 protected:
  void SetUp() override {
    python_ = findPython("aiosmtpd");
    if (python_.empty()) GTEST_SKIP() << "python3 -m aiosmtpd is not available";
    port_ = testing::freeLoopbackPort();
    options_.from = {"CoBot Fleet", "cobot@example.org"};
    options_.smtp.url = "smtp://127.0.0.1:" + std::to_string(port_);
    options_.smtp.connect_timeout_ms = 1000;
  }
  std::unique_ptr<SmtpServer> startServer() {
    auto server = std::make_unique<SmtpServer>(python_, port_, dir_.path() / "maildir", dir_.path() / "smtpd.log");
    if (!server->waitUntilListening())
      ADD_FAILURE() << "aiosmtpd did not start: " << readFile(dir_.path() / "smtpd.log");
    return server;
  }

  std::string python_;
  int port_ = 0;
  NotifyOptions options_;
};

TEST_F(SmtpTest, DeliversToARealSmtpServer) {
  const auto server = startServer();
  const auto notice = cancelNotice(sampleTask(), "Bob", kT0);
  ASSERT_TRUE(notice);
  const auto id = store_.enqueueNotice(*notice, kT0);
  const auto transport = makeTransport(options_);
  NoticeDispatcher dispatcher(store_, *transport, options_.from, backoff_);

  const auto summary = dispatcher.dispatchDue(kT0);
  ASSERT_EQ(summary.delivered, 1u) << store_.getNotice(id)->last_error;
  EXPECT_EQ(store_.getNotice(id)->delivered, kT0);

  const auto files = server->messages();
  ASSERT_EQ(files.size(), 1u);
  const json parsed = parseEml(files[0]);
  ASSERT_FALSE(parsed.is_null());
  EXPECT_EQ(parsed["headers"]["X-RcptTo"], "zoe@example.org");
  EXPECT_EQ(parsed["headers"]["X-MailFrom"], "cobot@example.org");
  EXPECT_EQ(parsed["headers"]["Subject"], "CoBot task #12 was cancelled");
  EXPECT_EQ(parsed["to_name"], "Zoë Müller");
  EXPECT_EQ(parsed["body"], notice->body);
}

TEST_F(SmtpTest, ANoticeWaitsInTheOutboxWhileTheServerIsDown) {
  const auto notice = failedNotice(sampleTask(), "robot cobot2 stopped responding", kT0);
  const auto id = store_.enqueueNotice(*notice, kT0);
  const auto transport = makeTransport(options_);
  NoticeDispatcher dispatcher(store_, *transport, options_.from, backoff_);

  // Nobody listens on the port yet.
  auto summary = dispatcher.dispatchDue(kT0);
  EXPECT_EQ(summary.failed, 1u);
  auto stored = store_.getNotice(id);
  EXPECT_EQ(stored->attempts, 1);
  EXPECT_FALSE(stored->delivered);
  EXPECT_NE(stored->last_error.find("connect"), std::string::npos) << stored->last_error;

  const auto server = startServer();
  EXPECT_EQ(dispatcher.dispatchDue(kT0 + kSecondMs).delivered, 0u);  // still backing off
  summary = dispatcher.dispatchDue(stored->next_attempt);
  EXPECT_EQ(summary.delivered, 1u) << store_.getNotice(id)->last_error;
  stored = store_.getNotice(id);
  EXPECT_EQ(stored->delivered, stored->next_attempt);
  EXPECT_EQ(stored->attempts, 1);

  const auto files = server->messages();
  ASSERT_EQ(files.size(), 1u);
  const json parsed = parseEml(files[0]);
  ASSERT_FALSE(parsed.is_null());
  EXPECT_EQ(parsed["headers"]["X-RcptTo"], "zoe@example.org");
  EXPECT_EQ(parsed["headers"]["Subject"], "CoBot task #12 failed");
}

TEST_F(SmtpTest, RequiredTlsIsNeverDroppedSilently) {
  const auto server = startServer();  // offers no STARTTLS
  options_.smtp.tls = TlsMode::Required;
  const auto id = store_.enqueueNotice(*cancelNotice(sampleTask(), "Bob", kT0), kT0);
  const auto transport = makeTransport(options_);
  NoticeDispatcher dispatcher(store_, *transport, options_.from, backoff_);
  EXPECT_EQ(dispatcher.dispatchDue(kT0).failed, 1u);
  EXPECT_EQ(store_.getNotice(id)->attempts, 1);
  EXPECT_TRUE(server->messages().empty());

  options_.smtp.tls = TlsMode::Try;  // falls back to plain text when STARTTLS is not offered
  const auto relaxed = makeTransport(options_);
  NoticeDispatcher retry(store_, *relaxed, options_.from, backoff_);
  EXPECT_EQ(retry.dispatchDue(kT0 + kHourMs).delivered, 1u) << store_.getNotice(id)->last_error;
  EXPECT_EQ(server->messages().size(), 1u);
}

}  // namespace
}  // namespace cobot::notify
