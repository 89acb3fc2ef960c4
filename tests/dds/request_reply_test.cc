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
#include <thread>

namespace cobot::dds {
namespace {

using namespace std::chrono_literals;

// The child: answers every booking request with SUCCESS, echoing the destination as the reason.
[[noreturn]] void runResponder() {
  Node node(defaultDdsOptions(), "responder");
  auto replies = node.writer<msg::BookingReply>(topics::kBookingReply, qos::kRequest);
  std::atomic<int> answered{0};
  auto requests = node.reader<msg::BookingRequest>(topics::kBookingRequest, qos::kRequest,
      [&](const msg::BookingRequest& wire) {
        const auto request = fromWire<BookingRequest>(wire);
        BookingReply reply;
        reply.client_id = request.client_id;
        reply.request_id = request.request_id;
        reply.status = ReplyStatus::Success;
        reply.reason = request.task.destination;
        reply.task_id = 1000 + answered++;
        reply.robot = "cobot1";
        replies->write(toWire<msg::BookingReply>(reply));
      });
  // The parent's other topics (cancel, query, session) need readers/writers too, for waitForServer.
  auto cancel_reader = node.reader<msg::CancelRequest>(topics::kCancelRequest, qos::kRequest, [](const auto&) {});
  auto cancel_writer = node.writer<msg::CancelReply>(topics::kCancelReply, qos::kRequest);
  auto query_reader = node.reader<msg::QueryRequest>(topics::kQueryRequest, qos::kRequest, [](const auto&) {});
  auto query_writer = node.writer<msg::QueryReply>(topics::kQueryReply, qos::kRequest);
  auto session_reader = node.reader<msg::SessionRequest>(topics::kSessionRequest, qos::kRequest, [](const auto&) {});
  auto session_writer = node.writer<msg::SessionReply>(topics::kSessionReply, qos::kRequest);
  for (int i = 0; i < 600; ++i) std::this_thread::sleep_for(50ms);  // killed by the parent
  _exit(0);
}

TEST(RequestReply, BookingExchangedBetweenTwoProcesses) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) runResponder();

  {
    Node node(defaultDdsOptions(), "requester");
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
