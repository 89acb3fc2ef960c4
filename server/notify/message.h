// Email notices as RFC 5322 messages: the headers (From, To, Subject, Date, Message-ID) with
// non-ASCII names and subjects as RFC 2047 encoded-words, and a MIME text/plain UTF-8 body in
// quoted-printable, lines ending in CRLF. A notice always composes to the same bytes, so a
// retried delivery carries the same Message-ID.
#pragma once

#include "common/time.h"
#include "server/store/task_store.h"

#include <string>
#include <string_view>

namespace cobot::notify {

// Who the notices come from.
struct MailIdentity {
  std::string name = "CoBot Fleet";
  std::string address = "cobot@localhost";
};

// "Fri, 15 Jan 2027 08:00:00 +0000"
std::string formatRfc5322Date(TimeMs t);

// "<cobot-notice-12-1800000000000@localhost>": from the notice's id, creation time, and the
// domain of the sender's address.
std::string messageId(const store::Notice& notice, const MailIdentity& from);

// A bare address fit for an SMTP envelope and a To header: one '@', no spaces, controls or <>.
bool isDeliverableAddress(std::string_view address);

// The full message; Date is the notice's creation time.
std::string composeMessage(const store::Notice& notice, const MailIdentity& from);

}  // namespace cobot::notify
