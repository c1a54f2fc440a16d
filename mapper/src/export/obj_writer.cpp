#include "obj_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

namespace strata::mapper::exporting {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

core::InitError io_error(const std::filesystem::path& path, const char* what) {
  return core::InitError{core::ErrorCode::io_error, "export " + path.string() + ": " + what + ": " + std::strerror(errno)};
}

// Appends " <value>" in fixed notation with `decimals` digits.
void append(std::string& line, double value, int decimals) {
  char buf[64];
  buf[0] = ' ';
  const auto r = std::to_chars(buf + 1, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  line.append(buf, r.ptr);
}

void append(std::string& line, std::int64_t value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  line.append(buf, r.ptr);
}

core::InitStatus write_mtl(const std::filesystem::path& mtl_path, const std::vector<ObjMaterial>& materials) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(mtl_path.c_str(), "w"));
  if (!file) return io_error(mtl_path, "cannot create");
  // Lit by its texture alone: white ambient and diffuse, no specular highlight (illum 1).
  std::string text;
  for (const ObjMaterial& m : materials) {
    text += "newmtl " + m.name + "\nKa 1 1 1\n" + (m.texture_file.empty() ? "Kd 0.7 0.7 0.7\n" : "Kd 1 1 1\n") + "Ks 0 0 0\nd 1\nillum 1\n" +
            (m.texture_file.empty() ? "" : "map_Kd " + m.texture_file + "\n");
  }
  const bool ok = std::fputs(text.c_str(), file.get()) >= 0;
  if (!ok || std::fclose(file.release()) != 0) return io_error(mtl_path, "cannot write");
  return core::Ok{};
}

}  // namespace

core::InitStatus write_obj(const std::filesystem::path& obj_path, const ObjMesh& mesh, const std::string& mtl_file_name) {
  if (mesh.materials.empty()) return core::InitError{core::ErrorCode::invalid_argument, "export " + obj_path.string() + ": a mesh without material"};
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(obj_path.c_str(), "w"));
  if (!file) return io_error(obj_path, "cannot create");
  std::setvbuf(file.get(), nullptr, _IOFBF, 1 << 20);
  std::string line;
  for (const std::string& c : mesh.comments) line += "# " + c + "\n";
  line += "mtllib " + mtl_file_name + "\n";
  bool ok = std::fputs(line.c_str(), file.get()) >= 0;
  for (const auto& p : mesh.positions_m) {
    line = "v";
    for (const double c : p) append(line, c, 4);
    line += '\n';
    ok = ok && std::fwrite(line.data(), 1, line.size(), file.get()) == line.size();
  }
  for (const auto& t : mesh.uv) {
    line = "vt";
    for (const double c : t) append(line, c, 7);  // 1e-7 of a texture of up to 8192 px: below a thousandth of a pixel
    line += '\n';
    ok = ok && std::fwrite(line.data(), 1, line.size(), file.get()) == line.size();
  }
  // Faces grouped by material, each group in the triangles' order.
  std::vector<std::uint32_t> order(mesh.triangles.size());
  for (std::uint32_t n = 0; n < order.size(); ++n) order[n] = n;
  const auto material_of = [&](std::uint32_t n) { return mesh.triangle_material.empty() ? 0u : mesh.triangle_material[n]; };
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return material_of(a) < material_of(b); });
  std::uint32_t current = std::numeric_limits<std::uint32_t>::max();
  for (const std::uint32_t n : order) {
    if (material_of(n) != current) {
      current = material_of(n);
      line = "usemtl " + mesh.materials.at(current).name + "\n";
      ok = ok && std::fputs(line.c_str(), file.get()) >= 0;
    }
    const auto& tri = mesh.triangles[n];
    const auto& tuv = mesh.triangle_uv.empty() ? tri : mesh.triangle_uv[n];
    line = "f";
    for (std::size_t k = 0; k < 3; ++k) {
      line += ' ';
      append(line, std::int64_t{tri[k]} + 1);
      line += '/';
      append(line, std::int64_t{tuv[k]} + 1);
    }
    line += '\n';
    ok = ok && std::fwrite(line.data(), 1, line.size(), file.get()) == line.size();
  }
  if (!ok || std::fclose(file.release()) != 0) return io_error(obj_path, "cannot write");
  return write_mtl(obj_path.parent_path() / mtl_file_name, mesh.materials);
}

}  // namespace strata::mapper::exporting
