#include "server/notify/transport.h"

namespace cobot::notify {
namespace {

TlsMode parseTls(const ConfigNode& node) {
  const auto text = node.get<std::string>("tls", "off");
  if (text == "off") return TlsMode::Off;
  if (text == "try") return TlsMode::Try;
  if (text == "required") return TlsMode::Required;
  throw ConfigError(node.where("tls") + ": tls must be off, try or required, not '" + text + "'");
}

TimeMs positive(const ConfigNode& node, const std::string& key, TimeMs fallback) {
  const auto value = node.get<TimeMs>(key, fallback);
  if (value <= 0) throw ConfigError(node.where(key) + ": " + key + " must be positive");
  return value;
}

}  // namespace

NotifyOptions readNotifyOptions(const ConfigNode& node) {
  NotifyOptions o;
  o.from.name = node.get<std::string>("from_name", o.from.name);
  o.from.address = node.get<std::string>("from_address", o.from.address);
  if (!isDeliverableAddress(o.from.address))
    throw ConfigError(node.where("from_address") + ": from_address is not an email address: '" + o.from.address + "'");
  o.spool_dir = node.get<std::string>("spool_dir", o.spool_dir.string());
  const auto per_round = node.get<int>("max_per_round", static_cast<int>(o.max_per_round));
  if (per_round <= 0) throw ConfigError(node.where("max_per_round") + ": max_per_round must be positive");
  o.max_per_round = static_cast<std::size_t>(per_round);

  const ConfigNode smtp = node.child("smtp");
  o.smtp.url = smtp.get<std::string>("url", "");
  if (!o.smtp.url.empty() && o.smtp.url.rfind("smtp://", 0) != 0 && o.smtp.url.rfind("smtps://", 0) != 0)
    throw ConfigError(smtp.where("url") + ": url must start with smtp:// or smtps://");
  o.smtp.user = smtp.get<std::string>("user", "");
  o.smtp.password = smtp.get<std::string>("password", "");
  o.smtp.tls = parseTls(smtp);
  o.smtp.connect_timeout_ms = positive(smtp, "connect_timeout_ms", o.smtp.connect_timeout_ms);
  o.smtp.timeout_ms = positive(smtp, "timeout_ms", o.smtp.timeout_ms);

  const ConfigNode retry = node.child("retry");
  o.retry.initial = positive(retry, "initial_ms", o.retry.initial);
  o.retry.max = positive(retry, "max_ms", o.retry.max);
  o.retry.factor = retry.get<double>("factor", o.retry.factor);
  if (o.retry.factor < 1.0) throw ConfigError(retry.where("factor") + ": factor must be at least 1");
  if (o.retry.max < o.retry.initial) throw ConfigError(retry.where("max_ms") + ": max_ms must not be below initial_ms");
  return o;
}

std::unique_ptr<MailTransport> makeTransport(const NotifyOptions& options) {
  if (!options.smtp.url.empty()) return std::make_unique<SmtpTransport>(options.smtp);
  return std::make_unique<SpoolTransport>(options.spool_dir);
}

}  // namespace cobot::notify
