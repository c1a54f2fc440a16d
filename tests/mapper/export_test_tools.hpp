#pragma once
// Running the independent readers of the GIS export tests (gdalinfo and the COG validator through
// export_check_geotiff.py, geotiff.js through tests/js/read_geotiff.mjs) and reading their
// "key values..." lines.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace strata::mapper::testing {

// key -> the values of each line with that key, in order.
using ToolLines = std::multimap<std::string, std::vector<std::string>>;

inline bool run_tool(const std::string& command, ToolLines& lines, std::string& output) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return false;
  std::array<char, 65536> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    std::vector<std::string> values;
    while (words >> word) values.push_back(word);
    lines.emplace(key, values);
  }
  return status == 0;
}

inline std::vector<std::string> first(const ToolLines& lines, const std::string& key) {
  const auto it = lines.find(key);
  return it == lines.end() ? std::vector<std::string>{} : it->second;
}

inline bool gdal_tools_available(std::string& why) {
  if (std::system("gdalinfo --version > /dev/null 2>&1") != 0) {
    why = "gdalinfo (gdal-bin) is not installed: run tools/install-deps.sh";
    return false;
  }
  if (std::system(STRATA_PYTHON " -c 'import osgeo_utils.samples.validate_cloud_optimized_geotiff' > /dev/null 2>&1") != 0) {
    why = std::string(STRATA_PYTHON) + " has no GDAL bindings (python3-gdal): run tools/install-deps.sh";
    return false;
  }
  return true;
}

inline bool js_geotiff_available(std::string& why) {
  const std::string node = STRATA_NODE;
  if (node.empty() || node.find("NOTFOUND") != std::string::npos || !std::filesystem::exists(node)) {
    why = "Node.js was not found when CMake configured the build; install it (tools/install-deps.sh)";
    return false;
  }
  if (!std::filesystem::exists(std::filesystem::path(STRATA_JS_DIR) / "node_modules" / "geotiff")) {
    why = std::string("the independent GeoTIFF reader's package is missing (") + STRATA_JS_DIR +
          "/node_modules/geotiff): run `npm ci --prefix tests/js` in the source tree";
    return false;
  }
  return true;
}

}  // namespace strata::mapper::testing
