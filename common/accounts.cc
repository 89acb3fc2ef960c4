#include "common/accounts.h"

#include <algorithm>
#include <cctype>

namespace cobot {

std::optional<FieldError> checkUserName(std::string_view field, std::string_view name) {
  if (name.empty()) return FieldError{std::string(field), "missing: a user name is needed"};
  if (auto e = checkText(field, name, kMaxUserName)) return e;
  if (name.front() == ' ' || name.back() == ' ')
    return FieldError{std::string(field), "must not start or end with a space"};
  return std::nullopt;
}

std::optional<FieldError> checkPassword(std::string_view field, std::string_view password) {
  if (password.size() > kMaxPassword)
    return FieldError{std::string(field), "too long: " + std::to_string(password.size()) + " bytes, at most " +
                                              std::to_string(kMaxPassword)};
  if (password.size() < kMinPassword)
    return FieldError{std::string(field), "too short: at least " + std::to_string(kMinPassword) + " bytes"};
  return std::nullopt;
}

std::optional<FieldError> checkPin(std::string_view field, std::string_view pin) {
  if (pin.size() < kMinPin || pin.size() > kMaxPin ||
      !std::all_of(pin.begin(), pin.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return FieldError{std::string(field),
                      "a PIN is " + std::to_string(kMinPin) + " to " + std::to_string(kMaxPin) + " digits"};
  return std::nullopt;
}

std::optional<FieldError> checkTokenForm(std::string_view field, std::string_view token) {
  if (token.empty()) return FieldError{std::string(field), "missing: sign in first (cobotctl login)"};
  const auto hex = [](std::string_view s) {
    return std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
  };
  const std::size_t split = kTokenPrefix.size() + kTokenSelectorLength;
  if (token.size() != kTokenLength || !token.starts_with(kTokenPrefix) || token[split] != '_' ||
      !hex(token.substr(kTokenPrefix.size(), kTokenSelectorLength)) || !hex(token.substr(split + 1)))
    return FieldError{std::string(field), "not a token: a token is " + std::to_string(kTokenLength) +
                                              " characters from `cobotctl login`, this is " +
                                              std::to_string(token.size())};
  return std::nullopt;
}

std::string_view toString(UserOp op) {
  switch (op) {
    case UserOp::Add: return "add";
    case UserOp::Remove: return "remove";
    case UserOp::Password: return "passwd";
    case UserOp::Role: return "role";
    case UserOp::Pin: return "pin";
  }
  return "?";
}

}  // namespace cobot
