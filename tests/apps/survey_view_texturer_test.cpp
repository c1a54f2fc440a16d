// The survey mesh's per-triangle texture from the source frames: the DSM mesh of rolling ground seen
// by two nadir cameras, exported with the real texturer. Every face a camera shows entirely is
// textured from the view with the best score (header), at the pixels a pinhole projection (computed
// here, independently) gives; the rest keep the orthophoto; each view's image is written once.
#include "strata/apps/survey_view_texturer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "strata/mapper/export/mesh_export.hpp"
#include "strata/mapper/tile_store.hpp"

namespace strata::apps {
namespace {

namespace sv = estimator::survey;

constexpr double kRes_m = 0.5, kGround_m = 2.0, kAltitude_m = 60.0;
constexpr double kF_px = 400.0;
constexpr int kW_px = 640, kH_px = 480;

sv::SurveyCamera camera() {
  sv::SurveyCamera c;
  c.width_px = kW_px;
  c.height_px = kH_px;
  c.f_px = kF_px;
  c.cx_px = (kW_px - 1) / 2.0;
  c.cy_px = (kH_px - 1) / 2.0;
  return c;
}

// Looking straight down: camera x east, y south, z down.
sv::PlacedFrame nadir_frame(std::size_t input_index, double x_m, double y_m) {
  sv::PlacedFrame f;
  f.input_index = input_index;
  Eigen::Matrix3d R_world_camera;
  R_world_camera << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  f.T_world_camera.linear() = R_world_camera;
  f.T_world_camera.translation() = Eigen::Vector3d(x_m, y_m, kGround_m + kAltitude_m);
  return f;
}

// Pinhole without distortion, as the cameras above: pixel of a ground point seen from (x, y).
Eigen::Vector2d project(const sv::PlacedFrame& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = f.T_world_camera.linear().transpose() * (p - f.T_world_camera.translation());
  return {kF_px * c.x() / c.z() + (kW_px - 1) / 2.0, kF_px * c.y() / c.z() + (kH_px - 1) / 2.0};
}

bool inside(const Eigen::Vector2d& px) { return px.x() >= 1.0 && px.y() >= 1.0 && px.x() <= kW_px - 2.0 && px.y() <= kH_px - 2.0; }

struct ObjFile {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector2d> vt;
  struct Face {
    std::string material;
    std::array<int, 3> v{}, vt{};
  };
  std::vector<Face> faces;
};

ObjFile read_obj(const std::filesystem::path& path) {
  ObjFile obj;
  std::ifstream in(path);
  std::string line, material;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      obj.v.push_back(p);
    } else if (tag == "vt") {
      Eigen::Vector2d t;
      s >> t.x() >> t.y();
      obj.vt.push_back(t);
    } else if (tag == "usemtl") {
      s >> material;
    } else if (tag == "f") {
      ObjFile::Face f;
      f.material = material;
      for (std::size_t k = 0; k < 3; ++k) {
        std::string corner;
        s >> corner;
        const std::size_t slash = corner.find('/');
        f.v[k] = std::stoi(corner.substr(0, slash)) - 1;
        f.vt[k] = std::stoi(corner.substr(slash + 1)) - 1;
      }
      obj.faces.push_back(f);
    }
  }
  return obj;
}

TEST(SurveyViewImageNames, AreSafeInObjFilesAndUnique) {
  const std::vector<std::string> names = survey_view_image_names({"IMG 1.JPG", "IMG_1.jpg", "a/b.jpeg", "IMG_1_1.jpg"});
  EXPECT_EQ(names, (std::vector<std::string>{"IMG_1.jpg", "IMG_1_1.jpg", "a_b.jpg", "IMG_1_1_3.jpg"}));
}

