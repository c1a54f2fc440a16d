#pragma once
// Error handling without exceptions or allocation for the real-time path (Status, Result<T>), and
// messages with names and paths for start-up (InitError, InitResult<T>).
#include <cstdint>
#include <new>
#include <string>
#include <type_traits>
#include <utility>

namespace strata::core {

enum class ErrorCode : std::uint8_t {
  ok = 0,
  timeout,          // nothing arrived in time
  would_block,      // no data now; try again later
  io_error,         // the OS reported an error (see errno)
  device_gone,      // the device was unplugged or closed under us
  not_open,
  invalid_argument,
  out_of_range,
  corrupt_data,     // a checksum or framing check failed
  capacity_exceeded,
  unsupported,
  not_found,
  config_error,
};

const char* to_string(ErrorCode code);

// Small and trivially copyable: a code, the errno if the OS gave one, and a static description.
class [[nodiscard]] Status {
 public:
  constexpr Status() = default;
  constexpr Status(ErrorCode code, const char* what, int sys_errno = 0)
      : code_(code), sys_errno_(sys_errno), what_(what) {}
  static constexpr Status success() { return Status{}; }

  constexpr bool ok() const { return code_ == ErrorCode::ok; }
  constexpr explicit operator bool() const { return ok(); }
  constexpr ErrorCode code() const { return code_; }
  constexpr int sys_errno() const { return sys_errno_; }
  constexpr const char* what() const { return what_ ? what_ : to_string(code_); }

 private:
  ErrorCode code_ = ErrorCode::ok;
  int sys_errno_ = 0;
  const char* what_ = nullptr;
};

// A value or an error. No exceptions: callers check ok() before value().
template <typename T, typename E = Status>
class [[nodiscard]] Result {
 public:
  Result(T value) : has_value_(true) { new (&value_) T(std::move(value)); }  // NOLINT: implicit by design
  Result(E error) : has_value_(false) { new (&error_) E(std::move(error)); }  // NOLINT
  Result(const Result& o) : has_value_(o.has_value_) {
    if (has_value_) new (&value_) T(o.value_); else new (&error_) E(o.error_);
  }
  Result(Result&& o) noexcept : has_value_(o.has_value_) {
    if (has_value_) new (&value_) T(std::move(o.value_)); else new (&error_) E(std::move(o.error_));
  }
  Result& operator=(Result o) noexcept {
    destroy();
    has_value_ = o.has_value_;
    if (has_value_) new (&value_) T(std::move(o.value_)); else new (&error_) E(std::move(o.error_));
    return *this;
  }
  ~Result() { destroy(); }

  bool ok() const { return has_value_; }
  explicit operator bool() const { return has_value_; }
  T& value() & { return value_; }
  const T& value() const& { return value_; }
  T&& value() && { return std::move(value_); }
  const E& error() const { return error_; }
  T value_or(T fallback) const { return has_value_ ? value_ : fallback; }

 private:
  void destroy() {
    if (has_value_) value_.~T(); else error_.~E();
  }
  bool has_value_;
  union {
    T value_;
    E error_;
  };
};

// Start-up errors carry a full sentence naming the device, file or key and what was wrong,
// e.g. "serial /dev/ttyUSB0: open failed: No such file or directory (errno 2)".
struct InitError {
  ErrorCode code = ErrorCode::io_error;
  std::string message;
};

template <typename T>
using InitResult = Result<T, InitError>;

struct Ok {};  // the value of an InitResult<Ok> that only reports success
using InitStatus = InitResult<Ok>;

// "<subject>: <action> failed: <strerror> (errno N)"
InitError os_error(const std::string& subject, const char* action, int sys_errno,
                   ErrorCode code = ErrorCode::io_error);

}  // namespace strata::core

// Start-up code reads flat with these: return the error of a failed InitResult/InitStatus.
#define STRATA_CHECK(expr)                                  \
  do {                                                      \
    auto strata_check_result_ = (expr);                     \
    if (!strata_check_result_.ok()) return strata_check_result_.error(); \
  } while (false)
#define STRATA_TRY(var, expr)                               \
  auto var##_result_ = (expr);                              \
  if (!var##_result_.ok()) return var##_result_.error();    \
  auto var = std::move(var##_result_).value()
