#include "strata/core/status.hpp"

#include <cstring>

namespace strata::core {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::ok: return "ok";
    case ErrorCode::timeout: return "timed out";
    case ErrorCode::would_block: return "no data yet";
    case ErrorCode::io_error: return "I/O error";
    case ErrorCode::device_gone: return "device gone";
    case ErrorCode::not_open: return "not open";
    case ErrorCode::invalid_argument: return "invalid argument";
    case ErrorCode::out_of_range: return "out of range";
    case ErrorCode::corrupt_data: return "corrupt data";
    case ErrorCode::capacity_exceeded: return "capacity exceeded";
    case ErrorCode::unsupported: return "unsupported";
    case ErrorCode::not_found: return "not found";
    case ErrorCode::config_error: return "configuration error";
  }
  return "unknown error";
}

InitError os_error(const std::string& subject, const char* action, int sys_errno, ErrorCode code) {
  char reason[128];
  // GNU strerror_r returns the message pointer (may not use the buffer).
  const char* text = strerror_r(sys_errno, reason, sizeof reason);
  return InitError{code, subject + ": " + action + " failed: " + text + " (errno " +
                             std::to_string(sys_errno) + ")"};
}

}  // namespace strata::core