TEST(SurveyViewTexturer, TexturesEachFaceFromItsBestViewAtTheProjectedPixels) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "survey_view_texturer";
  std::filesystem::remove_all(dir);
  // One flat tile, 128 m square; no anchor, so the OBJ is in the map frame.
  auto opened = mapper::TileStore::open(dir / "map", mapper::GridGeometry{kRes_m}, std::nullopt);
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  auto store = std::move(opened).value();
  auto tile = std::make_unique<mapper::Tile>();
  mapper::clear_tile(*tile);
  for (std::size_t k = 0; k < tile->elevation.height_m.size(); ++k) {
    // Rolling ground (1.5 m bumps, 38 m apart), so the mesh has faces small enough for one view.
    const double x = (static_cast<double>(k % mapper::kTileEdgeCells) + 0.5) * kRes_m, y = (static_cast<double>(k / mapper::kTileEdgeCells) + 0.5) * kRes_m;
    tile->elevation.height_m[k] = static_cast<float>(kGround_m + 1.5 * std::sin(x / 6.0) * std::sin(y / 6.0));
    tile->elevation.variance_m2[k] = 0.01f;
    tile->elevation.count[k] = 3;
  }
  ASSERT_TRUE(store->write({0, 0}, *tile).ok());

  // Footprints 96 x 72 m at (32, 64) and (96, 64): the strips y < 28 m and y > 100 m are in neither.
  const std::vector<sv::PlacedFrame> frames = {nadir_frame(0, 32.0, 64.0), nadir_frame(1, 96.0, 64.0)};
  std::map<std::size_t, int> writes;
  const SurveyViewTexturer texturer(frames, camera(), survey_view_image_names({"west.jpg", "east.jpg"}), kGround_m, 10.0,
                                    [&](std::size_t input_index, const std::filesystem::path& path) -> core::InitStatus {
                                      ++writes[input_index];
                                      std::ofstream(path) << "image " << input_index;
                                      return core::Ok{};
                                    });
  mapper::MeshConfig config;
  config.view_texturer = &texturer;
  auto exported = mapper::export_mesh(*store, dir / "mesh.obj", config);
  ASSERT_TRUE(exported.ok()) << exported.error().message;
  const mapper::MeshReport& report = exported.value();
  EXPECT_EQ(report.views_used, 2u);
  EXPECT_GT(report.view_textured_triangles, 0u);
  EXPECT_LT(report.view_textured_triangles, report.triangles);
  EXPECT_EQ(writes, (std::map<std::size_t, int>{{0, 1}, {1, 1}}));
  EXPECT_TRUE(std::filesystem::exists(dir / "mesh_views" / "west.jpg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "mesh_views" / "east.jpg"));

  std::ostringstream mtl;
  mtl << std::ifstream(dir / "mesh.mtl").rdbuf();
  const std::string mtl_text = mtl.str();
  EXPECT_NE(mtl_text.find("newmtl view_west\n"), std::string::npos);
  EXPECT_NE(mtl_text.find("map_Kd mesh_views/east.jpg\n"), std::string::npos);

  const ObjFile obj = read_obj(dir / "mesh.obj");
  ASSERT_EQ(obj.faces.size(), report.triangles);
  const Eigen::Vector3d origin = Eigen::Vector3d(report.origin_m[0], report.origin_m[1], report.origin_m[2]);
  std::size_t from_views = 0;
  for (const ObjFile::Face& f : obj.faces) {
    std::array<Eigen::Vector3d, 3> p;
    for (std::size_t k = 0; k < 3; ++k) p[k] = obj.v.at(static_cast<std::size_t>(f.v[k])) + origin;
    const Eigen::Vector3d centroid = (p[0] + p[1] + p[2]) / 3.0;  // for the failure message
    // Which views see the whole face, and which of them best: the projected area, discounted by up to
    // a half from the image centre (the centroid's pixels, over the half diagonal) to its corners.
    int expected = -1;
    double best_score = 0.0;
    for (int view = 0; view < 2; ++view) {
      std::array<Eigen::Vector2d, 3> px;
      bool all = true;
      for (std::size_t k = 0; k < 3; ++k) {
        px[k] = project(frames[static_cast<std::size_t>(view)], p[k]);
        all = all && inside(px[k]);
      }
      const Eigen::Vector2d a = px[1] - px[0], b = px[2] - px[0];
      const double r2 = ((px[0] + px[1] + px[2]) / 3.0 - Eigen::Vector2d((kW_px - 1) / 2.0, (kH_px - 1) / 2.0)).squaredNorm() /
                        (0.25 * (kW_px * kW_px + kH_px * kH_px));
      const double score = 0.5 * std::abs(a.x() * b.y() - a.y() * b.x()) * (1.0 - 0.5 * std::min(r2, 1.0));
      if (all && score > best_score) {
        best_score = score;
        expected = view;
      }
    }
    const std::string expected_material = expected < 0 ? "strata_orthophoto" : (expected == 0 ? "view_west" : "view_east");
    ASSERT_EQ(f.material, expected_material) << "face at " << centroid.transpose();
    if (expected < 0) continue;
    ++from_views;
    for (std::size_t k = 0; k < 3; ++k) {
      const Eigen::Vector2d px = project(frames[static_cast<std::size_t>(expected)], p[k]);
      const Eigen::Vector2d uv = obj.vt.at(static_cast<std::size_t>(f.vt[k]));
      EXPECT_NEAR(uv.x(), (px.x() + 0.5) / kW_px, 1e-6);
      EXPECT_NEAR(uv.y(), 1.0 - (px.y() + 0.5) / kH_px, 1e-6);
    }
  }
  EXPECT_EQ(from_views, report.view_textured_triangles);
}

}  // namespace
}  // namespace strata::apps
