#include "bb/reports/listing.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

namespace bb {
namespace {

std::string Steps(std::size_t count) {
  return ListFirst(count, [](std::size_t i) { return fmt::format("t{}", i); });
}

TEST(ListFirst, NamesUpToTheLimitAndCountsTheRest) {
  EXPECT_EQ(Steps(0), "");
  EXPECT_EQ(Steps(1), "t0");
  EXPECT_EQ(Steps(3), "t0, t1, t2");
  EXPECT_EQ(Steps(kMaxListed), "t0, t1, t2, t3, t4, t5, t6, t7, t8, t9");
  EXPECT_EQ(Steps(kMaxListed + 1), "t0, t1, t2, t3, t4, t5, t6, t7, t8, t9 and 1 more");
  EXPECT_EQ(Steps(25), "t0, t1, t2, t3, t4, t5, t6, t7, t8, t9 and 15 more");
}

TEST(ListFirst, AsksOnlyForTheItemsItNames) {
  std::size_t asked = 0;
  ListFirst(1000, [&](std::size_t i) {
    ++asked;
    return std::to_string(i);
  });
  EXPECT_EQ(asked, kMaxListed);
}

}  // namespace
}  // namespace bb
