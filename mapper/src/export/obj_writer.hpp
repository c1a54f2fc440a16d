#pragma once
// A textured triangle mesh as Wavefront OBJ + MTL: `v x y z` (metres from a stated origin, 0.1 mm
// steps), `vt u v` (OBJ's texture origin is the bottom-left corner), faces `f a/ta b/tb c/tc` with
// 1-based indices, counter-clockwise seen from the front (+z), grouped by material (`usemtl`). Each
// material is lit by its texture alone when it has one.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/core/status.hpp"

namespace strata::mapper::exporting {

struct ObjMaterial {
  std::string name;
  std::string texture_file;  // relative to the MTL's folder; empty: an untextured grey material
};

struct ObjMesh {
  std::vector<std::array<double, 3>> positions_m;      // relative to the origin
  std::vector<std::array<double, 2>> uv;               // texture coordinates
  std::vector<std::array<std::int32_t, 3>> triangles;  // position indices, 0-based here, written 1-based
  // uv indices of each triangle's corners; empty: the position indices (one uv per position).
  std::vector<std::array<std::int32_t, 3>> triangle_uv;
  // Index into `materials` per triangle; empty: every triangle has material 0.
  std::vector<std::uint32_t> triangle_material;
  std::vector<ObjMaterial> materials;                  // at least one
  std::vector<std::string> comments;                   // header lines (origin, CRS)
};

// Writes the OBJ and, beside it, the MTL named mtl_file_name with the mesh's materials.
core::InitStatus write_obj(const std::filesystem::path& obj_path, const ObjMesh& mesh, const std::string& mtl_file_name);

}  // namespace strata::mapper::exporting
