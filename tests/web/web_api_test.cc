// The website's JSON API against real processes: a cobot-server and a cobot-web on the test's
// own DDS domain (loopback profile), driven over HTTP with cpp-httplib's client as a browser
// would (cookie, CSRF token). Every endpoint of the OpenAPI document and its documented
// errors; bad input (missing fields, wrong types, oversized bodies, garbage JSON) gets a 4xx
// naming the field, never a 500.
#include "tests/testing/accounts.h"
#include "tests/testing/process.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <regex>
#include <set>
#include <thread>

namespace cobot {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ChildProcess;
using testing::TempDir;

const testing::TestUser kAlice{"Alice Example", "alice@example.org", false, "alice-password-1"};
const testing::TestUser kBob{"Bob Example", "bob@example.org", false, "bob-password-12"};

// cobot-web's port, from its "serving http://127.0.0.1:PORT/" line; 0 if it never came.
int waitForPort(const ChildProcess& web, std::chrono::seconds limit) {
  const std::regex serving(R"(serving https?://127\.0\.0\.1:(\d+)/)");
  const auto give_up = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < give_up) {
    std::smatch m;
    const std::string out = web.output();
    if (std::regex_search(out, m, serving)) return std::stoi(m[1]);
    std::this_thread::sleep_for(50ms);
  }
  return 0;
}

struct Reply {
  int status = 0;
  json body;
  httplib::Headers headers;
};

// One browser: its cookie and CSRF token.
class Browser {
 public:
  explicit Browser(int port) : client_("127.0.0.1", port) {
    client_.set_read_timeout(20, 0);
    client_.set_connection_timeout(5, 0);
  }
  Reply send(const std::string& method, const std::string& path, const std::string& body = "",
             const std::string& type = "application/json", bool with_csrf = true) {
    httplib::Headers h;
    if (!cookie_.empty()) h.emplace("Cookie", cookie_);
    if (with_csrf && !csrf_.empty()) h.emplace("X-CSRF-Token", csrf_);
    httplib::Result r = method == "GET"      ? client_.Get(path, h)
                        : method == "DELETE" ? client_.Delete(path, h)
                                             : client_.Post(path, h, body, type);
    Reply out;
    if (!r) return out;
    out.status = r->status;
    out.headers = r->headers;
    out.body = json::parse(r->body, nullptr, false);
    return out;
  }
  Reply get(const std::string& path) { return send("GET", "/api/v1/" + path); }
  Reply post(const std::string& path, const json& body) { return send("POST", "/api/v1/" + path, body.dump()); }
  Reply del(const std::string& path) { return send("DELETE", "/api/v1/" + path); }
  Reply login(const std::string& user, const std::string& password) {
    Reply r = post("login", {{"user", user}, {"password", password}});
    if (r.status == 200) {
      const std::string set = r.headers.find("Set-Cookie")->second;
      cookie_ = set.substr(0, set.find(';'));
      csrf_ = r.body["csrf"];
    }
    return r;
  }
  void forgetCsrf() { csrf_.clear(); }
  void setCsrf(std::string c) { csrf_ = std::move(c); }
  const std::string& cookie() const { return cookie_; }
  void setCookie(std::string c) { cookie_ = std::move(c); }

 private:
  httplib::Client client_;
  std::string cookie_, csrf_;
};

std::string field(const Reply& r) { return r.body.contains("error") ? r.body["error"].value("field", "") : ""; }
std::string statusOf(const Reply& r) { return r.body.contains("error") ? r.body["error"].value("status", "") : ""; }

