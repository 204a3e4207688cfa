#include "bb/core/quote.h"

#include <fmt/format.h>

namespace bb {
namespace {

// Appends the escape of byte `c`, or `c` itself when it is printable (or, with `keep_utf8`, a
// byte of a multi-byte UTF-8 sequence).
void AppendEscaped(std::string& out, unsigned char c, bool keep_utf8) {
  switch (c) {
    case '\\':
      out += "\\\\";
      return;
    case '\n':
      out += "\\n";
      return;
    case '\r':
      out += "\\r";
      return;
    case '\t':
      out += "\\t";
      return;
    case '\0':
      out += "\\0";
      return;
    default:
      break;
  }
  if ((c >= 0x20 && c < 0x7f) || (keep_utf8 && c >= 0x80)) {
    out += static_cast<char>(c);
  } else {
    out += fmt::format("\\x{:02x}", c);
  }
}

}  // namespace

std::string QuoteExcerpt(std::string_view text) {
  const std::string_view shown = text.substr(0, kMaxQuotedBytes);
  std::string out = "'";
  for (const char c : shown) {
    if (c == '\'') {
      out += "\\'";
    } else {
      AppendEscaped(out, static_cast<unsigned char>(c), /*keep_utf8=*/false);
    }
  }
  if (shown.size() < text.size()) {
    out += fmt::format("...' ({} bytes)", text.size());
  } else {
    out += "'";
  }
  return out;
}

std::string OneLineMessage(std::string_view text, std::size_t max_bytes) {
  const std::string_view shown = text.substr(0, max_bytes);
  std::string out;
  out.reserve(shown.size());
  for (const char c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    // Backslashes in a message are the message's own ('a\b' paths, escapes already made by
    // QuoteExcerpt): kept as they are.
    if (byte == '\\') {
      out += c;
    } else {
      AppendEscaped(out, byte, /*keep_utf8=*/true);
    }
  }
  if (shown.size() < text.size()) out += " ...";
  return out;
}

}  // namespace bb
