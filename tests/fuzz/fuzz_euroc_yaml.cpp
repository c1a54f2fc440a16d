// Any bytes as a EuRoC sensor.yaml for the strict key reader: the numbers of a key or a
// "<file>: <key>: ..." error, never a crash; every number it returns is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "strata/estimator/stereo/euroc_dataset.hpp"

namespace st = strata::estimator::stereo;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* key : {"T_BS", "intrinsics", "distortion_coefficients", "resolution", "rate_hz"}) {
    const auto numbers = st::euroc_yaml_numbers(text, key, "fuzz.yaml");
    if (!numbers.ok()) {
      if (numbers.error().message.rfind(std::string("fuzz.yaml: ") + key + ": ", 0) != 0) __builtin_trap();
      continue;
    }
    for (const double v : numbers.value())
      if (!std::isfinite(v)) __builtin_trap();
  }
  return 0;
}