class WebApi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("web-api");
    accounts_ = new testing::TestAccounts(dir_->path() / "accounts", {kAlice, kBob});
    const std::string domain = std::to_string(testing::testDomain());
    std::vector<std::string> server_args{"--data-dir", (dir_->path() / "data").string(),
                                         "--domain",   domain,
                                         "--profile",  "loopback",
                                         "--robot",    "cobot1@lobby",
                                         "--robot",    "cobot2@elevator"};
    for (const auto& a : accounts_->serverArgs()) server_args.push_back(a);
    server_ = new ChildProcess(testing::binDir() / "cobot-server", server_args, dir_->path() / "server.log");
    web_ = new ChildProcess(
        testing::binDir() / "cobot-web",
        {"--port", "0", "--domain", domain, "--profile", "loopback", "--max-body", "16384", "--timeout", "3"},
        dir_->path() / "web.log");
    port_ = waitForPort(*web_, 20s);
    ASSERT_GT(port_, 0) << web_->output();
    // Until the server answers through the website (discovery).
    Browser probe(port_);
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    // Only "no server" (503) is waited out: discovery; any other answer ends the wait.
    int status = 503;
    while (std::chrono::steady_clock::now() < give_up && status == 503) {
      status = probe.login(testing::kTestAdmin.name, testing::kTestAdmin.password).status;
      if (status == 503) std::this_thread::sleep_for(200ms);
    }
    ASSERT_FALSE(probe.cookie().empty()) << web_->output() << server_->output();
  }
  static void TearDownTestSuite() {
    delete web_;
    delete server_;
    delete accounts_;
    delete dir_;
  }
  static Browser as(const testing::TestUser& u) {
    Browser b(port_);
    EXPECT_EQ(b.login(u.name, u.password).status, 200);
    return b;
  }
  static Browser admin() { return as(testing::kTestAdmin); }
  static json delivery(std::string to = "7405") {
    return {{"type", "DeliverObject"}, {"from", "kitchen"}, {"to", std::move(to)}, {"object", "coffee"}};
  }

  static TempDir* dir_;
  static testing::TestAccounts* accounts_;
  static ChildProcess* server_;
  static ChildProcess* web_;
  static int port_;
};
TempDir* WebApi::dir_ = nullptr;
testing::TestAccounts* WebApi::accounts_ = nullptr;
ChildProcess* WebApi::server_ = nullptr;
ChildProcess* WebApi::web_ = nullptr;
int WebApi::port_ = 0;

TEST_F(WebApi, ServesItsOpenApiDocumentNamingEveryEndpointTestedHere) {
  Browser b(port_);
  const Reply r = b.get("openapi.json");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body.value("openapi", "").substr(0, 2), "3.");
  std::set<std::string> documented;
  for (auto it = r.body["paths"].begin(); it != r.body["paths"].end(); ++it)
    for (auto op = it.value().begin(); op != it.value().end(); ++op) documented.insert(op.key() + " " + it.key());
  // The endpoints this file tests; a new endpoint must be documented and tested.
  const std::set<std::string> tested{"post /login",
                                     "post /logout",
                                     "get /me",
                                     "get /fleet",
                                     "get /places",
                                     "get /map",
                                     "get /map.svg",
                                     "get /tasks",
                                     "post /tasks",
                                     "delete /tasks/{id}",
                                     "get /users",
                                     "post /users",
                                     "delete /users/{name}",
                                     "post /users/{name}/role",
                                     "post /users/{name}/password",
                                     "get /audit",
                                     "get /robots",
                                     "get /schedule",
                                     "get /events",
                                     "get /openapi.json"};
  EXPECT_EQ(documented, tested);
}

TEST_F(WebApi, SignInSetsAnHttpOnlySameSiteCookieAndRefusesWhatIsWrong) {
  Browser b(port_);
  Reply r = b.post("login", {{"user", kAlice.name}, {"password", "not-her-password"}});
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(statusOf(r), "unauthorized");
  EXPECT_EQ(b.post("login", {{"password", "x"}}).status, 400);
  EXPECT_EQ(field(b.post("login", {{"password", "x"}})), "user");
  EXPECT_EQ(field(b.post("login", {{"user", 5}, {"password", "x"}})), "user");
  EXPECT_EQ(field(b.post("login", {{"user", "a"}, {"password", json::array()}})), "password");
  r = b.send("POST", "/api/v1/login", "{\"user\": ");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(field(r), "body");
  EXPECT_EQ(field(b.send("POST", "/api/v1/login", "[1,2]")), "body");
  r = b.send("POST", "/api/v1/login", "user=a&password=b", "application/x-www-form-urlencoded");
  EXPECT_EQ(r.status, 415);  // a cross-site form cannot sign anyone in
  EXPECT_EQ(field(r), "Content-Type");

  r = b.login(kAlice.name, kAlice.password);
  ASSERT_EQ(r.status, 200);
  const std::string set = r.headers.find("Set-Cookie")->second;
  EXPECT_NE(set.find("HttpOnly"), std::string::npos);
  EXPECT_NE(set.find("SameSite=Strict"), std::string::npos);
  EXPECT_EQ(r.body["user"], kAlice.name);
  EXPECT_EQ(r.body["administrator"], false);
  const Reply me = b.get("me");
  EXPECT_EQ(me.status, 200);
  EXPECT_EQ(me.body["user"], kAlice.name);
  EXPECT_EQ(me.body["csrf"], r.body["csrf"]);
}

