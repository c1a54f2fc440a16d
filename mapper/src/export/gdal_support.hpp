#pragma once
// What every GDAL-based export needs: the drivers registered once, and GDAL's error messages caught
// (instead of printed by its default handler) so that a failure is reported as one InitError naming the
// file and GDAL's reason.
#include <string>

namespace strata::mapper::exporting {

void register_gdal_drivers();

// While alive, GDAL errors on this thread are kept, not printed.
class GdalErrorCapture {
 public:
  GdalErrorCapture();
  ~GdalErrorCapture();
  GdalErrorCapture(const GdalErrorCapture&) = delete;
  GdalErrorCapture& operator=(const GdalErrorCapture&) = delete;
  // GDAL's last error message, or "unknown GDAL error".
  std::string last_error() const;
};

}  // namespace strata::mapper::exporting
