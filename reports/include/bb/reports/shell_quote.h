// Quoting for the POSIX shell, so that a printed command line (a replay) can be pasted back into
// sh, bash or zsh and gives the program exactly the arguments it was built from.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace bb {

// `word` as one shell word: unchanged when it is non-empty and made only of characters no POSIX
// shell treats specially (letters, digits and _ @ % + = : , . / -), otherwise wrapped in single
// quotes, with each ' written as '\'' (inside single quotes every other byte, newlines included,
// is literal). A NUL byte cannot be an argument at all; it throws std::invalid_argument.
std::string ShellQuote(std::string_view word);

// The words, each ShellQuote()d, joined by single spaces.
std::string ShellCommand(const std::vector<std::string>& words);

}  // namespace bb
