#pragma once
// A textured triangle mesh as Wavefront OBJ + MTL: `v x y z` (metres from a stated origin, 0.1 mm
// steps), `vt u v` one per vertex (OBJ's texture origin is the bottom-left corner), faces
// `f a/a b/b c/c` with 1-based indices, counter-clockwise seen from the front (+z). The material
// has map_Kd when there is a texture.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/core/status.hpp"

namespace strata::mapper::exporting {

struct ObjMesh {
  std::vector<std::array<double, 3>> positions_m;   // relative to the origin
  std::vector<std::array<double, 2>> uv;            // one per position
  std::vector<std::array<std::int32_t, 3>> triangles;  // 0-based here, written 1-based
  std::vector<std::string> comments;                // header lines (origin, CRS)
};

core::InitStatus write_obj(const std::filesystem::path& obj_path, const ObjMesh& mesh, const std::string& mtl_file_name);
// texture_file_name empty: an untextured grey material.
core::InitStatus write_mtl(const std::filesystem::path& mtl_path, const std::string& texture_file_name);

}  // namespace strata::mapper::exporting
