// One DDS participant per process, created from the fleet's XML profiles, with typed writers
// and readers on it. Everything that touches Fast DDS entities directly lives here; the rest
// of the code uses Writer<T>, Reader<T> and the conversions in convert.h.
#pragma once

#include "common/dds/options.h"
#include "common/dds/types.h"
#include "common/dds/validate.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace cobot::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <typename T>
class Writer;
template <typename T>
class Reader;

class Node {
 public:
  // Loads the profiles file and creates the participant with `options.profile` on
  // `options.domain`. Throws DdsError naming the profile, file and domain on failure.
  Node(const DdsOptions& options, const std::string& name);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  int domain() const { return domain_; }
  // Who this participant is: its identity on a secure profile (the name its certificate and
  // permissions carry), else the --identity it was given, else empty. Replies to its requests
  // come on topics named after it (topics.h).
  const std::string& identity() const { return identity_; }
  fdds::DomainParticipant& participant() { return *participant_; }

  template <typename T>
  std::unique_ptr<Writer<T>> writer(const std::string& topic, const std::string& qos_profile);

  // Readers take every sample of their topic; callers keep the ones they want (a robot its
  // own, a client its replies). No content-filtered topics: Fast DDS 2.9 evaluates filters on
  // the writer's side, and that crashes the writer while filtered readers come and go
  // (eProsima/Fast-DDS#4878: seen here in the simulator when a robot process restarted).
  template <typename T>
  std::unique_ptr<Reader<T>> reader(const std::string& topic, const std::string& qos_profile,
                                    std::function<void(const T&)> on_sample);

  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);
  fdds::Publisher& publisher() { return *publisher_; }
  fdds::Subscriber& subscriber() { return *subscriber_; }

 private:
  int domain_;
  std::string identity_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

// Counts matched remote endpoints and lets callers wait for the first match: a write before a
// volatile reader matched is lost (FASTDDS.md).
class MatchWaiter {
 public:
  void update(int current_count);
  int count() const;
  bool waitFor(int at_least, std::chrono::milliseconds timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

template <typename T>
class Writer : private fdds::DataWriterListener {
 public:
  Writer(Node& node, const std::string& topic, const std::string& qos_profile) : node_(node) {
    auto* t = node.topic(topic, fdds::TypeSupport(new typename PubSubTypeOf<T>::type()));
    writer_ = node.publisher().create_datawriter_with_profile(t, qos_profile, this);
    if (!writer_) throw DdsError("cannot create writer on '" + topic + "' with QoS profile '" + qos_profile + "'");
  }
  ~Writer() override {
    writer_->set_listener(nullptr);
    node_.publisher().delete_datawriter(writer_);
  }
  // False if the sample could not be written (resources exhausted, timeout).
  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  bool waitForReaders(int at_least, std::chrono::milliseconds timeout) const {
    return matched_.waitFor(at_least, timeout);
  }
  int matchedReaders() const { return matched_.count(); }

 private:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched_.update(s.current_count);
  }
  Node& node_;
  fdds::DataWriter* writer_ = nullptr;
  MatchWaiter matched_;
};

// What readers of any type have in common: a place in one list of a node's readers.
class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
};

// Delivers every valid sample to `on_sample` on the middleware's thread; the callback must be
// quick (push into a queue). A sample that fails the boundary check (validate.h) is not
// delivered: it is counted (refused()), logged at a limited rate, and handed to onRefused()'s
// callback if one is set (to answer a request that cannot be taken). onWriterLost() reports the
// last delivered sample of a writer whose liveliness was lost or that went away (a killed
// robot), once.
template <typename T>
class Reader : public ReaderBase, private fdds::DataReaderListener {
 public:
  Reader(Node& node, const std::string& topic, const std::string& qos_profile, std::function<void(const T&)> on_sample)
      : node_(node), topic_(topic), on_sample_(std::move(on_sample)) {
    auto* t = node.topic(topic, fdds::TypeSupport(new typename PubSubTypeOf<T>::type()));
    reader_ = node.subscriber().create_datareader_with_profile(t, qos_profile, this);
    if (!reader_) throw DdsError("cannot create reader on '" + topic + "' with QoS profile '" + qos_profile + "'");
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    node_.subscriber().delete_datareader(reader_);
  }
  void onWriterLost(std::function<void(const T& last_sample)> callback) {
    std::lock_guard lock(mutex_);
    on_lost_ = std::move(callback);
  }
  // Set before samples may arrive (right after construction).
  void onRefused(std::function<void(const T& sample, const WireError& why)> callback) {
    std::lock_guard lock(take_mutex_);
    on_refused_ = std::move(callback);
  }
  std::uint64_t refused() const { return refused_.load(std::memory_order_relaxed); }
  bool waitForWriters(int at_least, std::chrono::milliseconds timeout) const {
    return matched_.waitFor(at_least, timeout);
  }
  int matchedWriters() const { return matched_.count(); }

 private:
  void on_data_available(fdds::DataReader* reader) override {
    // One sample per reader, refilled by every take: constructing a generated type registers
    // every TypeObject of its IDL files again (fastddsgen 2.3 with -typeobject), tens of
    // microseconds -- per sample, and a client hears every reply to every client.
    std::lock_guard taking(take_mutex_);
    T& sample = sample_;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        if (auto why = admit(sample, topic_, refused_)) {
          if (on_refused_) on_refused_(sample, *why);
          continue;
        }
        {
          std::lock_guard lock(mutex_);
          last_by_writer_[info.publication_handle] = sample;
        }
        on_sample_(sample);
      } else if (info.instance_state != fdds::ALIVE_INSTANCE_STATE) {
        reportLost(info.publication_handle);
      }
    }
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (s.not_alive_count_change > 0 || s.alive_count_change < 0) reportLost(s.last_publication_handle);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    matched_.update(s.current_count);
    if (s.current_count_change < 0) reportLost(s.last_publication_handle);
  }
  void reportLost(const fdds::InstanceHandle_t& writer) {
    std::function<void(const T&)> callback;
    T last;
    {
      std::lock_guard lock(mutex_);
      auto it = last_by_writer_.find(writer);
      if (it == last_by_writer_.end() || !on_lost_) return;
      last = it->second;
      last_by_writer_.erase(it);
      callback = on_lost_;
    }
    callback(last);
  }

  Node& node_;
  std::string topic_;
  fdds::DataReader* reader_ = nullptr;
  std::function<void(const T&)> on_sample_;
  std::mutex take_mutex_;
  T sample_;                                                    // under take_mutex_
  std::function<void(const T&, const WireError&)> on_refused_;  // under take_mutex_
  std::atomic<std::uint64_t> refused_{0};
  std::mutex mutex_;
  std::function<void(const T&)> on_lost_;
  std::map<fdds::InstanceHandle_t, T> last_by_writer_;
  MatchWaiter matched_;
};

template <typename T>
std::unique_ptr<Writer<T>> Node::writer(const std::string& topic, const std::string& qos_profile) {
  return std::make_unique<Writer<T>>(*this, topic, qos_profile);
}

template <typename T>
std::unique_ptr<Reader<T>> Node::reader(const std::string& topic, const std::string& qos_profile,
                                        std::function<void(const T&)> on_sample) {
  return std::make_unique<Reader<T>>(*this, topic, qos_profile, std::move(on_sample));
}

}  // namespace cobot::dds
