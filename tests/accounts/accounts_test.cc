// The accounts core with a real TaskStore (temporary file) and real libsodium: sign-in with
// argon2id passwords, throttled failures (per account and over the whole server), expiring and
// revocable tokens of which only a hash is stored, user administration by administrators only,
// the audit log, who may cancel (owner, administrator, and the dialog policies name / pin /
// off), and the RequestGate in front of a real BookingService (owners, robots' dialog
// requests, what a user sees of others' tasks). No DDS: every call takes `now`.
#include "server/accounts/account_service.h"
#include "server/accounts/request_gate.h"
#include "server/accounts/secrets.h"

#include "common/map.h"
#include "common/travel_oracle.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <memory>

namespace cobot::accounts {
namespace {

namespace fs = std::filesystem;
using server::BookingService;
using server::RobotState;
using store::AccountStore;
using store::Attempts;
using store::TaskStore;
using store::UserRole;

constexpr TimeMs kT0 = 1'800'000'000'000;

class AccountsTest : public ::testing::Test {
 protected:
  AccountsTest()
      : path_(fs::temp_directory_path() /
              ("cobot_accounts_test_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".sqlite")) {
    remove();
    store_ = std::make_unique<TaskStore>(TaskStore::open(path_));
    accounts_ = std::make_unique<AccountStore>(*store_);
    add("Root", UserRole::Administrator, "root-password");
    add("Alice", UserRole::User, "alice-password");
    add("Bob", UserRole::User, "bob-password");
  }
  ~AccountsTest() override {
    gate_.reset();
    booking_.reset();
    service_.reset();
    accounts_.reset();
    store_.reset();
    remove();
  }
  void remove() {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path_.string() + suffix);
  }
  void add(const std::string& name, UserRole role, const std::string& password) {
    store_->upsertUser({name, name + "@example.org", role});
    accounts_->setPasswordHash(name, accounts::hashSecret(password));
  }

