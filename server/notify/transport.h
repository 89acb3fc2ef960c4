// How composed notices leave the server: over SMTP (libcurl) when a mail server is configured,
// else as .eml files in a spool folder, each written to a temporary name and renamed so a
// reader never sees half a message. Both behind MailTransport, which the dispatcher drives and
// tests can fake. Also the notify options and their loader.
#pragma once

#include "common/config.h"
#include "common/time.h"
#include "server/notify/message.h"
#include "server/store/task_store.h"

#include <filesystem>
#include <memory>
#include <string>

namespace cobot::notify {

struct OutgoingMail {
  std::string name;  // stable per notice ("notice-12-1800000000000"): the spool file's name
  std::string from_address;
  std::string to_address;
  std::string message;  // RFC 5322, CRLF line ends
};

enum class DeliveryStatus {
  Delivered,
  Rejected,     // this message was not accepted (bad recipient, disk full, ...): retry it later
  Unreachable,  // no mail server answered: retry everything later
};

struct DeliveryResult {
  DeliveryStatus status = DeliveryStatus::Delivered;
  std::string error;  // empty when delivered
};

class MailTransport {
 public:
  virtual ~MailTransport() = default;
  virtual DeliveryResult deliver(const OutgoingMail& mail) = 0;
};

// Writes `<folder>/<name>.eml` (the folder is created when missing); a retry of the same
// notice overwrites the same file.
class SpoolTransport final : public MailTransport {
 public:
  explicit SpoolTransport(std::filesystem::path folder) : folder_(std::move(folder)) {}
  DeliveryResult deliver(const OutgoingMail& mail) override;
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
};

enum class TlsMode { Off, Try, Required };  // STARTTLS: never, when offered, or insist

struct SmtpOptions {
  std::string url;   // "smtp://mail.example.org:587" or "smtps://..."; empty: spool instead
  std::string user;  // AUTH when not empty
  std::string password;
  TlsMode tls = TlsMode::Off;
  TimeMs connect_timeout_ms = 2000;  // bounds how long a down server holds up the caller
  TimeMs timeout_ms = 10000;         // the whole SMTP dialogue of one message
};

class SmtpTransport final : public MailTransport {
 public:
  explicit SmtpTransport(SmtpOptions options);
  DeliveryResult deliver(const OutgoingMail& mail) override;

 private:
  SmtpOptions options_;
};

struct NotifyOptions {
  MailIdentity from;
  SmtpOptions smtp;
  std::filesystem::path spool_dir = "notices";  // relative to the working directory
  store::Backoff retry;
  std::size_t max_per_round = 20;  // notices one dispatchDue() call attempts at most
};

// Reads a `notify` map:
//   from_name, from_address, spool_dir, max_per_round,
//   smtp: {url, user, password, tls: off|try|required, connect_timeout_ms, timeout_ms},
//   retry: {initial_ms, factor, max_ms}
// Throws ConfigError naming the key on a bad value; unknown keys are left to the root's finish().
NotifyOptions readNotifyOptions(const ConfigNode& node);

// SMTP when options.smtp.url is set, else the spool folder.
std::unique_ptr<MailTransport> makeTransport(const NotifyOptions& options);

}  // namespace cobot::notify
