// SPDX-License-Identifier: MIT
#include "core/text.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <vector>

namespace bpm {

namespace {

constexpr std::size_t kMaxShown = 200, kShortened = 100;  // paths of up to 200 characters in full

/// Length of the UTF-8 sequence starting at s[k] and its code point; 0 if it is not one.
std::size_t utf8_sequence(const std::string& s, std::size_t k, std::uint32_t& cp) {
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char c = b(k);
  std::size_t len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c < 0xe0 ? 2 : 0;
  if (len == 0 || k + len > s.size()) return 0;
  cp = c & (0x7f >> len);
  for (std::size_t i = 1; i < len; ++i) {
    if ((b(k + i) & 0xc0) != 0x80) return 0;
    cp = cp << 6 | (b(k + i) & 0x3f);
  }
  const bool overlong = (len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10ffff));
  return overlong || (cp >= 0xd800 && cp < 0xe000) ? 0 : len;
}

/// The escaped pieces of `s`, one per character.
std::vector<std::string> pieces(const std::string& s, bool escape_quotes) {
  std::vector<std::string> out;
  char buf[16];
  for (std::size_t k = 0; k < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    std::uint32_t cp = 0;
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(escape_quotes && (c == '"' || c == '\\') ? std::string{'\\', static_cast<char>(c)} : std::string(1, c));
      ++k;
    } else if (const std::size_t len = c >= 0x80 ? utf8_sequence(s, k, cp) : 0) {
      std::snprintf(buf, sizeof buf, cp > 0xffff ? "\\U%08X" : "\\u%04X", static_cast<unsigned>(cp));
      out.emplace_back(buf);
      k += len;
    } else {
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(c));
      out.emplace_back(buf);
      ++k;
    }
  }
  return out;
}

std::string shortened(const std::vector<std::string>& parts, std::size_t bytes, const std::string& quote) {
  std::size_t total = 0;
  for (const auto& p : parts) total += p.size();
  const bool cut = total > kMaxShown;
  std::string body;
  for (const auto& p : parts) {
    if (cut && body.size() + p.size() > kShortened) break;
    body += p;
  }
  return quote + body + (cut ? "..." : "") + quote + (cut ? " (" + std::to_string(bytes) + " bytes)" : "");
}

}  // namespace

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string printable(const std::string& text) { return shortened(pieces(text, false), text.size(), ""); }

std::string quote(const std::string& value) { return shortened(pieces(value, true), value.size(), "\""); }

}  // namespace bpm
