#include "common/dds/node.h"

#include "BookingTypeObject.h"
#include "CommonTypeObject.h"
#include "DialogTypeObject.h"
#include "FleetTypeObject.h"
#include "SimTypeObject.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "common/dds/request_reply.h"
#include "common/dds/topics.h"

#include <unistd.h>

#include <filesystem>
#include <set>

namespace cobot::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

// Profiles and TypeObjects are process-wide in Fast DDS: load and register them once.
void loadOnce(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  static bool types_registered = false;
  std::lock_guard lock(mutex);
  if (!types_registered) {
    // TypeObjects let tools and discovery servers see the types.
    ::registerCommonTypes();
    ::registerBookingTypes();
    ::registerFleetTypes();
    ::registerDialogTypes();
    ::registerSimTypes();
    types_registered = true;
  }
  if (loaded.count(file)) return;
  if (!std::filesystem::exists(file)) throw DdsError("DDS profiles file not found: " + file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw DdsError("cannot load DDS profiles from " + file);
  loaded.insert(file);
}

bool hasProperty(const fdds::DomainParticipantQos& qos, const std::string& name) {
  for (const auto& p : qos.properties().properties()) {
    if (p.name() == name) return true;
  }
  return false;
}

// A secure profile names the DDS Security plugins; the files they need are the process's own
// (its identity's certificate, key and permissions), so they come from the options.
void addSecurityFiles(fdds::DomainParticipantQos& qos, const DdsOptions& options) {
  if (options.keys_dir.empty())
    throw DdsError("DDS profile '" + options.profile +
                   "' is secure: give the fleet's keys folder (--keys DIR or $COBOT_KEYS; deploy/cobot-keys makes it)");
  if (options.identity.empty())
    throw DdsError("DDS profile '" + options.profile +
                   "' is secure: give the identity to run as (--identity NAME or $COBOT_IDENTITY)");
  namespace fs = std::filesystem;
  const fs::path keys = fs::absolute(options.keys_dir);
  const fs::path mine = keys / "identities" / options.identity;
  const std::pair<const char*, fs::path> files[] = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", keys / "ca" / "identity_ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", mine / "cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", mine / "key.pem"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", keys / "ca" / "permissions_ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", keys / "governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", mine / "permissions.p7s"},
  };
  for (const auto& [property, file] : files) {
    if (!fs::exists(file))
      throw DdsError("identity '" + options.identity + "' in keys folder " + keys.string() + ": missing " +
                     file.string() + " (make it with deploy/cobot-keys)");
    qos.properties().properties().emplace_back(property, "file://" + file.string());
  }
}

}  // namespace

Node::Node(const DdsOptions& options, const std::string& name) : domain_(options.domain), identity_(options.identity) {
  if (options.domain < 0 || options.domain > 232)
    throw DdsError("DDS domain id must be 0..232, got " + std::to_string(options.domain));
  const std::string file = options.profiles_file.empty() ? defaultProfilesFile() : options.profiles_file;
  loadOnce(file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("no participant profile '" + options.profile + "' in " + file + " (known: " + shippedProfileList() +
                   ")");
  if (!identity_.empty() && !topics::validTopicPart(identity_))
    throw DdsError("identity '" + identity_ + "' is not a valid name (1-64 letters, digits, '_', '.', '-')");
  if (hasProperty(qos, "dds.sec.auth.plugin")) addSecurityFiles(qos, options);
  qos.name(name);
  // Leave data_on_readers out of the mask: a participant listener on it swallows the readers'
  // on_data_available (FASTDDS.md). No participant listener at all here.
  participant_ = factory->create_participant(options.domain, qos);
  if (!participant_)
    throw DdsError("cannot create DDS participant '" + name + "' on domain " + std::to_string(options.domain) +
                   " with profile '" + options.profile + "'" +
                   (options.keys_dir.empty()
                        ? std::string()
                        : " (identity '" + options.identity +
                              "': are its certificate, key and permissions valid and signed by this fleet's CAs?)"));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
}

Node::~Node() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Node::topic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  // No TypeObject in our endpoints' discovery data: a peer that receives one builds a dynamic
  // type from it on a discovery thread, which raced with the generated code registering its
  // TypeObjects on the main thread (every generated constructor does) and crashed cobot-server
  // and cobotctl now and then (SIGSEGV in TypeObjectFactory). Nothing here needs remote
  // TypeObjects: types match by name (the project uses no content filters, FASTDDS.md).
  type->auto_fill_type_object(false);
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK &&
      !participant_->find_type(type.get_type_name()).get())
    throw DdsError("cannot register DDS type " + type.get_type_name());
  auto* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create DDS topic '" + name + "'");
  topics_[name] = t;
  return t;
}

void MatchWaiter::update(int current_count) {
  {
    std::lock_guard lock(mutex_);
    count_ = current_count;
  }
  changed_.notify_all();
}

int MatchWaiter::count() const {
  std::lock_guard lock(mutex_);
  return count_;
}

bool MatchWaiter::waitFor(int at_least, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return count_ >= at_least; });
}

std::string makeClientId(const std::string& prefix) {
  static std::atomic<int> counter{0};
  char host[64] = "host";
  gethostname(host, sizeof host - 1);
  return prefix + "-" + host + "-" + std::to_string(getpid()) + "-" + std::to_string(++counter);
}

}  // namespace cobot::dds