  AccountService& service(AccountOptions options = {}) {
    service_ = std::make_unique<AccountService>(*accounts_, options);
    return *service_;
  }
  SessionReply login(const std::string& user, const std::string& password, TimeMs now, std::string request_id = {}) {
    static int counter = 0;
    return service_->session({.client_id = "cli",
                              .request_id = request_id.empty() ? std::to_string(++counter) : request_id,
                              .op = SessionOp::Login,
                              .user = user,
                              .password = password,
                              .identity = "cli"},
                             now);
  }
  std::string tokenOf(const std::string& user, const std::string& password, TimeMs now = kT0) {
    const auto reply = login(user, password, now);
    EXPECT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
    return reply.token;
  }
  std::vector<AuditEntry> audit(const std::string& kind) const {
    std::vector<AuditEntry> out;
    for (auto& e : accounts_->auditSince(0, 10'000))
      if (e.kind == kind) out.push_back(e);
    return out;
  }

  fs::path path_;
  std::unique_ptr<TaskStore> store_;
  std::unique_ptr<AccountStore> accounts_;
  std::unique_ptr<AccountService> service_;
  std::unique_ptr<BookingService> booking_;
  std::unique_ptr<RequestGate> gate_;
};

// --- secrets ---------------------------------------------------------------------------------

TEST(Secrets, Argon2idHashesVerifyOnlyTheirSecretAndTokensHaveTheFixedForm) {
  const std::string hash = accounts::hashSecret("correct horse");
  EXPECT_TRUE(hash.starts_with("$argon2id$")) << hash;     // what a users file's password_hash takes
  EXPECT_NE(hash, accounts::hashSecret("correct horse"));  // salted
  EXPECT_TRUE(accounts::verifySecret(hash, "correct horse"));
  EXPECT_FALSE(accounts::verifySecret(hash, "correct horse "));
  EXPECT_FALSE(accounts::verifySecret("", "correct horse"));
  EXPECT_FALSE(accounts::verifySecret("$argon2id$garbage", "correct horse"));
  const auto token = accounts::newToken();
  EXPECT_EQ(token.token.size(), kTokenLength);
  const auto parts = accounts::splitToken(token.token);
  ASSERT_TRUE(parts);
  EXPECT_EQ(parts->selector, token.selector);
  EXPECT_TRUE(accounts::sameHash(accounts::secretHash(parts->secret), token.secret_hash));
  EXPECT_FALSE(accounts::sameHash(token.secret_hash, token.secret_hash.substr(1)));
  EXPECT_FALSE(accounts::splitToken(token.token.substr(1)));
  EXPECT_FALSE(accounts::splitToken(std::string(kTokenLength, 'x')));
}

// --- signing in and out ----------------------------------------------------------------------

TEST_F(AccountsTest, ASignInGivesAFixedFormTokenOfWhichOnlyAHashIsStored) {
  auto& s = service();
  const auto reply = login("alice", "alice-password", kT0);
  ASSERT_EQ(reply.status, ReplyStatus::Success) << reply.reason;
  EXPECT_EQ(reply.user, "Alice");  // the stored spelling
  EXPECT_FALSE(reply.administrator);
  EXPECT_EQ(reply.expires, kT0 + 12 * kHourMs);
  EXPECT_FALSE(checkTokenForm("token", reply.token)) << reply.token;
  EXPECT_NE(reply.token, tokenOf("Alice", "alice-password"));  // random: a new one each time

  const auto who = s.authenticate(reply.token, kT0 + 1);
  ASSERT_TRUE(std::holds_alternative<Caller>(who)) << std::get<Refusal>(who).reason;
  EXPECT_EQ(std::get<Caller>(who).name, "Alice");

  // Nothing in the database file holds the token or its secret half.
  const auto parts = accounts::splitToken(reply.token);
  ASSERT_TRUE(parts);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT selector, secret_hash FROM sessions", -1, &st, nullptr), SQLITE_OK);
  int rows = 0;
  while (sqlite3_step(st) == SQLITE_ROW) {
    ++rows;
    const std::string secret_hash(static_cast<const char*>(sqlite3_column_blob(st, 1)), sqlite3_column_bytes(st, 1));
    EXPECT_EQ(secret_hash.find(parts->secret), std::string::npos);
    EXPECT_EQ(secret_hash.size(), 32u);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(audit("login").size(), 2u);
}

TEST_F(AccountsTest, AWrongPasswordIsRefusedAuditedAndThenThrottledWithBackoff) {
  service();  // 3 free failures, then 2 s, 4 s, ...
  for (int i = 0; i < 3; ++i) {
    const auto reply = login("Alice", "not-her-password", kT0 + i);
    EXPECT_EQ(reply.status, ReplyStatus::Unauthorized);
    EXPECT_EQ(reply.token, "");
    EXPECT_NE(reply.reason.find("wrong user name or password"), std::string::npos) << reply.reason;
  }
  const auto failed = audit("login-failed");
  ASSERT_EQ(failed.size(), 3u);
  EXPECT_EQ(failed[0].who, "Alice");
  EXPECT_EQ(failed[0].identity, "cli");

  // The right password right after three failures waits, and the reply says how long and why.
  const auto throttled = login("Alice", "alice-password", kT0 + 3);
  EXPECT_EQ(throttled.status, ReplyStatus::Unauthorized);
  EXPECT_NE(throttled.reason.find("try again in 2 s"), std::string::npos) << throttled.reason;
  EXPECT_NE(throttled.reason.find("twice as long"), std::string::npos) << throttled.reason;
  EXPECT_EQ(audit("login-throttled").size(), 1u);
  // Bob is not held up by Alice's failures.
  EXPECT_EQ(login("Bob", "bob-password", kT0 + 3).status, ReplyStatus::Success);

  // Once the backoff has passed, a fourth failure doubles it...
  EXPECT_EQ(login("Alice", "wrong-again", kT0 + 2 + 2 * kSecondMs).status, ReplyStatus::Unauthorized);
  const auto longer = login("Alice", "alice-password", kT0 + 2 + 2 * kSecondMs + 3 * kSecondMs);
  EXPECT_NE(longer.reason.find("try again in 1 s"), std::string::npos) << longer.reason;
  // ...and after it the right password works and starts the count over.
  EXPECT_EQ(login("Alice", "alice-password", kT0 + 2 + 6 * kSecondMs).status, ReplyStatus::Success);
  EXPECT_EQ(accounts_->attempts("login:alice"), Attempts{});
}

TEST_F(AccountsTest, ManyFailuresOnTheWholeServerMakeEverySignInWait) {
  AccountOptions options;
  options.global_failures = 5;
  service(options);
  for (int i = 0; i < 5; ++i)  // five names, one failure each: no account is throttled
    EXPECT_EQ(login("guess" + std::to_string(i), "whatever-password", kT0 + i).status, ReplyStatus::Unauthorized);
  const auto held = login("Bob", "bob-password", kT0 + 10);
  EXPECT_EQ(held.status, ReplyStatus::Unauthorized);
  EXPECT_NE(held.reason.find("on this server"), std::string::npos) << held.reason;
  EXPECT_EQ(login("Bob", "bob-password", kT0 + kMinuteMs + 1).status, ReplyStatus::Success);
}

TEST_F(AccountsTest, AResentSignInIsAnsweredAgainNotCountedAgain) {
  service();
  const auto first = login("Alice", "wrong-password", kT0, "same-id");
  const auto again = login("Alice", "wrong-password", kT0, "same-id");
  EXPECT_EQ(again, first);
  EXPECT_EQ(accounts_->attempts("login:alice").failures, 1);
}

TEST_F(AccountsTest, ExpiredRevokedMalformedAndUnknownTokensAreRefused) {
  AccountOptions options;
  options.token_lifetime = kHourMs;
  auto& s = service(options);
  const std::string token = tokenOf("Alice", "alice-password");
  const auto refusal = [&](const std::string& t, TimeMs now) {
    const auto who = s.authenticate(t, now);
    return std::holds_alternative<Refusal>(who) ? std::get<Refusal>(who) : Refusal{ReplyStatus::Success, "", ""};
  };
  EXPECT_EQ(refusal(token, kT0 + kHourMs - 1).status, ReplyStatus::Success);
  EXPECT_NE(refusal(token, kT0 + kHourMs).reason.find("expired"), std::string::npos);

  const std::string other = tokenOf("Alice", "alice-password");
  const auto out = s.session({.op = SessionOp::Logout, .token = other}, kT0 + 5);
  EXPECT_EQ(out.status, ReplyStatus::Success) << out.reason;
  EXPECT_NE(refusal(other, kT0 + 6).reason.find("revoked"), std::string::npos);
  EXPECT_EQ(audit("logout").size(), 1u);

  EXPECT_EQ(refusal("", kT0).status, ReplyStatus::Unauthorized);
  const Refusal malformed = refusal("cbt1_short", kT0);
  EXPECT_EQ(malformed.status, ReplyStatus::Invalid);
  EXPECT_EQ(malformed.field, "token");
  std::string forged = token;
  forged.back() = forged.back() == 'a' ? 'b' : 'a';  // the right selector, another secret
  EXPECT_NE(refusal(forged, kT0).reason.find("unknown token"), std::string::npos);
  // A removed account's tokens go with it.
  const std::string bobs = tokenOf("Bob", "bob-password");
  accounts_->remove("Bob");
  EXPECT_EQ(refusal(bobs, kT0).status, ReplyStatus::Unauthorized);
}

TEST_F(AccountsTest, StringsFromTheWireAreBoundedAndTheFieldNamed) {
  service();
  const auto long_name = login(std::string(65, 'a'), "a-password", kT0);
  EXPECT_EQ(long_name.status, ReplyStatus::Invalid);
  EXPECT_EQ(long_name.field, "user");
  const auto long_password = login("Alice", std::string(kMaxPassword + 1, 'p'), kT0);
  EXPECT_EQ(long_password.status, ReplyStatus::Invalid);
  EXPECT_EQ(long_password.field, "password");
  EXPECT_EQ(login("Alice\n", "a-password", kT0).field, "user");  // control characters
  EXPECT_EQ(accounts_->attempts("login:alice"), Attempts{});     // none of them counted as a try
}

// --- managing users --------------------------------------------------------------------------

TEST_F(AccountsTest, OnlyAdministratorsManageUsersAndReadTheAudit) {
  auto& s = service();
  const std::string alice = tokenOf("Alice", "alice-password");
  const std::string root = tokenOf("Root", "root-password");
  const auto as = [&](const std::string& token, UserRequest r) {
    r.token = token;
    r.identity = "cli";
    return s.manageUser(r, kT0 + 10);
  };
  for (const UserRequest& r :
       {UserRequest{.op = UserOp::Add, .name = "Eve", .email = "eve@example.org", .secret = "eve-password"},
        UserRequest{.op = UserOp::Remove, .name = "Bob"},
        UserRequest{.op = UserOp::Role, .name = "Alice", .administrator = true},
        UserRequest{.op = UserOp::Password, .name = "Bob", .secret = "bobs-new-password"},
        UserRequest{.op = UserOp::Pin, .name = "Bob", .secret = "1234"}})
    EXPECT_EQ(as(alice, r).status, ReplyStatus::Unauthorized) << toString(r.op);
  EXPECT_FALSE(accounts_->find("Eve"));
  EXPECT_EQ(accounts_->find("Alice")->user.role, UserRole::User);
  EXPECT_EQ(audit("refused").size(), 5u);
  const auto no_audit = s.audit({.token = alice, .identity = "cli"}, kT0 + 10);
  EXPECT_EQ(no_audit.status, ReplyStatus::Unauthorized);
  EXPECT_TRUE(no_audit.entries.empty());
  EXPECT_EQ(s.audit({.via_robot = "cobot1"}, kT0).status, ReplyStatus::Unauthorized);
  EXPECT_EQ(s.manageUser({.op = UserOp::Remove, .name = "Bob", .via_robot = "cobot1"}, kT0).status,
            ReplyStatus::Unauthorized);

  // A user sets their own password and PIN.
  EXPECT_EQ(as(alice, {.op = UserOp::Password, .secret = "alice-new-password"}).status, ReplyStatus::Success);
  EXPECT_EQ(as(alice, {.op = UserOp::Pin, .secret = "2468"}).status, ReplyStatus::Success);
  EXPECT_EQ(as(alice, {.op = UserOp::Pin, .secret = "12a4"}).field, "secret");
  EXPECT_EQ(login("Alice", "alice-new-password", kT0 + 11).status, ReplyStatus::Success);

  // An administrator does the rest.
  EXPECT_EQ(as(root, {.op = UserOp::Add, .name = "Eve", .email = "eve@example.org", .secret = "short"}).field,
            "secret");
  EXPECT_EQ(as(root, {.op = UserOp::Add, .name = "Eve", .email = "eve@example.org", .secret = "eve-password"}).status,
            ReplyStatus::Success);
  EXPECT_EQ(as(root, {.op = UserOp::Add, .name = "eve", .email = "e@example.org", .secret = "eve-password"}).status,
            ReplyStatus::Invalid);  // exists, in any case
  const std::string eve = tokenOf("Eve", "eve-password", kT0 + 12);
  EXPECT_EQ(as(root, {.op = UserOp::Role, .name = "Eve", .administrator = true}).status, ReplyStatus::Success);
  EXPECT_TRUE(std::get<Caller>(s.authenticate(eve, kT0 + 13)).administrator);  // at once, same token
  EXPECT_EQ(as(root, {.op = UserOp::Password, .name = "Eve", .secret = "eve-second-password"}).status,
            ReplyStatus::Success);
  EXPECT_TRUE(std::holds_alternative<Refusal>(s.authenticate(eve, kT0 + 14)));  // signed out by it
  EXPECT_EQ(as(root, {.op = UserOp::Remove, .name = "Eve"}).status, ReplyStatus::Success);
  EXPECT_EQ(as(root, {.op = UserOp::Remove, .name = "Eve"}).status, ReplyStatus::NotFound);
  // The last administrator stays one.
  EXPECT_EQ(as(root, {.op = UserOp::Remove, .name = "Root"}).status, ReplyStatus::Invalid);
  EXPECT_EQ(as(root, {.op = UserOp::Role, .name = "Root", .administrator = false}).status, ReplyStatus::Invalid);

  const auto log = s.audit({.token = root, .since = kT0 + 10, .identity = "cli"}, kT0 + 20);
  ASSERT_EQ(log.status, ReplyStatus::Success) << log.reason;
  std::vector<std::string> kinds;
  for (const auto& e : log.entries) kinds.push_back(e.kind);
  for (const char* k : {"refused", "user-passwd", "user-pin", "user-add", "user-role", "user-remove"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
}

TEST_F(AccountsTest, AForgeryIsAudited) {
  auto& s = service();
  s.recordForgery("intruder-1", "task event", "completion of task 4 claimed by cobot2", kT0);
  const auto entries = audit("forgery");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].identity, "intruder-1");
  EXPECT_NE(entries[0].detail.find("task 4"), std::string::npos);
}

// --- who may cancel --------------------------------------------------------------------------

Task taskOf(const std::string& owner) {
  Task t;
  t.id = 7;
  t.owner_name = owner;
  return t;
}

TEST_F(AccountsTest, TheSignedInOwnerOrAnAdministratorMayCancelNobodyElse) {
  auto& s = service();
  const Caller alice{"Alice", false, "x", "cli", ""};
  const Caller bob{"Bob", false, "y", "cli", ""};
  const Caller root{"Root", true, "z", "cli", ""};
  // The typed requester name counts for nothing when signed in.
  const CancelRequest typed{.requester = "Alice"};
  EXPECT_TRUE(s.mayCancel(alice, typed, taskOf("alice"), kT0).allowed);
  const auto refused = s.mayCancel(bob, typed, taskOf("Alice"), kT0);
  EXPECT_FALSE(refused.allowed);
  EXPECT_NE(refused.reason.find("signed in as 'Bob'"), std::string::npos) << refused.reason;
  const auto admin = s.mayCancel(root, {}, taskOf("Alice"), kT0);
  EXPECT_TRUE(admin.allowed);
  EXPECT_EQ(admin.by, "Root (administrator)");
}

TEST_F(AccountsTest, DialogPolicyNameTakesTheOwnersOrAnAdministratorsName) {
  AccountOptions options;
  options.dialog_cancel = DialogCancelPolicy::Name;
  auto& s = service(options);
  const Caller dialog{"", false, "", "cobot-robot-cobot1", "cobot1"};
  EXPECT_TRUE(s.mayCancel(dialog, {.requester = "alice"}, taskOf("Alice"), kT0).allowed);
  EXPECT_TRUE(s.mayCancel(dialog, {.requester = "Root"}, taskOf("Alice"), kT0).allowed);
  EXPECT_FALSE(s.mayCancel(dialog, {.requester = "Bob"}, taskOf("Alice"), kT0).allowed);
  EXPECT_FALSE(s.mayCancel(dialog, {}, taskOf("Alice"), kT0).allowed);
  EXPECT_NE(s.mayCancel(dialog, {.requester = "alice"}, taskOf("Alice"), kT0).by.find("cobot1's dialog"),
            std::string::npos);
}

TEST_F(AccountsTest, DialogPolicyPinWantsTheOwnersPinAndThrottlesWrongOnes) {
  AccountOptions options;
  options.dialog_cancel = DialogCancelPolicy::Pin;
  auto& s = service(options);
  const Caller dialog{"", false, "", "cobot-robot-cobot1", "cobot1"};
  // No PIN set: refused, saying so.
  const auto none = s.mayCancel(dialog, {.requester = "Alice", .pin = "1234"}, taskOf("Alice"), kT0);
  EXPECT_FALSE(none.allowed);
  EXPECT_NE(none.reason.find("no PIN"), std::string::npos) << none.reason;

  accounts_->setPinHash("Alice", accounts::hashSecret("2468"));
  accounts_->setPinHash("Root", accounts::hashSecret("9999"));
  const auto ask = s.mayCancel(dialog, {.requester = "Alice"}, taskOf("Alice"), kT0);
  EXPECT_FALSE(ask.allowed);
  EXPECT_EQ(ask.field, "pin");  // the dialog asks for it
  // The owner's name alone is not enough; a wrong PIN is refused without asking again.
  const auto wrong = s.mayCancel(dialog, {.requester = "Alice", .pin = "1357"}, taskOf("Alice"), kT0);
  EXPECT_FALSE(wrong.allowed);
  EXPECT_EQ(wrong.field, "");
  EXPECT_TRUE(s.mayCancel(dialog, {.requester = "someone", .pin = "2468"}, taskOf("Alice"), kT0 + 1).allowed);
  // An administrator who names themself cancels with their own PIN; Bob cannot with his name.
  EXPECT_TRUE(s.mayCancel(dialog, {.requester = "Root", .pin = "9999"}, taskOf("Alice"), kT0 + 2).allowed);
  EXPECT_FALSE(s.mayCancel(dialog, {.requester = "Bob", .pin = "9999"}, taskOf("Alice"), kT0 + 2).allowed);
  // Guessing: after three wrong PINs even the right one waits.
  for (int i = 0; i < 3; ++i)
    s.mayCancel(dialog, {.requester = "x", .pin = "000" + std::to_string(i)}, taskOf("Alice"), kT0 + 3);
  const auto held = s.mayCancel(dialog, {.requester = "x", .pin = "2468"}, taskOf("Alice"), kT0 + 4);
  EXPECT_FALSE(held.allowed);
  EXPECT_NE(held.reason.find("try again"), std::string::npos) << held.reason;
}

TEST_F(AccountsTest, DialogPolicyOffRefusesEveryCancelByDialog) {
  AccountOptions options;
  options.dialog_cancel = DialogCancelPolicy::Off;
  auto& s = service(options);
  accounts_->setPinHash("Alice", accounts::hashSecret("2468"));
  const Caller dialog{"", false, "", "cobot-robot-cobot1", "cobot1"};
  for (const CancelRequest& r : {CancelRequest{.requester = "Alice"}, CancelRequest{.requester = "Root"},
                                 CancelRequest{.requester = "Alice", .pin = "2468"}})
    EXPECT_FALSE(s.mayCancel(dialog, r, taskOf("Alice"), kT0).allowed);
  // Signed in, the owner still may.
  EXPECT_TRUE(s.mayCancel({"Alice", false, "x", "cli", ""}, {}, taskOf("Alice"), kT0).allowed);
}

// --- the gate in front of the booking core ---------------------------------------------------

const TravelOracle& oracle() {
  static const Map map = std::get<Map>(loadMap(defaultMapPath()));
  static const TravelOracle o(map);
  return o;
}

class GateTest : public AccountsTest {
 protected:
  RequestGate& gate() {
    service();
    const Map& map = oracle().map();
    booking_ = std::make_unique<BookingService>(
        oracle(), *store_, std::vector<RobotState>{{.id = "cobot1", .pose = map.findPlace("elevator")->pose}});
    booking_->restore(kT0);
    gate_ = std::make_unique<RequestGate>(*booking_, *service_);
    return *gate_;
  }
  static BookingRequest trip(const std::string& token, const std::string& owner = {}) {
    BookingRequest r;
    r.token = token;
    r.identity = "cli";
    r.task.type = TaskType::GoToLocation;
    r.task.destination = "7405";
    r.task.owner_name = owner;
    r.task.message = "private";
    r.task.window_start = kT0;
    r.task.window_end = kT0 + kHourMs;
    return r;
  }
};

TEST_F(GateTest, TheOwnerOfABookingIsTheSignedInUserUnlessAnAdministratorBooksForSomeone) {
  auto& g = gate();
  const std::string alice = tokenOf("Alice", "alice-password");
  const std::string root = tokenOf("Root", "root-password");
  const auto replies =
      g.bookBatch({trip(alice), trip(alice, "bob"), trip(""), trip(root, "Bob"), trip(alice, "ALICE")}, kT0);
  ASSERT_EQ(replies.size(), 5u);
  EXPECT_EQ(replies[0].status, ReplyStatus::Success) << replies[0].reason;
  EXPECT_EQ(replies[1].status, ReplyStatus::Unauthorized);
  EXPECT_EQ(replies[1].field, "owner_name");
  EXPECT_EQ(replies[2].status, ReplyStatus::Unauthorized);
  EXPECT_EQ(replies[3].status, ReplyStatus::Success) << replies[3].reason;
  EXPECT_EQ(replies[4].status, ReplyStatus::Success) << replies[4].reason;
  EXPECT_EQ(store_->getTask(replies[0].task_id)->task.owner_name, "Alice");
  EXPECT_EQ(store_->getTask(replies[0].task_id)->task.owner_email, "Alice@example.org");  // from the account
  EXPECT_EQ(store_->getTask(replies[3].task_id)->task.owner_name, "Bob");
  EXPECT_EQ(store_->getTask(replies[4].task_id)->task.owner_name, "Alice");
  EXPECT_EQ(audit("refused").size(), 2u);
}

TEST_F(GateTest, ANonOwnerCannotCancelTheOwnerAndAnAdministratorCan) {
  auto& g = gate();
  const std::string alice = tokenOf("Alice", "alice-password");
  const std::string bob = tokenOf("Bob", "bob-password");
  const std::string root = tokenOf("Root", "root-password");
  const auto first = g.bookBatch({trip(alice)}, kT0)[0];
  const auto second = g.bookBatch({trip(alice)}, kT0)[0];
  // Bob typing Alice's name changes nothing: the cancel is decided on who is signed in.
  const auto refused =
      g.cancel({.token = bob, .task_id = first.task_id, .requester = "Alice", .identity = "cli-b"}, kT0 + 1);
  EXPECT_EQ(refused.status, ReplyStatus::Unauthorized);
  EXPECT_EQ(store_->getTask(first.task_id)->task.status, TaskStatus::Scheduled);
  EXPECT_EQ(g.cancel({.token = alice, .task_id = first.task_id}, kT0 + 2).status, ReplyStatus::Success);
  EXPECT_EQ(g.cancel({.token = root, .task_id = second.task_id}, kT0 + 3).status, ReplyStatus::Success);
  const auto refusals = audit("cancel-refused");
  ASSERT_EQ(refusals.size(), 1u);
  EXPECT_EQ(refusals[0].who, "Bob");
  EXPECT_EQ(refusals[0].identity, "cli-b");
  const auto cancels = audit("cancel");
  ASSERT_EQ(cancels.size(), 2u);
  EXPECT_NE(cancels[1].detail.find("Root (administrator)"), std::string::npos) << cancels[1].detail;
  EXPECT_EQ(store_->undeliveredCount(), 2u);  // the owner is mailed on each cancel
}

TEST_F(GateTest, ARobotsDialogBooksOnItsRobotAndNothingElse) {
  auto& g = gate();
  BookingRequest now = trip("", "a passer-by");
  now.mode = BookingMode::Now;
  now.robot = "cobot1";
  now.via_robot = "cobot1";
  BookingRequest elsewhere = now;
  elsewhere.robot = "cobot2";
  BookingRequest window = trip("", "a passer-by");
  window.via_robot = "cobot1";
  BookingRequest with_token = now;
  with_token.token = tokenOf("Alice", "alice-password");
  const auto replies = g.bookBatch({now, elsewhere, window, with_token}, kT0);
  EXPECT_EQ(replies[0].status, ReplyStatus::Success) << replies[0].reason;
  EXPECT_EQ(store_->getTask(replies[0].task_id)->task.owner_name, "a passer-by");
  EXPECT_EQ(replies[1].status, ReplyStatus::Unauthorized);
  EXPECT_EQ(replies[2].status, ReplyStatus::Unauthorized);
  EXPECT_EQ(replies[3].status, ReplyStatus::Invalid);
  EXPECT_EQ(replies[3].field, "token");
  const auto listed = g.query({.kind = QueryKind::Tasks, .via_robot = "cobot1"}, kT0);
  EXPECT_EQ(listed.status, ReplyStatus::Unauthorized);
  EXPECT_TRUE(listed.tasks.empty());
  EXPECT_EQ(g.query({.kind = QueryKind::Ping, .via_robot = "cobot1"}, kT0).status, ReplyStatus::Success);
  // What the passer-by said is bounded.
  const auto long_name = g.cancel({.robot = "cobot1", .requester = std::string(65, 'n'), .via_robot = "cobot1"}, kT0);
  EXPECT_EQ(long_name.status, ReplyStatus::Invalid);
  EXPECT_EQ(long_name.field, "requester");
  EXPECT_EQ(g.cancel({.robot = "cobot1", .requester = "Alice", .pin = std::string(13, '1'), .via_robot = "cobot1"}, kT0)
                .field,
            "pin");
  // Its cancel is the dialog policy's (name, by default), for its own robot's current task only.
  EXPECT_EQ(
      g.cancel({.task_id = replies[0].task_id, .requester = "a passer-by", .via_robot = "cobot1"}, kT0 + 1).status,
      ReplyStatus::Unauthorized);
}

TEST_F(GateTest, AUserSeesOthersTasksButNotTheirAddressesOrMessages) {
  auto& g = gate();
  const std::string alice = tokenOf("Alice", "alice-password");
  const std::string bob = tokenOf("Bob", "bob-password");
  const std::string root = tokenOf("Root", "root-password");
  g.bookBatch({trip(alice)}, kT0);
  const auto as_bob = g.query({.token = bob, .kind = QueryKind::Tasks}, kT0);
  ASSERT_EQ(as_bob.tasks.size(), 1u);
  EXPECT_EQ(as_bob.tasks[0].owner_name, "Alice");
  EXPECT_EQ(as_bob.tasks[0].owner_email, "");
  EXPECT_EQ(as_bob.tasks[0].message, "");
  EXPECT_EQ(g.query({.token = alice, .kind = QueryKind::Tasks}, kT0).tasks[0].owner_email, "Alice@example.org");
  EXPECT_EQ(g.query({.token = root, .kind = QueryKind::Tasks}, kT0).tasks[0].message, "private");
  EXPECT_EQ(g.query({.kind = QueryKind::Tasks}, kT0).status, ReplyStatus::Unauthorized);
  EXPECT_EQ(g.query({.kind = QueryKind::Ping}, kT0).status, ReplyStatus::Success);  // a ping needs no token
}

}  // namespace
}  // namespace cobot::accounts
