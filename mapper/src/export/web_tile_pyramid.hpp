#pragma once
// Renders a map's orthophoto as a Web Mercator tile pyramid and hands each non-empty tile's PNG to a
// sink (a directory of files, or an MBTiles database). The pyramid is walked depth first from the
// shallowest zoom: a tile is its four children averaged, and a base-zoom tile is sampled from the map.
#include <cstdint>
#include <span>
#include <string>

#include "strata/mapper/export/web_tiles_export.hpp"

namespace strata::mapper::exporting {

class WebTileSink {
 public:
  virtual ~WebTileSink() = default;
  // x, y in the XYZ scheme (y from the north). Returns false with `error` set on failure.
  virtual bool write(int zoom, int x, int y, std::span<const std::uint8_t> png, std::string& error) = 0;
};

// Fails on a map without an anchor or without tiles, or when the sink or the PNG encoder fails
// (`what` names the output in messages).
core::InitResult<WebTilesReport> render_web_tiles(TileStore& store, const WebTilesConfig& config, WebTileSink& sink,
                                                  const std::string& what, const ExportProgress& progress);

}  // namespace strata::mapper::exporting
