#include "bb/reports/shell_quote.h"

#include <stdexcept>

namespace bb {
namespace {

bool IsPlain(char c) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  switch (c) {
    case '_':
    case '@':
    case '%':
    case '+':
    case '=':
    case ':':
    case ',':
    case '.':
    case '/':
    case '-':
      return true;
    default:
      return false;
  }
}

std::string Quoted(std::string_view word) {
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";  // close the quote, an escaped quote, reopen
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

}  // namespace

std::string ShellQuote(std::string_view word) {
  if (word.find('\0') != std::string_view::npos) {
    throw std::invalid_argument("ShellQuote: a NUL byte cannot be part of a shell word");
  }
  bool plain = !word.empty();
  for (const char c : word) plain = plain && IsPlain(c);
  return plain ? std::string(word) : Quoted(word);
}

std::string ShellCommand(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string quoted = ShellQuote(words[i]);
    // An unquoted first word with '=' would be read as a variable assignment, not a command.
    if (i == 0 && quoted == words[i] && words[i].find('=') != std::string::npos) {
      quoted = Quoted(words[i]);
    }
    if (i > 0) out += ' ';
    out += quoted;
  }
  return out;
}

}  // namespace bb
