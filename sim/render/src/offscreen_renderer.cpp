#include "sfrida/render/offscreen_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1  // glGenerateMipmap
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

#include "sfrida/core/error.hpp"
#include "sfrida/core/stopwatch.hpp"
#include "sfrida/render/mujoco_runtime.hpp"

namespace sfrida::sim {

// Why OSMesa and not EGL: MuJoCo 2.2.2's GL loader (mjGladLoadGL) looks up
// eglGetProcAddress in the process's global symbol table BEFORE
// OSMesaGetProcAddress. If libEGL were loaded it would resolve every GL entry
// point through EGL, which has no current context here, and rendering fails.
// We link libOSMesa directly (so OSMesaGetProcAddress is global) and nothing
// in sfrida links libEGL; tests check /proc/self/maps for it.
struct OffscreenRenderer::Impl {
  OSMesaContext ctx{nullptr};
  std::vector<unsigned char> os_buffer;  // the OSMesa default framebuffer (small)
  std::vector<unsigned char> bottom_up;  // read-back scratch
  mjrContext con{};
  mjvScene scn{};
  int width{}, height{};
  bool have_con{false}, have_scn{false};
  RenderTimes times{};

  void make_current() {
    if (OSMesaMakeCurrent(ctx, os_buffer.data(), GL_UNSIGNED_BYTE, 16, 16) == 0)
      throw RuntimeFailure("OSMesaMakeCurrent failed");
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int max_geoms) : impl_(std::make_unique<Impl>()) {
  install_mujoco_handlers();
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl_->ctx == nullptr) throw RuntimeFailure("OSMesaCreateContextExt(RGBA, depth 24) failed");
  impl_->os_buffer.assign(16 * 16 * 4, 0);
  impl_->make_current();
  mjr_defaultContext(&impl_->con);
  mjr_makeContext(m, &impl_->con, mjFONTSCALE_100);
  impl_->have_con = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
  if (impl_->con.currentBuffer != mjFB_OFFSCREEN)
    throw RuntimeFailure("MuJoCo offscreen buffer not available in the OSMesa context");
  impl_->width = impl_->con.offWidth;
  impl_->height = impl_->con.offHeight;
  mjv_defaultScene(&impl_->scn);
  mjv_makeScene(m, &impl_->scn, max_geoms);
  impl_->have_scn = true;
}

OffscreenRenderer::~OffscreenRenderer() {
  if (impl_->ctx != nullptr) OSMesaMakeCurrent(impl_->ctx, impl_->os_buffer.data(), GL_UNSIGNED_BYTE, 16, 16);
  if (impl_->have_scn) mjv_freeScene(&impl_->scn);
  if (impl_->have_con) mjr_freeContext(&impl_->con);
  if (impl_->ctx != nullptr) OSMesaDestroyContext(impl_->ctx);
}

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }

void OffscreenRenderer::render(const mjModel* m, mjData* d, int camera_id, RgbFrame& frame, int width, int height) {
  const auto t0 = SteadyClock::now();
  update_scene(m, d, camera_id, impl_->scn);
  impl_->times.draw += seconds_since(t0);
  draw(impl_->scn, frame, width, height);
}

void OffscreenRenderer::draw(mjvScene& scene, RgbFrame& frame, int width, int height) {
  const int w = width > 0 ? width : impl_->width;
  const int h = height > 0 ? height : impl_->height;
  if (w > impl_->width || h > impl_->height)
    throw RuntimeFailure("render: " + std::to_string(w) + "x" + std::to_string(h) + " exceeds the offscreen buffer " +
                         std::to_string(impl_->width) + "x" + std::to_string(impl_->height));
  const auto t0 = SteadyClock::now();
  impl_->make_current();
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
  const mjrRect viewport{0, 0, w, h};
  mjr_render(viewport, &scene, &impl_->con);
  const auto t1 = SteadyClock::now();
  impl_->times.draw += std::chrono::duration<double>(t1 - t0).count();
  frame.width = w;
  frame.height = h;
  // The time here is mostly llvmpipe finishing the draw: glReadPixels waits for it.
  read_rgb(viewport, frame);
  impl_->times.readback += seconds_since(t1);
}

void update_scene(const mjModel* m, mjData* d, int camera_id, mjvScene& scene) {
  if (camera_id < 0 || camera_id >= m->ncam) throw RuntimeFailure("render: no camera " + std::to_string(camera_id));
  mjvOption opt;
  mjv_defaultOption(&opt);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FIXED;
  cam.fixedcamid = camera_id;
  mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scene);
}

void OffscreenRenderer::read_rgb(const mjrRect& viewport, RgbFrame& frame) {
  const int w = viewport.width, h = viewport.height;
  const std::size_t row = 3 * static_cast<std::size_t>(w);
  impl_->bottom_up.resize(row * h);
  mjr_readPixels(impl_->bottom_up.data(), nullptr, viewport, &impl_->con);
  // mjr_readPixels returns OpenGL's row order (bottom row first): flip.
  frame.rgb.resize(impl_->bottom_up.size());
  for (int y = 0; y < h; ++y)
    std::memcpy(frame.rgb.data() + row * y, impl_->bottom_up.data() + row * (h - 1 - y), row);
}

void OffscreenRenderer::upload_texture(const mjModel* m, int texid) {
  const auto t0 = SteadyClock::now();
  impl_->make_current();
  mjr_uploadTexture(m, &impl_->con, texid);
  impl_->times.upload += seconds_since(t0);
}

void OffscreenRenderer::upload_texture_region(const mjModel* m, int texid, int x0, int y0, int x1, int y1) {
  if (texid < 0 || texid >= m->ntex || m->tex_type[texid] != mjTEXTURE_2D)
    throw RuntimeFailure("upload_texture_region: texture " + std::to_string(texid) + " is not a 2D texture");
  const int tw = m->tex_width[texid], th = m->tex_height[texid];
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, tw);
  y1 = std::min(y1, th);
  if (x1 <= x0 || y1 <= y0) return;
  const std::size_t first = 3 * (static_cast<std::size_t>(y0) * tw + static_cast<std::size_t>(x0));
  upload_texels(texid, x0, y0, x1, y1, m->tex_rgb + m->tex_adr[texid] + first, tw);
}

void OffscreenRenderer::upload_texels(int texid, int x0, int y0, int x1, int y1, const unsigned char* rgb,
                                      int row_texels) {
  const auto t0 = SteadyClock::now();
  impl_->make_current();
  // Only the changed rows and columns of level 0; the mipmaps are rebuilt
  // from it, as mjr_uploadTexture does after its full upload.
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, impl_->con.texture[texid]);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // `rgb` is the region's first texel: no skipped pixels or rows. (Telling
  // the two layouts apart by row_texels == x1 - x0 read a full-width region
  // of the whole texture from its row 0: a wrong photo after a resume.)
  glPixelStorei(GL_UNPACK_ROW_LENGTH, row_texels);
  glTexSubImage2D(GL_TEXTURE_2D, 0, x0, y0, x1 - x0, y1 - y0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glGenerateMipmap(GL_TEXTURE_2D);
  impl_->times.upload += seconds_since(t0);
}

const RenderTimes& OffscreenRenderer::times() const { return impl_->times; }

}  // namespace sfrida::sim
