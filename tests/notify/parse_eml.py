"""Parses one RFC 5322 message file with Python's email package and prints what a mail reader
would show, as JSON: decoded headers, the decoded body, and every defect the parser found."""
import email
import email.header
import email.policy
import json
import sys

with open(sys.argv[1], "rb") as f:
    message = email.message_from_binary_file(f, policy=email.policy.default)

defects = [type(d).__name__ for d in message.defects]
headers = {}
for name in ("From", "To", "Subject", "Date", "Message-ID", "MIME-Version", "Content-Type",
             "Content-Transfer-Encoding", "X-RcptTo", "X-MailFrom"):
    value = message[name]
    if value is None:
        continue
    defects += [name + ": " + type(d).__name__ for d in value.defects]
    headers[name] = str(value)

# Python's modern parser keeps the space between adjacent encoded-words of a display name, which
# RFC 2047 section 6.2 says to drop; its legacy decoder follows the RFC.
def rfc2047(raw):
    return str(email.header.make_header(email.header.decode_header(raw))) if raw else ""

with open(sys.argv[1], "rb") as f:
    legacy = email.message_from_binary_file(f)

to = message["To"]
result = {
    "headers": headers,
    "to_name": to.addresses[0].display_name if to is not None and to.addresses else "",
    "to_address": to.addresses[0].addr_spec if to is not None and to.addresses else "",
    "charset": message.get_content_charset(),
    "content_type": message.get_content_type(),
    "to_decoded": rfc2047(legacy["To"]),
    "subject_decoded": rfc2047(legacy["Subject"]),
    "body": message.get_content(),
    "defects": defects,
}
json.dump(result, sys.stdout)
