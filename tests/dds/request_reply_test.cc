// Two real processes exchange a booking request and its reply over DDS on this test's private
// domain (COBOT_DOMAIN): the child answers, the parent books through FleetClient.
#include "common/dds/convert.h"
#include "common/dds/fleet_client.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

namespace cobot::dds {
namespace {

using namespace std::chrono_literals;

// The child: answers every booking request with SUCCESS, echoing the destination as the reason,
// on the reply topic of the identity the request names; like the server, it makes that writer
// on its own thread when the identity's first request comes (not in the middleware's callback).
[[noreturn]] void runResponder() {
  Node node(defaultDdsOptions(), "responder");
  std::mutex mutex;
  std::deque<msg::BookingRequest> waiting;
  auto requests = node.reader<msg::BookingRequest>(topics::request(topics::kBooking), qos::kRequest,
                                                   [&](const msg::BookingRequest& wire) {
                                                     std::lock_guard lock(mutex);
                                                     waiting.push_back(wire);
                                                   });
  // The parent's other request topics (cancel, query, session) need readers too, for waitForServer.
  auto cancel_reader =
      node.reader<msg::CancelRequest>(topics::request(topics::kCancel), qos::kRequest, [](const auto&) {});
  auto query_reader =
      node.reader<msg::QueryRequest>(topics::request(topics::kQuery), qos::kRequest, [](const auto&) {});
  auto session_reader =
      node.reader<msg::SessionRequest>(topics::request(topics::kSession), qos::kRequest, [](const auto&) {});
  std::map<std::string, std::unique_ptr<Writer<msg::BookingReply>>> replies;
  int answered = 0;
  for (int i = 0; i < 6000; ++i) {  // killed by the parent
    std::deque<msg::BookingRequest> batch;
    {
      std::lock_guard lock(mutex);
      batch.swap(waiting);
    }
    for (const auto& wire : batch) {
      auto& writer = replies[wire.reply_to()];
      if (!writer)
        writer = node.writer<msg::BookingReply>(topics::reply(topics::kBooking, wire.reply_to()), qos::kReply);
      const auto request = fromWire<BookingRequest>(wire);
      BookingReply reply;
      reply.client_id = request.client_id;
      reply.request_id = request.request_id;
      reply.status = ReplyStatus::Success;
      reply.reason = request.task.destination;
      reply.task_id = 1000 + answered++;
      reply.robot = "cobot1";
      writer->write(toWire<msg::BookingReply>(reply));
    }
    std::this_thread::sleep_for(5ms);
  }
  _exit(0);
}

TEST(RequestReply, BookingExchangedBetweenTwoProcesses) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) runResponder();

  {
    DdsOptions options = defaultDdsOptions();
    options.identity = "tester";  // replies come on cobot/booking/reply/tester
    Node node(options, "requester");
    FleetClient client(node, "test");
    ASSERT_TRUE(client.waitForServer(20s)) << "responder not discovered on domain " << node.domain();
    for (int i = 0; i < 20; ++i) {
      BookingRequest request;
      request.task.destination = "74" + std::to_string(10 + i);
      auto reply = client.book(request, 10s);
      ASSERT_TRUE(reply) << "no reply to request " << i;
      EXPECT_EQ(reply->status, ReplyStatus::Success);
      EXPECT_EQ(reply->reason, request.task.destination);  // this request's reply, not another's
      EXPECT_EQ(reply->task_id, 1000 + i);
      EXPECT_EQ(reply->client_id, client.clientId());
    }
  }
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
}

TEST(RequestReply, NoServerMeansNoReplyWithinTheTimeout) {
  DdsOptions options = defaultDdsOptions();
  options.domain = (options.domain + 100) % 200 + 1;  // a domain nobody serves
  Node node(options, "lonely");
  FleetClient client(node, "test");
  EXPECT_FALSE(client.waitForServer(300ms));
  EXPECT_FALSE(client.book(BookingRequest{}, 300ms));
}

}  // namespace
}  // namespace cobot::dds
