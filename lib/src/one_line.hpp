#pragma once
/// \file one_line.hpp
/// Error messages quote user input (file text, key names, labels); one_line() keeps them on one line.

#include <string>
#include <string_view>

namespace tcbench {

/// `text` with line breaks, tabs and other control characters written as \n, \r, \t, \xNN.
inline std::string one_line(std::string_view text) {
  constexpr std::string_view kHex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (byte < 0x20 || byte == 0x7F) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace tcbench
