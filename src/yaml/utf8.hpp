#pragma once

// UTF-8 checks of the text that scene and request files hold (the JSON scene reader, the YAML
// readers of cyclik::collision and cyclik::planners). Private; header-only.

#include <cstddef>
#include <string>

namespace cyclik::internal {

/// The length of the UTF-8 sequence (RFC 3629: shortest form, no surrogates, at most U+10FFFF)
/// that starts at text[i], or 0 if none does.
inline size_t utf8SequenceLength(const std::string& text, size_t i) {
  const auto byte = [&](size_t k) {
    return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u;
  };
  const unsigned lead = byte(i);
  if (lead < 0x80) return 1;
  size_t length = 0;
  unsigned low = 0x80;  // the range of the second byte
  unsigned high = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    low = lead == 0xE0 ? 0xA0 : low;
    high = lead == 0xED ? 0x9F : high;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    low = lead == 0xF0 ? 0x90 : low;
    high = lead == 0xF4 ? 0x8F : high;
  } else {
    return 0;
  }
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (size_t k = 2; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
  }
  return length;
}

inline bool isUtf8(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    const size_t n = utf8SequenceLength(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

/// `text` fit for a message: each byte that is not part of UTF-8 written as <XX>.
inline std::string printable(const std::string& text) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const size_t n = utf8SequenceLength(text, i);
    if (n > 0) {
      out.append(text, i, n);
      i += n;
      continue;
    }
    const auto byte = static_cast<unsigned char>(text[i++]);
    out += '<';
    out += kHex[byte >> 4];
    out += kHex[byte & 0xF];
    out += '>';
  }
  return out;
}

}  // namespace cyclik::internal
