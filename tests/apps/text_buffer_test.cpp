#include "strata/apps/text_buffer.hpp"

#include <gtest/gtest.h>

namespace strata::apps {
namespace {

TEST(TextBuffer, AppendsAndTruncatesSafely) {
  TextBuffer<16> b;
  b.append("%d-%s", 12, "ab");
  EXPECT_EQ(b.view(), "12-ab");
  b.append("%s", "0123456789abcdef");
  EXPECT_EQ(b.size(), 15u);
  EXPECT_TRUE(b.truncated());
  EXPECT_EQ(b.view(), "12-ab0123456789");
  b.clear();
  EXPECT_EQ(b.size(), 0u);
  EXPECT_FALSE(b.truncated());
}

}  // namespace
}  // namespace strata::apps