TEST_F(WebApi, EverythingButTheMapNeedsASession) {
  Browser anonymous(port_);
  for (const char* path : {"me", "fleet", "tasks", "users", "audit", "robots", "schedule", "events"}) {
    const Reply r = anonymous.get(path);
    EXPECT_EQ(r.status, 401) << path;
    EXPECT_EQ(field(r), "session") << path;
  }
  EXPECT_EQ(anonymous.post("tasks", delivery()).status, 401);
  EXPECT_EQ(anonymous.del("tasks/1").status, 401);
  anonymous.setCookie("cobot_session=0123456789abcdef");
  EXPECT_EQ(anonymous.get("me").status, 401);
  EXPECT_EQ(anonymous.get("places").status, 200);
  EXPECT_EQ(anonymous.get("map").status, 200);
}

TEST_F(WebApi, EveryChangeNeedsTheSessionsCsrfToken) {
  Browser b = as(kAlice);
  b.forgetCsrf();
  Reply r = b.post("tasks", delivery());
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(field(r), "X-CSRF-Token");
  EXPECT_EQ(b.del("tasks/1").status, 403);
  EXPECT_EQ(b.post("logout", json::object()).status, 403);
  b.setCsrf(std::string(64, 'a'));
  EXPECT_EQ(b.post("tasks", delivery()).status, 403);
  // Another session's token is not this one's.
  Browser other = as(kBob);
  const std::string bobs = other.get("me").body["csrf"];
  b.setCsrf(bobs);
  EXPECT_EQ(b.post("tasks", delivery()).status, 403);
}

TEST_F(WebApi, BooksEveryTaskTypeAndListsThemAsTheOwners) {
  Browser b = as(kAlice);
  const std::vector<json> bookings{
      {{"type", "GoToLocation"}, {"to", "the meeting room"}},
      delivery("7412"),
      {{"type", "DeliverMessage"}, {"to", "7405"}, {"message", "Lunch at noon <b>sharp</b>"}},
      {{"type", "Telepresence"}, {"to", "7401"}, {"start", "+5m"}, {"end", "+50m"}},
      {{"type", "MultiObjectDeliver"},
       {"stops",
        {{{"action", "pickup"}, {"place", "kitchen"}, {"object", "cups"}},
         {{"action", "dropoff"}, {"place", "7405"}, {"object", "cups"}}}}}};
  std::set<long long> ids;
  for (const auto& booking : bookings) {
    const Reply r = b.post("tasks", booking);
    ASSERT_EQ(r.status, 201) << booking.dump() << " -> " << r.body.dump();
    EXPECT_GT(r.body["task_id"].get<long long>(), 0);
    EXPECT_FALSE(r.body["robot"].get<std::string>().empty());
    EXPECT_GT(r.body["planned_end"].get<long long>(), r.body["planned_start"].get<long long>());
    ids.insert(r.body["task_id"].get<long long>());
  }
  const Reply mine = b.get("tasks");
  ASSERT_EQ(mine.status, 200);
  std::set<long long> listed;
  for (const auto& t : mine.body["tasks"]) {
    EXPECT_EQ(t["owner"], kAlice.name);
    listed.insert(t["id"].get<long long>());
    if (t["type"] == "DeliverMessage") {
      EXPECT_EQ(t["message"], "Lunch at noon <b>sharp</b>");  // as typed: escaping is the page's
    }
  }
  for (long long id : ids) EXPECT_TRUE(listed.count(id)) << id;
  // Bob's list does not hold Alice's tasks.
  Browser bob = as(kBob);
  for (const auto& t : bob.get("tasks").body["tasks"]) EXPECT_NE(t["owner"], kAlice.name);
}

