#include "common/time.h"

#include <cctype>
#include <charconv>
#include <ctime>
#include <thread>

namespace cobot {

std::optional<TimeMs> addTimes(TimeMs a, TimeMs b) {
  TimeMs sum = 0;
  if (__builtin_add_overflow(a, b, &sum)) return std::nullopt;
  return sum;
}

TimeMs SystemClock::now() const {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

bool SystemClock::waitUntil(TimeMs t, std::chrono::milliseconds wall_timeout) const {
  const TimeMs wait = std::min<TimeMs>(t - now(), wall_timeout.count());
  if (wait > 0) std::this_thread::sleep_for(std::chrono::milliseconds(wait));
  return now() >= t;
}

TimeMs SimClock::now() const {
  std::lock_guard lock(mutex_);
  return now_;
}

double SimClock::rate() const {
  std::lock_guard lock(mutex_);
  return rate_;
}

bool SimClock::started() const {
  std::lock_guard lock(mutex_);
  return started_;
}

void SimClock::set(TimeMs t, double rate) {
  {
    std::lock_guard lock(mutex_);
    if (t > now_ || !started_) now_ = std::max(now_, t);
    rate_ = rate;
    started_ = true;
  }
  changed_.notify_all();
}

bool SimClock::waitUntil(TimeMs t, std::chrono::milliseconds wall_timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, wall_timeout, [&] { return now_ >= t; });
}

namespace {

// Days since 1970-01-01 of a proleptic Gregorian date (Howard Hinnant's algorithm).
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

struct Cursor {
  std::string_view s;
  std::size_t i = 0;
  bool done() const { return i >= s.size(); }
  char peek() const { return done() ? '\0' : s[i]; }
  bool eat(char c) {
    if (peek() != c) return false;
    ++i;
    return true;
  }
  std::optional<int> digits(std::size_t n) {
    if (i + n > s.size()) return std::nullopt;
    int v = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isdigit(static_cast<unsigned char>(s[i + k]))) return std::nullopt;
      v = v * 10 + (s[i + k] - '0');
    }
    i += n;
    return v;
  }
};

std::optional<TimeMs> parseIso(std::string_view text) {
  Cursor c{text};
  auto year = c.digits(4);
  if (!year || !c.eat('-')) return std::nullopt;
  auto month = c.digits(2);
  if (!month || !c.eat('-')) return std::nullopt;
  auto day = c.digits(2);
  if (!day || *month < 1 || *month > 12 || *day < 1 || *day > 31) return std::nullopt;
  int hour = 0, minute = 0, second = 0, millis = 0;
  if (c.eat('T') || c.eat(' ')) {
    auto h = c.digits(2);
    if (!h || !c.eat(':')) return std::nullopt;
    auto m = c.digits(2);
    if (!m) return std::nullopt;
    hour = *h;
    minute = *m;
    if (c.eat(':')) {
      auto sec = c.digits(2);
      if (!sec) return std::nullopt;
      second = *sec;
      if (c.eat('.')) {
        int scale = 100;
        bool any = false;
        while (std::isdigit(static_cast<unsigned char>(c.peek()))) {
          millis += (c.peek() - '0') * scale;
          scale /= 10;
          ++c.i;
          any = true;
        }
        if (!any) return std::nullopt;
      }
    }
  }
  if (hour > 23 || minute > 59 || second > 60) return std::nullopt;
  int offset_min = 0;
  if (c.eat('Z')) {
  } else if (c.peek() == '+' || c.peek() == '-') {
    const int sign = c.peek() == '-' ? -1 : 1;
    ++c.i;
    auto oh = c.digits(2);
    if (!oh) return std::nullopt;
    c.eat(':');
    auto om = c.digits(2);
    if (!om) return std::nullopt;
    offset_min = sign * (*oh * 60 + *om);
  }
  if (!c.done()) return std::nullopt;
  const std::int64_t days = daysFromCivil(*year, static_cast<unsigned>(*month), static_cast<unsigned>(*day));
  const std::int64_t secs = days * 86400 + hour * 3600 + minute * 60 + second - offset_min * 60;
  return secs * 1000 + millis;
}

std::optional<TimeMs> parseRelative(std::string_view text) {
  // "+1h30m", "+90s", "+10m"
  TimeMs total = 0;
  std::size_t i = 1;
  bool any = false;
  while (i < text.size()) {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + text.size(), v);
    if (ec != std::errc() || ptr == text.data() + text.size()) return std::nullopt;
    i = static_cast<std::size_t>(ptr - text.data());
    const char unit = text[i++];
    if (v < 0 || v > 1'000'000) return std::nullopt;
    switch (unit) {
      case 's': total += v * kSecondMs; break;
      case 'm': total += v * kMinuteMs; break;
      case 'h': total += v * kHourMs; break;
      case 'd': total += v * 24 * kHourMs; break;
      default: return std::nullopt;
    }
    // A century at most: however many terms, the sum stays far from overflowing.
    if (total > 36'525 * 24 * kHourMs) return std::nullopt;
    any = true;
  }
  return any ? std::optional<TimeMs>(total) : std::nullopt;
}

}  // namespace

std::string formatIso8601(TimeMs t) {
  // Years 1..9999 only: beyond them gmtime has no answer (and t - 999 could overflow).
  constexpr TimeMs kYear1 = -62'135'596'800'000, kYear10000 = 253'402'300'800'000;
  if (t < kYear1 || t >= kYear10000) return std::to_string(t) + " ms since 1970";
  const std::time_t secs = static_cast<std::time_t>(t >= 0 ? t / 1000 : (t - 999) / 1000);
  const int millis = static_cast<int>(t - static_cast<TimeMs>(secs) * 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::string out(buf, n);
  if (millis != 0) {
    char ms[8];
    std::snprintf(ms, sizeof ms, ".%03d", millis);
    out += ms;
  }
  return out + "Z";
}

std::optional<TimeMs> parseTime(std::string_view text, TimeMs now) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  if (text == "now") return now;
  if (text.front() == '+') {
    auto rel = parseRelative(text);
    return rel ? addTimes(now, *rel) : std::nullopt;
  }
  if (text.size() >= 10 && text[4] == '-') return parseIso(text);
  TimeMs v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc() && ptr == text.data() + text.size()) return v;
  return std::nullopt;
}

}  // namespace cobot
