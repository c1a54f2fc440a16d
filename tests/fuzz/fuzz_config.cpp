// Any bytes as a stratad configuration: parsing must return a config or an error, never crash, hang
// or leak.
#include <cstddef>
#include <cstdint>
#include <string>

#include "strata/apps/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto result = strata::apps::parse_config(text, "fuzz.yaml");
  if (!result.ok() && result.error().message.rfind("config fuzz.yaml: ", 0) != 0) __builtin_trap();
  return 0;
}
