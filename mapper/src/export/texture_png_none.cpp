// A build without GDAL (the aarch64 cross build): no PNG encoder, so meshes are written untextured.
#include "texture_png.hpp"

namespace strata::mapper::exporting {

bool texture_png_available() { return false; }

bool write_png_rgb(const std::filesystem::path&, int, int, std::span<const std::uint8_t>, std::string& error) {
  error = "this build has no GDAL (PNG); rebuild with libgdal-dev installed";
  return false;
}

}  // namespace strata::mapper::exporting
