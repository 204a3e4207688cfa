// Quoting user text in a one-line message. A message may quote what the user wrote (a bad token,
// a header, an unknown name), but the message must stay one short line whatever the text holds: a
// 10 MB token, a file whose lines end in CR only, control bytes, a NUL.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace bb {

// Bytes of the user's text a quote shows before it is cut.
inline constexpr std::size_t kMaxQuotedBytes = 40;

// `text` in single quotes, escaped so that it is printable ASCII on one line: '\\', '\'' and the
// bytes outside 0x20..0x7e are written as \\, \', \n, \r, \t, \0 or \xHH (so an invisible
// difference such as a byte-order mark or a non-breaking space shows). Longer than
// kMaxQuotedBytes: the first kMaxQuotedBytes bytes, then "...' (N bytes)".
std::string QuoteExcerpt(std::string_view text);

// A whole message made safe for one line of a terminal: the same escapes for control bytes
// (printable text and UTF-8 are kept), cut after `max_bytes` bytes with " ...". The safety net of
// the CLI's error printer; messages built with QuoteExcerpt never need it.
std::string OneLineMessage(std::string_view text, std::size_t max_bytes = 2000);

}  // namespace bb
