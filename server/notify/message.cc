#include "server/notify/message.h"

#include <algorithm>
#include <array>
#include <ctime>

namespace cobot::notify {
namespace {

constexpr std::size_t kMaxLine = 76;  // RFC 2045 for quoted-printable lines
// 39 bytes are 52 base64 chars, a 64-char encoded-word: with "Subject: " within 78 columns.
constexpr std::size_t kMaxEncodedWordBytes = 39;

bool isAscii(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

// Header values come partly from users (names, task text): no CR or LF may end a header early.
std::string headerSafe(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t group = 0;
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    for (std::size_t k = 0; k < 3; ++k) group = (group << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out.push_back(k <= n ? kDigits[(group >> (18 - 6 * k)) & 0x3f] : '=');
  }
  return out;
}

// RFC 2047 encoded-words, each of at most 39 bytes of text cut at UTF-8 character boundaries,
// joined by folding whitespace (which decoders drop between encoded-words).
std::string encodedWords(std::string_view text) {
  std::string out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = std::min(text.size(), begin + kMaxEncodedWordBytes);
    while (end < text.size() && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
    if (!out.empty()) out += "\r\n ";
    out += "=?UTF-8?B?" + base64(text.substr(begin, end - begin)) + "?=";
    begin = end;
  }
  return out;
}

// An ASCII unstructured value folded at spaces so that lines stay near 78 characters.
std::string foldAscii(std::string_view text, std::size_t first_line_used) {
  std::string out;
  std::size_t line = first_line_used;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find(' ', begin + 1);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view word = text.substr(begin, end - begin);  // starts with its space
    if (line + word.size() > 78 && !out.empty() && word.front() == ' ') {
      out += "\r\n";
      line = 0;
    }
    out += word;
    line += word.size();
    if (end == text.size()) break;
    begin = end;
  }
  return out;
}

std::string unstructured(std::string_view name, std::string_view value) {
  const std::string safe = headerSafe(value);
  return std::string(name) + ": " + (isAscii(safe) ? foldAscii(safe, name.size() + 2) : encodedWords(safe)) + "\r\n";
}

// A display name as an RFC 5322 phrase: an atom sequence, a quoted-string, or encoded-words.
std::string phrase(std::string_view name) {
  const std::string safe = headerSafe(name);
  if (!isAscii(safe)) return encodedWords(safe);
  if (safe.find_first_of("()<>[]:;@\\,.\"") == std::string::npos) return safe;
  std::string quoted = "\"";
  for (char c : safe) {
    if (c == '"' || c == '\\') quoted.push_back('\\');
    quoted.push_back(c);
  }
  return quoted + "\"";
}

// `used`: the columns the header name already takes on the first line.
std::string mailbox(std::string_view name, std::string_view address, std::size_t used) {
  const std::string angle = "<" + std::string(address) + ">";
  if (name.empty()) return angle;
  const std::string words = phrase(name);
  const auto last_break = words.rfind("\r\n");
  const std::size_t last_line = last_break == std::string::npos ? used + words.size() : words.size() - last_break - 2;
  return words + (last_line + 1 + angle.size() > 78 ? "\r\n " : " ") + angle;
}

std::string quotedPrintable(std::string_view text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t used = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      const bool last = i + 1 == line.size();
      const bool literal = (c >= 33 && c <= 126 && c != '=') || ((c == ' ' || c == '\t') && !last);
      const std::string piece =
          literal ? std::string(1, static_cast<char>(c)) : std::string{'=', kHex[c >> 4], kHex[c & 0xF]};
      // A soft break keeps room for the '=' that ends the broken line.
      if (used + piece.size() > kMaxLine - (last ? 0 : 1)) {
        out += "=\r\n";
        used = 0;
      }
      out += piece;
      used += piece.size();
    }
    if (end == text.size()) break;
    out += "\r\n";
    begin = end + 1;
  }
  return out;
}

std::string_view domainOf(std::string_view address) {
  const auto at = address.rfind('@');
  return at == std::string_view::npos || at + 1 == address.size() ? "localhost" : address.substr(at + 1);
}

}  // namespace

std::string formatRfc5322Date(TimeMs t) {
  static constexpr std::array<const char*, 7> kDays = {"Sun", "Mon", "Tue", "Wed", "Thu", "Fri", "Sat"};
  static constexpr std::array<const char*, 12> kMonths = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                                          "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  const std::time_t seconds = static_cast<std::time_t>(t / 1000 - (t % 1000 < 0 ? 1 : 0));
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[64];
  std::snprintf(text, sizeof text, "%s, %02d %s %04d %02d:%02d:%02d +0000", kDays[tm.tm_wday], tm.tm_mday,
                kMonths[tm.tm_mon], tm.tm_year + 1900, tm.tm_hour, tm.tm_min, tm.tm_sec);
  return text;
}

std::string messageId(const store::Notice& notice, const MailIdentity& from) {
  return "<cobot-notice-" + std::to_string(notice.id) + "-" + std::to_string(notice.created) + "@" +
         std::string(domainOf(from.address)) + ">";
}

bool isDeliverableAddress(std::string_view address) {
  const auto at = address.find('@');
  if (at == std::string_view::npos || at == 0 || at + 1 == address.size() ||
      address.find('@', at + 1) != std::string_view::npos)
    return false;
  return std::none_of(address.begin(), address.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c <= 0x20 || c == 0x7f || c == '<' || c == '>' || c == '(' || c == ')' || c == ',' || c == ';' || c == '"' ||
           c == '\\';
  });
}

std::string composeMessage(const store::Notice& notice, const MailIdentity& from) {
  std::string message;
  message += "From: " + mailbox(from.name, from.address, 6) + "\r\n";
  message += "To: " + mailbox(notice.to_name, notice.to_address, 4) + "\r\n";
  message += unstructured("Subject", notice.subject);
  message += "Date: " + formatRfc5322Date(notice.created) + "\r\n";
  message += "Message-ID: " + messageId(notice, from) + "\r\n";
  message += "MIME-Version: 1.0\r\n";
  message += "Content-Type: text/plain; charset=UTF-8\r\n";
  message += "Content-Transfer-Encoding: quoted-printable\r\n";
  message += "\r\n";
  message += quotedPrintable(notice.body);
  if (!message.ends_with("\r\n")) message += "\r\n";
  return message;
}

}  // namespace cobot::notify