TEST_F(WebApi, NowAndAfterCurrentBookOnTheChosenRobot) {
  Browser b = as(kAlice);
  Reply r = b.post("tasks", {{"type", "GoToLocation"}, {"to", "7405"}, {"mode", "after_current"}, {"robot", "cobot2"}});
  ASSERT_EQ(r.status, 201) << r.body.dump();
  EXPECT_EQ(r.body["robot"], "cobot2");
  r = b.post("tasks", {{"type", "GoToLocation"}, {"to", "7405"}, {"mode", "now"}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(field(r), "robot");
  r = b.post("tasks", {{"type", "GoToLocation"}, {"to", "7405"}, {"mode", "soon"}});
  EXPECT_EQ(field(r), "mode");
  r = b.post("tasks", {{"type", "GoToLocation"}, {"to", "7405"}, {"mode", "now"}, {"robot", "cobot9"}});
  EXPECT_GE(r.status, 400);
  EXPECT_LT(r.status, 500) << r.body.dump();
}

TEST_F(WebApi, BadBookingsGetAClear4xxNamingTheField) {
  Browser b = as(kAlice);
  struct Case {
    json body;
    int status;
    std::string field;
  };
  const std::vector<Case> cases{
      {{{"to", "7405"}}, 400, "type"},
      {{{"type", "Fly"}, {"to", "7405"}}, 400, "type"},
      {{{"type", 3}, {"to", "7405"}}, 400, "type"},
      {{{"type", "GoToLocation"}, {"to", 7405}}, 400, "to"},
      {{{"type", "GoToLocation"}, {"to", "7405"}, {"priority", "high"}}, 400, "priority"},
      {{{"type", "GoToLocation"}, {"to", "7405"}, {"start", true}}, 400, "start"},
      {{{"type", "GoToLocation"}, {"to", "7405"}, {"end", "tomorrowish"}}, 400, "end"},
      {{{"type", "MultiObjectDeliver"}, {"stops", "kitchen"}}, 400, "stops"},
      {{{"type", "MultiObjectDeliver"}, {"stops", {{{"action", "juggle"}, {"place", "7405"}}}}},
       400,
       "stops[0].action"},
      {{{"type", "MultiObjectDeliver"}, {"stops", {json(1)}}}, 400, "stops[0]"},
      // What the values mean is the server's validation, passed through.
      {{{"type", "GoToLocation"}, {"to", "Room 9999"}}, 422, "to"},
      {{{"type", "GoToLocation"}}, 422, "to"},
      {{{"type", "DeliverObject"}, {"from", "kitchen"}, {"to", "7405"}}, 422, "object"},
      {{{"type", "GoToLocation"}, {"to", "7405"}, {"start", "+1h"}, {"end", "+30m"}}, 422, ""},
      {{{"type", "GoToLocation"}, {"to", "7405"}, {"priority", 99}}, 422, "priority"},
      {{{"type", "GoToLocation"}, {"to", "7405"}, {"owner", kBob.name}}, 403, ""},
  };
  for (const auto& c : cases) {
    const Reply r = b.post("tasks", c.body);
    EXPECT_EQ(r.status, c.status) << c.body.dump() << " -> " << r.body.dump();
    if (!c.field.empty()) {
      EXPECT_EQ(field(r), c.field) << c.body.dump() << " -> " << r.body.dump();
    }
    EXPECT_FALSE(r.body["error"].value("reason", "").empty()) << c.body.dump();
  }
  Reply r = b.send("POST", "/api/v1/tasks", "{\"type\": \"GoToLocation\", ");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(field(r), "body");
  r = b.send("POST", "/api/v1/tasks", "");
  EXPECT_EQ(r.status, 400);
  r = b.send("POST", "/api/v1/tasks", "\"a string\"");
  EXPECT_EQ(field(r), "body");
  r = b.send("POST", "/api/v1/tasks",
             json{{"type", "DeliverMessage"}, {"to", "7405"}, {"message", std::string(20000, 'x')}}.dump());
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(statusOf(r), "too_large");
  r = b.send("POST", "/api/v1/tasks", "\xff\xfe{}");
  EXPECT_EQ(r.status, 400);
}

TEST_F(WebApi, AnInfeasibleBookingIs409WithTheServersOfferOrWhyNone) {
  Browser b = as(kAlice);
  // Far more work in a ten-minute window than two robots can do.
  Reply r;
  for (int i = 0; i < 40; ++i) {
    r = b.post("tasks", {{"type", "DeliverObject"},
                         {"from", "kitchen"},
                         {"to", i % 2 ? "7441" : "7401"},
                         {"object", "box"},
                         {"start", "+20m"},
                         {"end", "+30m"}});
    if (r.status != 201) break;
  }
  ASSERT_EQ(r.status, 409) << r.body.dump();
  EXPECT_EQ(statusOf(r), "infeasible");
  const json& e = r.body["error"];
  EXPECT_TRUE(e.contains("earliest_fit"));
  EXPECT_TRUE(e["earliest_fit"].get<long long>() > 0 || !e["no_fit_reason"].get<std::string>().empty()) << e.dump();
  if (e["earliest_fit"].get<long long>() > 0) {
    // The offer fits: booking it succeeds.
    const long long start = e["earliest_fit"];
    r = b.post("tasks", {{"type", "DeliverObject"},
                         {"from", "kitchen"},
                         {"to", "7401"},
                         {"object", "box"},
                         {"start", start},
                         {"end", start + 10 * 60 * 1000}});
    EXPECT_EQ(r.status, 201) << r.body.dump();
  }
}

TEST_F(WebApi, OwnersAndAdministratorsCancelOthersAreRefused) {
  Browser alice = as(kAlice), bob = as(kBob), boss = admin();
  const long long first = alice.post("tasks", delivery()).body["task_id"];
  Reply r = bob.del("tasks/" + std::to_string(first));
  EXPECT_EQ(r.status, 403) << r.body.dump();
  EXPECT_EQ(statusOf(r), "unauthorized");
  r = alice.del("tasks/" + std::to_string(first));
  EXPECT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(r.body["owner"], kAlice.name);
  const long long second = alice.post("tasks", delivery()).body["task_id"];
  EXPECT_EQ(boss.del("tasks/" + std::to_string(second)).status, 200);
  r = alice.del("tasks/" + std::to_string(second));
  EXPECT_EQ(r.status, 422) << r.body.dump();  // already cancelled
  EXPECT_EQ(alice.del("tasks/987654").status, 404);
  r = alice.del("tasks/first");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(field(r), "id");
  EXPECT_EQ(alice.del("tasks/-3").status, 400);
}

TEST_F(WebApi, AllTasksUsersAndTheAuditLogAreForAdministrators) {
  Browser alice = as(kAlice), boss = admin();
  alice.post("tasks", delivery());
  Reply r = alice.get("tasks?scope=all");
  EXPECT_EQ(r.status, 403);
  EXPECT_EQ(field(r), "scope");
  EXPECT_EQ(field(alice.get("tasks?scope=everything")), "scope");
  r = boss.get("tasks?scope=all");
  ASSERT_EQ(r.status, 200);
  std::set<std::string> owners;
  for (const auto& t : r.body["tasks"]) owners.insert(t["owner"]);
  EXPECT_TRUE(owners.count(kAlice.name));
  r = boss.get("tasks?scope=all&status=completed-ish");
  EXPECT_EQ(r.status, 422);
  EXPECT_EQ(boss.get("tasks?scope=all&status=scheduled").status, 200);
  EXPECT_EQ(alice.get("users").status, 403);
  EXPECT_EQ(alice.get("audit").status, 403);
  r = boss.get("users");
  ASSERT_EQ(r.status, 200);
  EXPECT_GE(r.body["users"].size(), 3u);
  r = boss.get("audit");
  ASSERT_EQ(r.status, 200);
  bool failed_login = false;
  for (const auto& e : r.body["entries"]) failed_login = failed_login || e["kind"] == "login-failed";
  EXPECT_TRUE(failed_login) << r.body.dump();
  EXPECT_EQ(field(boss.get("audit?since=yesterdayish")), "since");
}

TEST_F(WebApi, AdministratorsAddChangeAndRemoveUsers) {
  Browser boss = admin(), alice = as(kAlice);
  const std::string carol = "Carol Example";
  const std::string path = "users/Carol%20Example";
  Reply r = alice.post("users", {{"name", carol}, {"email", "carol@example.org"}, {"password", "carol-password"}});
  EXPECT_EQ(r.status, 403) << r.body.dump();
  r = boss.post("users", {{"name", carol}, {"email", "carol@example.org"}, {"password", "carol-password"}});
  ASSERT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(field(boss.post("users", {{"name", carol}, {"email", "x@example.org"}})), "password");
  EXPECT_EQ(field(boss.post(
                "users",
                {{"name", "Dave"}, {"email", "d@example.org"}, {"password", "long-enough"}, {"administrator", "yes"}})),
            "administrator");
  r = boss.post("users", {{"name", "Dave"}, {"email", "d@example.org"}, {"password", "short"}});
  EXPECT_EQ(r.status, 422) << r.body.dump();
  EXPECT_EQ(field(r), "password");
  EXPECT_EQ(field(boss.post(path + "/role", {{"role", "king"}})), "role");
  EXPECT_EQ(boss.post(path + "/role", {{"role", "administrator"}}).status, 200);
  Browser c(port_);
  EXPECT_EQ(c.login(carol, "carol-password").status, 200);
  EXPECT_EQ(c.get("me").body["administrator"], true);
  EXPECT_EQ(boss.post(path + "/password", {{"password", "carols-new-password"}}).status, 200);
  EXPECT_EQ(Browser(port_).login(carol, "carol-password").status, 401);
  EXPECT_EQ(Browser(port_).login(carol, "carols-new-password").status, 200);
  EXPECT_EQ(alice.post(path + "/role", {{"role", "user"}}).status, 403);
  EXPECT_EQ(boss.del(path).status, 200);
  r = boss.del(path);
  EXPECT_GE(r.status, 400);
  EXPECT_LT(r.status, 500);
  EXPECT_EQ(Browser(port_).login(carol, "carols-new-password").status, 401);
}

TEST_F(WebApi, TheFleetItsPlacesMapRobotsAndSchedules) {
  Browser b = as(kAlice);
  Reply r = b.get("fleet");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body["server"], true);
  EXPECT_EQ(r.body["robots"], json({"cobot1", "cobot2"}));
  r = b.get("places");
  ASSERT_EQ(r.status, 200);
  bool meeting = false;
  for (const auto& p : r.body["places"])
    for (const auto& a : p["aliases"]) meeting = meeting || a == "the meeting room";
  EXPECT_TRUE(meeting);
  r = b.get("map");
  ASSERT_EQ(r.status, 200);
  EXPECT_GT(r.body["frame"]["width"].get<double>(), 0);
  const auto svg = httplib::Client("127.0.0.1", port_).Get("/api/v1/map.svg");
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200);
  EXPECT_NE(svg->body.find("<svg"), std::string::npos);
  EXPECT_EQ(b.get("robots").status, 200);  // no robot processes here: no statuses, but the fleet's names
  EXPECT_EQ(b.get("robots").body["fleet"].size(), 2u);
  b.post("tasks", delivery());
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  do {
    r = b.get("schedule");
  } while (r.body["schedules"].empty() && std::chrono::steady_clock::now() < give_up);
  ASSERT_EQ(r.status, 200);
  ASSERT_FALSE(r.body["schedules"].empty());
  EXPECT_FALSE(r.body["schedules"][0]["tasks"].empty());
  EXPECT_EQ(b.get("schedule?robot=cobot1").status, 200);
  r = b.get("schedule?robot=nobody");
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(field(r), "robot");
  EXPECT_EQ(b.get("nothing-here").status, 404);
}

