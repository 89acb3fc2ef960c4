// convert() pairs of the account exchanges (idl/Accounts.idl <-> common/accounts.h). From the
// wire, `identity` and `via_robot` stay empty: only the adapter sets them.
#include "common/dds/convert.h"

#include "common/dds/wire_enum.h"

namespace cobot::dds {

void convert(const SessionRequest& in, msg::SessionRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.op(static_cast<msg::SessionOp>(in.op));
  out.user(in.user);
  out.password(in.password);
  out.token(in.token);
}

void convert(const msg::SessionRequest& in, SessionRequest& out) {
  out = {};
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  // An unknown op is taken for a logout, which needs a valid token and changes nothing else.
  out.op = enumFromWire(in.op(), SessionOp::Logout, SessionOp::Logout);
  out.user = in.user();
  out.password = in.password();
  out.token = in.token();
}

void convert(const SessionReply& in, msg::SessionReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  out.field(in.field);
  out.token(in.token);
  out.user(in.user);
  out.administrator(in.administrator);
  out.expires_ms(in.expires);
}

void convert(const msg::SessionReply& in, SessionReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  out.field = in.field();
  out.token = in.token();
  out.user = in.user();
  out.administrator = in.administrator();
  out.expires = in.expires_ms();
}

void convert(const UserRequest& in, msg::UserRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.token(in.token);
  out.op(static_cast<msg::UserOp>(in.op));
  out.name(in.name);
  out.email(in.email);
  out.administrator(in.administrator);
  out.secret(in.secret);
}

void convert(const msg::UserRequest& in, UserRequest& out) {
  out = {};
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.token = in.token();
  // An unknown op becomes a role change of nobody, refused as invalid by the server.
  out.op = enumFromWire(in.op(), UserOp::Pin, UserOp::Role);
  out.name = in.name();
  out.email = in.email();
  out.administrator = in.administrator();
  out.secret = in.secret();
}

void convert(const UserReply& in, msg::UserReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  out.field(in.field);
}

void convert(const msg::UserReply& in, UserReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  out.field = in.field();
}

void convert(const AuditRequest& in, msg::AuditRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.token(in.token);
  out.since_ms(in.since);
}

void convert(const msg::AuditRequest& in, AuditRequest& out) {
  out = {};
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.token = in.token();
  out.since = in.since_ms();
}

void convert(const AuditReply& in, msg::AuditReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  out.entries().resize(in.entries.size());
  for (std::size_t i = 0; i < in.entries.size(); ++i) {
    const AuditEntry& e = in.entries[i];
    msg::AuditEntry& w = out.entries()[i];
    w.seq(e.seq);
    w.time_ms(e.time);
    w.kind(e.kind);
    w.who(e.who);
    w.identity(e.identity);
    w.robot(e.robot);
    w.detail(e.detail);
  }
  out.more(in.more);
}

void convert(const msg::AuditReply& in, AuditReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  out.entries.clear();
  for (const auto& w : in.entries())
    out.entries.push_back({w.seq(), w.time_ms(), w.kind(), w.who(), w.identity(), w.robot(), w.detail()});
  out.more = in.more();
}

}  // namespace cobot::dds
