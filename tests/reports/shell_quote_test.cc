// Shell quoting: plain words stay as they are, anything else survives a round trip through sh.
#include "bb/reports/shell_quote.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace bb {
namespace {

// What `sh -c 'printf "%s\n" WORD'` prints for the quoted word: the word sh reads back.
std::string ThroughShell(const std::string& word) {
  const std::string script = "printf '%s|' " + ShellQuote(word);
  const std::string command = "sh -c " + ShellQuote(script);
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  if (!pipe) throw std::runtime_error("popen failed");
  std::string out;
  std::array<char, 256> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0;) {
    out.append(buffer.data(), n);
  }
  return out;
}

TEST(ShellQuote, PlainWordsUnchanged) {
  EXPECT_EQ(ShellQuote("beliefbench"), "beliefbench");
  EXPECT_EQ(ShellQuote("--scenario-param"), "--scenario-param");
  EXPECT_EQ(ShellQuote("results/default/replays/cell-3-trial-17.csv"),
            "results/default/replays/cell-3-trial-17.csv");
  EXPECT_EQ(ShellQuote("q=1e-4"), "q=1e-4");
}

TEST(ShellQuote, QuotesWhatTheShellWouldInterpret) {
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellQuote("my file.csv"), "'my file.csv'");
  EXPECT_EQ(ShellQuote("gain_matrix=0.5;0.1"), "'gain_matrix=0.5;0.1'");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellQuote("~/x"), "'~/x'");
  EXPECT_THROW(ShellQuote(std::string("a\0b", 3)), std::invalid_argument);
}

TEST(ShellQuote, NastyStringsRoundTripThroughSh) {
  const std::vector<std::string> nasty = {"",
                                          " ",
                                          "a b",
                                          "x;rm -rf nothing",
                                          "$(echo no)",
                                          "`echo no`",
                                          "$HOME",
                                          "${PATH}",
                                          "a'b",
                                          "'",
                                          "''",
                                          "\"",
                                          "a\\b",
                                          "\\",
                                          "*",
                                          "?",
                                          "[ab]",
                                          "{a,b}",
                                          "~",
                                          "a\nb",
                                          "tab\there",
                                          "#comment",
                                          "!",
                                          "&&",
                                          "| cat",
                                          "> file",
                                          "< file",
                                          "(x)",
                                          "a=b",
                                          "-n",
                                          "\x01\x7f",
                                          "caf\xc3\xa9",
                                          "0.5,0.1;0.2,0.3"};
  for (const std::string& word : nasty) {
    EXPECT_EQ(ThroughShell(word), word + "|")
        << "word: " << word << " quoted: " << ShellQuote(word);
  }
}

TEST(ShellCommand, JoinsQuotedWordsAndNeverStartsWithAnAssignment) {
  EXPECT_EQ(ShellCommand({"beliefbench", "estimate", "--data", "a b.csv"}),
            "beliefbench estimate --data 'a b.csv'");
  EXPECT_EQ(ShellCommand({"x=1", "y=2"}), "'x=1' y=2");
}

}  // namespace
}  // namespace bb
