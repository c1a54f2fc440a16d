#include "png_encoder.hpp"

#include <atomic>
#include <memory>

#include <cpl_vsi.h>
#include <gdal_priv.h>

#include "gdal_support.hpp"
#include "web_mercator.hpp"

namespace strata::mapper::exporting {

namespace {
struct DatasetCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
}  // namespace

bool encode_png_tile(std::span<const std::uint8_t> rgba, std::vector<std::uint8_t>& png, std::string& error) {
  register_gdal_drivers();
  GdalErrorCapture errors;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* png_driver = GetGDALDriverManager()->GetDriverByName("PNG");
  if (mem == nullptr || png_driver == nullptr) {
    error = "this GDAL has no MEM or PNG driver";
    return false;
  }
  std::unique_ptr<GDALDataset, DatasetCloser> src(mem->Create("", kWebTilePx, kWebTilePx, 4, GDT_Byte, nullptr));
  if (!src) {
    error = errors.last_error();
    return false;
  }
  auto* pixels = const_cast<std::uint8_t*>(rgba.data());  // GF_Write only reads the buffer
  if (src->RasterIO(GF_Write, 0, 0, kWebTilePx, kWebTilePx, pixels, kWebTilePx, kWebTilePx, GDT_Byte, 4, nullptr, 4, 4 * kWebTilePx, 1,
                    nullptr) != CE_None) {
    error = errors.last_error();
    return false;
  }
  src->GetRasterBand(4)->SetColorInterpretation(GCI_AlphaBand);
  static std::atomic<unsigned> counter{0};
  const std::string name = "/vsimem/strata_web_tile_" + std::to_string(counter++) + ".png";
  // zlib level 4 instead of GDAL's 6: 2.6x faster on orthophoto tiles for 6 % more bytes (measured on a
  // survey's 200 base-zoom tiles: 14 ms against 5.3 ms a tile); encoding was 40 % of the XYZ export.
  const char* const options[] = {"ZLEVEL=4", nullptr};
  std::unique_ptr<GDALDataset, DatasetCloser> out(
      png_driver->CreateCopy(name.c_str(), src.get(), FALSE, const_cast<char**>(options), nullptr, nullptr));
  if (!out) {
    error = errors.last_error();
    return false;
  }
  out.reset();
  vsi_l_offset size = 0;
  GByte* bytes = VSIGetMemFileBuffer(name.c_str(), &size, TRUE);  // TRUE: the file is unlinked, the buffer is ours
  if (bytes == nullptr) {
    error = "the PNG driver wrote nothing";
    return false;
  }
  png.assign(bytes, bytes + size);
  VSIFree(bytes);
  VSIUnlink((name + ".aux.xml").c_str());  // the PNG driver's side file, if it wrote one
  return true;
}

}  // namespace strata::mapper::exporting
