#include "bb/core/quote.h"

#include <gtest/gtest.h>

#include <string>

namespace bb {
namespace {

TEST(QuoteExcerpt, QuotesShortPrintableTextAsItIs) {
  EXPECT_EQ(QuoteExcerpt("eta"), "'eta'");
  EXPECT_EQ(QuoteExcerpt(""), "''");
}

TEST(QuoteExcerpt, EscapesControlBytesQuotesAndNonAscii) {
  EXPECT_EQ(QuoteExcerpt("a\nb\rc\td"), "'a\\nb\\rc\\td'");
  EXPECT_EQ(QuoteExcerpt(std::string("a\0b", 3)), "'a\\0b'");  // a NUL does not cut the message
  EXPECT_EQ(QuoteExcerpt("\x1b[31m"), "'\\x1b[31m'");
  EXPECT_EQ(QuoteExcerpt("it's \\"), "'it\\'s \\\\'");
  // A byte-order mark before a header is visible.
  EXPECT_EQ(QuoteExcerpt("\xEF\xBB\xBFt,y0"), "'\\xef\\xbb\\xbft,y0'");
}

TEST(QuoteExcerpt, CutsLongTextAndSaysHowLong) {
  const std::string quoted = QuoteExcerpt(std::string(10'000'000, 'x'));
  EXPECT_EQ(quoted, "'" + std::string(kMaxQuotedBytes, 'x') + "...' (10000000 bytes)");
  // A file whose lines end in CR only is one "line": still a short quote.
  std::string cr_only;
  for (int i = 0; i < 1000; ++i) cr_only += "1,2,3\r";
  EXPECT_LT(QuoteExcerpt(cr_only).size(), 2 * kMaxQuotedBytes + 30);
  EXPECT_EQ(QuoteExcerpt(cr_only).find('\r'), std::string::npos);
}

TEST(OneLineMessage, KeepsTextAndUtf8AndEscapesControlBytes) {
  EXPECT_EQ(OneLineMessage("d.csv:3: y0: 'a\\nb' is not a number"),
            "d.csv:3: y0: 'a\\nb' is not a number");
  EXPECT_EQ(OneLineMessage("m\xC2\xB2 per s"), "m\xC2\xB2 per s");
  EXPECT_EQ(OneLineMessage("two\nlines\r"), "two\\nlines\\r");
  EXPECT_EQ(OneLineMessage(std::string(5000, 'x'), 100), std::string(100, 'x') + " ...");
}

}  // namespace
}  // namespace bb