TEST_F(WebApi, TheLiveStreamStartsWithASnapshotAndTellsOfABooking) {
  Browser b = as(kAlice);
  httplib::Client stream("127.0.0.1", port_);
  stream.set_read_timeout(10, 0);
  std::string received;
  std::atomic<bool> booked{false};
  std::thread booker([&] {
    std::this_thread::sleep_for(500ms);
    booked = b.post("tasks", delivery()).status == 201;
  });
  const auto r = stream.Get("/api/v1/events", {{"Cookie", b.cookie()}}, [&](const char* data, std::size_t n) {
    received.append(data, n);
    return received.find("event: task") == std::string::npos;  // until the booking's event came
  });
  booker.join();
  EXPECT_TRUE(booked);
  EXPECT_NE(received.find("event: snapshot"), std::string::npos) << received.substr(0, 300);
  EXPECT_NE(received.find("event: task"), std::string::npos) << received.substr(0, 300);
  EXPECT_NE(received.find("\"change\":\"booked\""), std::string::npos);
}

TEST_F(WebApi, SignOutEndsTheSessionAndRevokesTheToken) {
  Browser b = as(kBob);
  const std::string cookie = b.cookie();
  Reply r = b.post("logout", json::object());
  ASSERT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(r.body["revoked"], true);
  Browser replay(port_);
  replay.setCookie(cookie);
  EXPECT_EQ(replay.get("me").status, 401);
  EXPECT_EQ(replay.get("tasks").status, 401);
}

