#include "firmware/can/candump.hpp"

#include <cstdio>

namespace tg::can {
namespace {

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

constexpr uint32_t kCanErrFlag = 0x20000000U;

}  // namespace

std::optional<CanFrame> parse_candump_line(std::string_view line, std::string* interface, std::string* why) {
  auto fail = [&](const char* reason) -> std::optional<CanFrame> {
    if (why) *why = reason;
    return std::nullopt;
  };
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  if (line.size() < 4 || line[0] != '(') return fail("no (timestamp)");
  const size_t close = line.find(')');
  if (close == std::string_view::npos) return fail("unterminated timestamp");
  // Seconds and microseconds, parsed by hand: strtod would lose nanosecond precision at 1e9 s.
  const std::string_view stamp = line.substr(1, close - 1);
  const size_t dot = stamp.find('.');
  // At most 10 digits of seconds (until the year 2286): more would overflow the ns count.
  if (dot == std::string_view::npos || dot == 0 || dot > 10) return fail("timestamp is not seconds.fraction (at most 10 digits of seconds)");
  int64_t sec = 0, frac = 0;
  for (char c : stamp.substr(0, dot)) {
    if (c < '0' || c > '9') return fail("timestamp is not a number");
    sec = sec * 10 + (c - '0');
  }
  if (sec > 9'000'000'000) return fail("timestamp beyond the year 2255");
  const std::string_view f = stamp.substr(dot + 1);
  if (f.empty() || f.size() > 9) return fail("timestamp fraction of 1-9 digits expected");
  for (char c : f) {
    if (c < '0' || c > '9') return fail("timestamp is not a number");
    frac = frac * 10 + (c - '0');
  }
  for (size_t i = f.size(); i < 9; ++i) frac *= 10;
  CanFrame out;
  out.timestamp_ns = sec * 1'000'000'000 + frac;

  size_t at = close + 1;
  while (at < line.size() && line[at] == ' ') ++at;
  const size_t space = line.find(' ', at);
  if (space == std::string_view::npos) return fail("no interface and frame");
  if (interface) *interface = std::string(line.substr(at, space - at));
  const std::string_view frame = line.substr(space + 1);
  const size_t hash = frame.find('#');
  if (hash == std::string_view::npos || (hash != 3 && hash != 8)) return fail("frame is not <3 or 8 hex digit id>#<data>");
  uint32_t id = 0;
  for (size_t i = 0; i < hash; ++i) {
    const int h = hex(frame[i]);
    if (h < 0) return fail("id is not hexadecimal");
    id = (id << 4) | static_cast<uint32_t>(h);
  }
  out.extended = hash == 8;
  if (out.extended && (id & kCanErrFlag)) {
    out.error = true;
    id &= 0x1fffffff & ~kCanErrFlag;
  } else if (out.extended && id > 0x1fffffff) {
    return fail("extended id beyond 29 bits");
  } else if (!out.extended && id > 0x7ff) {
    return fail("standard id beyond 11 bits");
  }
  out.id = id;
  std::string_view data = frame.substr(hash + 1);
  size_t max_len = 8;
  if (!data.empty() && data[0] == '#') {  // CAN FD: ##<flags nibble><data>
    if (data.size() < 2 || hex(data[1]) < 0) return fail("CAN FD frame without flags");
    out.fd = true;
    max_len = 64;
    data.remove_prefix(2);
  } else if (!data.empty() && data[0] == 'R') {
    out.rtr = true;
    // "R" or "R<dlc>"
    out.len = data.size() > 1 && hex(data[1]) >= 0 ? static_cast<uint8_t>(std::min(8, hex(data[1]))) : 0;
    return out;
  }
  std::string_view digits = data;
  // candump -L never puts dots; a '.'-separated form (candump -a) is accepted too.
  size_t n = 0;
  int high = -1;
  for (char c : digits) {
    if (c == '.') continue;
    const int h = hex(c);
    if (h < 0) return fail("data is not hexadecimal");
    if (high < 0) {
      high = h;
    } else {
      if (n >= max_len) return fail("more data bytes than the frame can hold");
      out.data[n++] = static_cast<uint8_t>((high << 4) | h);
      high = -1;
    }
  }
  if (high >= 0) return fail("odd number of data digits");
  out.len = static_cast<uint8_t>(n);
  return out;
}

std::string format_candump_line(const CanFrame& f, const std::string& interface) {
  char head[64];
  std::snprintf(head, sizeof head, "(%lld.%06lld) ", static_cast<long long>(f.timestamp_ns / 1'000'000'000),
                static_cast<long long>((f.timestamp_ns % 1'000'000'000) / 1000));
  std::string s = head + interface + " ";
  char id[16];
  if (f.extended || f.error) {
    std::snprintf(id, sizeof id, "%08X", f.id | (f.error ? kCanErrFlag : 0));
  } else {
    std::snprintf(id, sizeof id, "%03X", f.id);
  }
  s += id;
  s += f.fd ? "##0" : "#";
  if (f.rtr) return s + "R";
  for (int i = 0; i < f.len; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02X", f.data[static_cast<size_t>(i)]);
    s += b;
  }
  return s;
}

}  // namespace tg::can
