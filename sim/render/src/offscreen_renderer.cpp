#include "sfrida/render/offscreen_renderer.hpp"

#include <GL/osmesa.h>

#include <cstring>
#include <string>

#include "sfrida/core/error.hpp"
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
  mjvOption opt{};
  mjvCamera cam{};
  int width{}, height{};
  bool have_con{false}, have_scn{false};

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
  mjv_defaultOption(&impl_->opt);
  mjv_defaultCamera(&impl_->cam);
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
  if (camera_id < 0 || camera_id >= m->ncam) throw RuntimeFailure("render: no camera " + std::to_string(camera_id));
  const int w = width > 0 ? width : impl_->width;
  const int h = height > 0 ? height : impl_->height;
  if (w > impl_->width || h > impl_->height)
    throw RuntimeFailure("render: " + std::to_string(w) + "x" + std::to_string(h) + " exceeds the offscreen buffer " +
                         std::to_string(impl_->width) + "x" + std::to_string(impl_->height));
  impl_->make_current();
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
  impl_->cam.type = mjCAMERA_FIXED;
  impl_->cam.fixedcamid = camera_id;
  mjv_updateScene(m, d, &impl_->opt, nullptr, &impl_->cam, mjCAT_ALL, &impl_->scn);
  const mjrRect viewport{0, 0, w, h};
  mjr_render(viewport, &impl_->scn, &impl_->con);
  frame.width = w;
  frame.height = h;
  const std::size_t row = 3 * static_cast<std::size_t>(w);
  impl_->bottom_up.resize(row * h);
  mjr_readPixels(impl_->bottom_up.data(), nullptr, viewport, &impl_->con);
  // mjr_readPixels returns OpenGL's row order (bottom row first): flip.
  frame.rgb.resize(impl_->bottom_up.size());
  for (int y = 0; y < h; ++y)
    std::memcpy(frame.rgb.data() + row * y, impl_->bottom_up.data() + row * (h - 1 - y), row);
}

void OffscreenRenderer::upload_texture(const mjModel* m, int texid) {
  impl_->make_current();
  mjr_uploadTexture(m, &impl_->con, texid);
}

}  // namespace sfrida::sim