// HTTPS with a certificate and key (openssl makes a self-signed pair here): the same API, and
// the session cookie is Secure.
TEST_F(WebApi, ServesHttpsWhenGivenACertificateAndKey) {
  const auto cert = dir_->path() / "site.pem", key = dir_->path() / "site.key";
  const std::string make =
      "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 -subj /CN=127.0.0.1 -keyout " +
      key.string() + " -out " + cert.string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(make.c_str()), 0);
  ChildProcess secure(testing::binDir() / "cobot-web",
                      {"--port", "0", "--domain", std::to_string(testing::testDomain()), "--profile", "loopback",
                       "--cert", cert.string(), "--key", key.string()},
                      dir_->path() / "web-https.log");
  const std::regex serving(R"(serving https://127\.0\.0\.1:(\d+)/)");
  int port = 0;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (port == 0 && std::chrono::steady_clock::now() < give_up) {
    std::smatch m;
    const std::string out = secure.output();
    if (std::regex_search(out, m, serving))
      port = std::stoi(m[1]);
    else
      std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(port, 0) << secure.output();
  httplib::SSLClient client("127.0.0.1", port);
  client.enable_server_certificate_verification(false);  // self-signed, made above
  client.set_read_timeout(20, 0);
  auto doc = client.Get("/api/v1/openapi.json");
  ASSERT_TRUE(doc) << httplib::to_string(doc.error());
  EXPECT_EQ(doc->status, 200);
  int status = 0;
  std::string cookie, body;
  // Only "no server" is waited out (its new participant discovers the server first).
  for (int i = 0; i < 100 && (status == 0 || status == 503); ++i) {
    auto login = client.Post("/api/v1/login", json{{"user", kAlice.name}, {"password", kAlice.password}}.dump(),
                             "application/json");
    if (login) {
      status = login->status;
      body = login->body;
      cookie = login->get_header_value("Set-Cookie");
    }
    if (status == 0 || status == 503) std::this_thread::sleep_for(200ms);
  }
  ASSERT_EQ(status, 200) << body;
  EXPECT_NE(cookie.find("; Secure"), std::string::npos) << cookie;
  // Plain HTTP to the HTTPS port gets nothing.
  httplib::Client plain("127.0.0.1", port);
  plain.set_read_timeout(3, 0);
  auto r = plain.Get("/api/v1/openapi.json");
  EXPECT_TRUE(!r || r->status != 200);
}

// Last (tests run in their order here): without a server on the bus the website says so, a 503
// naming no field within its timeout, never a hang or a 500; /fleet tells the pages.
TEST_F(WebApi, WhenTheServerIsGoneItSaysSo) {
  Browser b = as(kAlice);
  delete server_;
  server_ = nullptr;
  const auto start = std::chrono::steady_clock::now();
  const Reply r = b.post("tasks", delivery());
  EXPECT_EQ(r.status, 503) << r.body.dump();
  EXPECT_EQ(statusOf(r), "no_server");
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s);
  EXPECT_EQ(Browser(port_).post("login", {{"user", kAlice.name}, {"password", kAlice.password}}).status, 503);
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while (b.get("fleet").body["server"] == true && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(200ms);
  EXPECT_EQ(b.get("fleet").body["server"], false);
}

}  // namespace
}  // namespace cobot
