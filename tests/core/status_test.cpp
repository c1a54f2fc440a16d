#include "strata/core/status.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <string>

namespace strata::core {
namespace {

Result<int> parse_positive(int v) {
  if (v <= 0) return Status{ErrorCode::out_of_range, "value must be positive"};
  return v;
}

TEST(Status, ResultCarriesValueOrError) {
  const Result<int> good = parse_positive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(good.value(), 3);
  const Result<int> bad = parse_positive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code(), ErrorCode::out_of_range);
  EXPECT_STREQ(bad.error().what(), "value must be positive");
  EXPECT_EQ(bad.value_or(9), 9);
}

TEST(Status, ResultHoldsNonTrivialTypes) {
  InitResult<std::string> r = std::string("hello");
  InitResult<std::string> copy = r;
  EXPECT_EQ(copy.value(), "hello");
  InitResult<std::string> err = InitError{ErrorCode::not_found, "config x.yaml: not found"};
  copy = err;
  ASSERT_FALSE(copy.ok());
  EXPECT_EQ(copy.error().message, "config x.yaml: not found");
}

TEST(Status, OsErrorNamesSubjectActionAndErrno) {
  const InitError e = os_error("serial /dev/ttyUSB9", "open", ENOENT);
  EXPECT_EQ(e.message, "serial /dev/ttyUSB9: open failed: No such file or directory (errno 2)");
}

TEST(Status, DefaultIsOkAndCodesHaveNames) {
  EXPECT_TRUE(Status{}.ok());
  EXPECT_STREQ(Status(ErrorCode::device_gone, nullptr).what(), "device gone");
}

}  // namespace
}  // namespace strata::core
