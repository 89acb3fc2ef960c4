// Request/reply over a pair of topics, correlated by (client_id, request_id). The server
// answers on the reply topic of the identity the request names in reply_to (topics.h): only
// that identity may read it on a secure bus, and the processes that share an identity each
// keep their own replies by client_id.
#pragma once

#include "common/dds/node.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace cobot::dds {

// A process-unique client id ("cobotctl-<host>-<pid>-<n>"): ids must never collide across
// processes, or one client would take another's replies.
std::string makeClientId(const std::string& prefix);

// The topics of one client's requests of one kind and of their replies, and the identity whose
// reply topic that is (sent with each request as reply_to).
struct RequestChannel {
  std::string request_topic;
  std::string reply_topic;
  std::string reply_to;
};

// An operator's set-pose requests to one robot and the robot's replies (read by every operator).
inline RequestChannel setPoseChannel(const std::string& robot) {
  return {topics::robot(robot, topics::kSetPoseRequest), topics::robot(robot, topics::kSetPoseReply), robot};
}

template <typename WireRequest, typename WireReply>
class RequestClient {
 public:
  RequestClient(Node& node, const RequestChannel& channel, std::string client_id)
      : client_id_(std::move(client_id)),
        reply_to_(channel.reply_to),
        writer_(node.writer<WireRequest>(channel.request_topic, qos::kRequest)),
        reader_(node.reader<WireReply>(channel.reply_topic, qos::kReply, [this](const WireReply& r) { onReply(r); })) {}

  const std::string& clientId() const { return client_id_; }

  // True once a server's request reader matched ours. Its reply writer for our identity comes
  // with our first request (and is transient-local, so that reply is not lost).
  bool waitForServer(std::chrono::milliseconds timeout) const { return writer_->waitForReaders(1, timeout); }

  // Sends the request (client_id and, when empty, request_id filled in) and waits for its
  // reply. nullopt when no reply came within `timeout`.
  //
  // The request is sent again, with the same id, while no reply has come: right after
  // discovery the server's reply writer may not have matched our reader yet, and a volatile
  // reply written then is lost. The server answers a repeated id with the reply it already
  // gave, so a repeat never books twice.
  std::optional<WireReply> call(WireRequest request, std::chrono::milliseconds timeout) {
    request.client_id(client_id_);
    if constexpr (requires { request.reply_to(reply_to_); }) request.reply_to(reply_to_);
    if (request.request_id().empty()) request.request_id(client_id_ + "-" + std::to_string(++counter_));
    const std::string id = request.request_id();
    {
      std::lock_guard lock(mutex_);
      waiting_[id];
    }
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    auto resend_after = std::chrono::milliseconds(250);
    std::unique_lock lock(mutex_);
    while (true) {
      lock.unlock();
      const bool sent = writer_->write(request);
      lock.lock();
      if (!sent) break;
      const auto wake = std::min(deadline, std::chrono::steady_clock::now() + resend_after);
      if (arrived_.wait_until(lock, wake, [&] { return waiting_[id].has_value(); })) break;
      if (std::chrono::steady_clock::now() >= deadline) break;
      resend_after = std::min(resend_after * 2, std::chrono::milliseconds(2000));
    }
    std::optional<WireReply> reply = waiting_[id];
    waiting_.erase(id);
    return reply;
  }

 private:
  void onReply(const WireReply& reply) {
    if (reply.client_id() != client_id_) return;
    {
      std::lock_guard lock(mutex_);
      auto it = waiting_.find(reply.request_id());
      if (it == waiting_.end() || it->second) return;  // late or duplicate
      it->second = reply;
    }
    arrived_.notify_all();
  }

  std::string client_id_;
  std::string reply_to_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::string, std::optional<WireReply>> waiting_;
  std::atomic<long> counter_{0};
  std::unique_ptr<Writer<WireRequest>> writer_;
  std::unique_ptr<Reader<WireReply>> reader_;
};

}  // namespace cobot::dds
