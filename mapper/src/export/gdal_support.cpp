#include "gdal_support.hpp"

#include <mutex>

#include <cpl_error.h>
#include <gdal.h>

namespace strata::mapper::exporting {

void register_gdal_drivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

GdalErrorCapture::GdalErrorCapture() {
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
}

GdalErrorCapture::~GdalErrorCapture() { CPLPopErrorHandler(); }

std::string GdalErrorCapture::last_error() const {
  const char* message = CPLGetLastErrorMsg();
  return message != nullptr && message[0] != '\0' ? message : "unknown GDAL error";
}

}  // namespace strata::mapper::exporting
