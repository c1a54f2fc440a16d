#pragma once
// One 256 x 256 RGBA web tile to PNG bytes, through GDAL's PNG driver on /vsimem (no file touched).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace strata::mapper::exporting {

// rgba: 256 * 256 * 4 bytes, rows from the north. False with `error` set if GDAL failed.
bool encode_png_tile(std::span<const std::uint8_t> rgba, std::vector<std::uint8_t>& png, std::string& error);

}  // namespace strata::mapper::exporting
