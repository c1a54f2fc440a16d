#pragma once
// An RGB image to a PNG file, through GDAL's PNG driver (the buffer is lent to a MEM dataset, not copied).
// In a build without GDAL, texture_png_available() is false and the mesh is written untextured.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace strata::mapper::exporting {

bool texture_png_available();

// rgb: width * height * 3 bytes, rows from the top (north). False with `error` set if GDAL failed.
bool write_png_rgb(const std::filesystem::path& path, int width_px, int height_px, std::span<const std::uint8_t> rgb, std::string& error);

}  // namespace strata::mapper::exporting
