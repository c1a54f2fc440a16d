#include "texture_png.hpp"

#include <cstdio>
#include <memory>

#include <cpl_string.h>
#include <gdal_priv.h>

#include "gdal_support.hpp"

namespace strata::mapper::exporting {

namespace {
struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
}  // namespace

bool texture_png_available() { return true; }

bool write_png_rgb(const std::filesystem::path& path, int width_px, int height_px, std::span<const std::uint8_t> rgb, std::string& error) {
  register_gdal_drivers();
  GdalErrorCapture errors;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  if (mem == nullptr || png == nullptr) {
    error = "this GDAL has no MEM or PNG driver";
    return false;
  }
  std::unique_ptr<GDALDataset, DatasetCloser> src(mem->Create("", width_px, height_px, 0, GDT_Byte, nullptr));
  if (!src) {
    error = errors.last_error();
    return false;
  }
  // Each band views the interleaved buffer (MEM's DATAPOINTER): the PNG driver only reads it.
  for (int band = 0; band < 3; ++band) {
    char pointer[64], pixel[32], line[32];
    std::snprintf(pointer, sizeof pointer, "DATAPOINTER=%p", static_cast<const void*>(rgb.data() + band));
    std::snprintf(pixel, sizeof pixel, "PIXELOFFSET=3");
    std::snprintf(line, sizeof line, "LINEOFFSET=%d", 3 * width_px);
    const char* options[] = {pointer, pixel, line, nullptr};
    if (src->AddBand(GDT_Byte, const_cast<char**>(options)) != CE_None) {
      error = errors.last_error();
      return false;
    }
  }
  // zlib level 4, as the web tiles (png_encoder.cpp): a third of level 6's time for a few % more bytes.
  const char* const create_options[] = {"ZLEVEL=4", nullptr};
  std::unique_ptr<GDALDataset, DatasetCloser> out(
      png->CreateCopy(path.c_str(), src.get(), FALSE, const_cast<char**>(create_options), nullptr, nullptr));
  if (!out) {
    error = errors.last_error();
    return false;
  }
  out.reset();
  std::error_code ec;
  std::filesystem::remove(path.string() + ".aux.xml", ec);  // the PNG driver's side file, if it wrote one
  return true;
}

}  // namespace strata::mapper::exporting
