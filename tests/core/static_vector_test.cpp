#include "strata/core/static_vector.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace strata::core {
namespace {

TEST(StaticVector, RefusesPushWhenFull) {
  StaticVector<int, 3> v;
  EXPECT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.push_back(2));
  EXPECT_TRUE(v.push_back(3));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.push_back(4));
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v.back(), 3);
}

TEST(StaticVector, DestroysElementsItHolds) {
  auto tracker = std::make_shared<int>(0);
  {
    StaticVector<std::shared_ptr<int>, 4> v;
    ASSERT_TRUE(v.push_back(tracker));
    ASSERT_TRUE(v.push_back(tracker));
    EXPECT_EQ(tracker.use_count(), 3);
    v.pop_back();
    EXPECT_EQ(tracker.use_count(), 2);
  }
  EXPECT_EQ(tracker.use_count(), 1);
}

TEST(StaticVector, EraseUnorderedMovesLastIntoHole) {
  StaticVector<std::string, 4> v;
  ASSERT_TRUE(v.push_back("a"));
  ASSERT_TRUE(v.push_back("b"));
  ASSERT_TRUE(v.push_back("c"));
  v.erase_unordered(0);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], "c");
  EXPECT_EQ(v[1], "b");
}

TEST(StaticVector, CopyIsDeep) {
  StaticVector<std::string, 2> a;
  ASSERT_TRUE(a.push_back("x"));
  StaticVector<std::string, 2> b = a;
  b[0] = "y";
  EXPECT_EQ(a[0], "x");
  a = b;
  EXPECT_EQ(a[0], "y");
}

}  // namespace
}  // namespace strata::core
