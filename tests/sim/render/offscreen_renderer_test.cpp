// A region upload gives the frame of MuJoCo's full upload
// (docs/performance.md#the-painting-run).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "sfrida/render/mujoco_runtime.hpp"
#include "sfrida/render/offscreen_renderer.hpp"

namespace sfrida::sim {
namespace {

// A textured plane seen from above at an angle, a box on it, 4x anti-aliased.
constexpr const char* kXml = R"(<mujoco>
  <visual><global offwidth="320" offheight="240"/><quality shadowsize="0" offsamples="4"/></visual>
  <asset>
    <texture name="paint" type="2d" builtin="checker" rgb1="0.9 0.9 0.9" rgb2="0.2 0.3 0.8" width="64" height="48"/>
    <material name="paint" texture="paint"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom type="plane" size="0.5 0.4 0.01" material="paint"/>
    <geom type="box" size="0.05 0.05 0.05" pos="0.1 0 0.05" rgba="0.8 0.2 0.1 1"/>
    <camera name="view" pos="0 -0.9 0.8" xyaxes="1 0 0 0 0.67 0.74"/>
  </worldbody></mujoco>)";

struct Model {
  mjModel* m{nullptr};
  mjData* d{nullptr};
  Model() {
    install_mujoco_handlers();
    char error[512] = "";
    std::unique_ptr<mjVFS, void (*)(mjVFS*)> vfs(new mjVFS, [](mjVFS* v) { mj_deleteVFS(v); delete v; });
    mj_defaultVFS(vfs.get());
    mj_makeEmptyFileVFS(vfs.get(), "m.xml", static_cast<int>(std::strlen(kXml)));
    std::memcpy(vfs->filedata[vfs->nfile - 1], kXml, std::strlen(kXml));
    m = mj_loadXML("m.xml", vfs.get(), error, sizeof error);
    if (m == nullptr) throw std::runtime_error(error);
    d = mj_makeData(m);
    mj_forward(m, d);
  }
  ~Model() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
};

long differing_bytes(const RgbFrame& a, const RgbFrame& b) {
  long n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) n += a.rgb[i] != b.rgb[i];
  return n;
}

TEST(OffscreenRenderer, RegionUploadGivesTheFullUploadsFrame) {
  Model s;
  OffscreenRenderer region(s.m), full(s.m);
  RgbFrame before, by_region, by_full;
  region.render(s.m, s.d, 0, before);
  // Paint a block of texels red, as the twin's paint changes a few texels.
  const int tw = s.m->tex_width[0];
  unsigned char* tex = s.m->tex_rgb + s.m->tex_adr[0];
  for (int v = 10; v < 30; ++v)
    for (int u = 20; u < 44; ++u) {
      unsigned char* t = tex + 3 * (v * tw + u);
      t[0] = 230;
      t[1] = 20;
      t[2] = 10;
    }
  region.upload_texture_region(s.m, 0, 20, 10, 44, 30);
  full.upload_texture(s.m, 0);
  region.render(s.m, s.d, 0, by_region);
  full.render(s.m, s.d, 0, by_full);
  EXPECT_GT(differing_bytes(before, by_region), 1000);  // the block shows
  EXPECT_EQ(differing_bytes(by_region, by_full), 0);
  // Packed rows of just the region give the same.
  OffscreenRenderer packed(s.m);
  std::vector<unsigned char> rows;
  for (int v = 0; v < 8; ++v)
    for (int u = 0; u < 6; ++u) rows.insert(rows.end(), {40, 200, 60});
  for (int v = 2; v < 10; ++v)
    for (int u = 50; u < 56; ++u) std::memcpy(tex + 3 * (v * tw + u), rows.data(), 3);
  region.upload_texture_region(s.m, 0, 50, 2, 56, 10);
  packed.upload_texels(0, 50, 2, 56, 10, rows.data(), 6);
  packed.upload_texels(0, 20, 10, 44, 30, tex + 3 * (10 * tw + 20), tw);
  RgbFrame by_packed;
  region.render(s.m, s.d, 0, by_region);
  packed.render(s.m, s.d, 0, by_packed);
  EXPECT_EQ(differing_bytes(by_region, by_packed), 0);
}

// A region as wide as the texture that starts below row 0: the twin's
// photo context after a resume, when the strokes since touched both side
// edges of the canvas. It was read from row 0 of the texture.
TEST(OffscreenRenderer, AFullWidthRegionBelowTheFirstRowIsReadFromItsOwnRows) {
  Model s;
  OffscreenRenderer region(s.m), full(s.m);
  const int tw = s.m->tex_width[0];
  unsigned char* tex = s.m->tex_rgb + s.m->tex_adr[0];
  for (int v = 12; v < 40; ++v)
    for (int u = 0; u < tw; ++u) {
      unsigned char* t = tex + 3 * (v * tw + u);
      t[0] = static_cast<unsigned char>(20 + 5 * v);
      t[1] = static_cast<unsigned char>(u % 200);
      t[2] = 30;
    }
  region.upload_texture_region(s.m, 0, 0, 12, tw, 40);
  full.upload_texture(s.m, 0);
  RgbFrame by_region, by_full;
  region.render(s.m, s.d, 0, by_region);
  full.render(s.m, s.d, 0, by_full);
  EXPECT_EQ(differing_bytes(by_region, by_full), 0);
}

TEST(OffscreenRenderer, RegionUploadRefusesATextureThatIsNot2D) {
  Model s;
  OffscreenRenderer r(s.m);
  EXPECT_THROW(r.upload_texture_region(s.m, 5, 0, 0, 1, 1), std::exception);
}

}  // namespace
}  // namespace sfrida::sim
