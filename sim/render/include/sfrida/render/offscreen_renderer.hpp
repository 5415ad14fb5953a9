#pragma once
/// Off-screen rendering of a MuJoCo model through OSMesa (no display, no GPU,
/// never libEGL): an OSMesa context made current, MuJoCo's offscreen buffer of
/// the size in <visual><global offwidth offheight>, and RGB read-back.
#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

namespace sfrida::sim {

/// An 8-bit RGB frame, rows top-down (row 0 is the top of the picture).
struct RgbFrame {
  int width{}, height{};
  std::vector<unsigned char> rgb{};  ///< size 3 * width * height
};

/// Wall time spent in each stage of the renderer [s], summed over its calls
/// (the breakdown of a painting run, docs/performance.md). Wall times vary
/// run to run: reports keep them out of report.json.
struct RenderTimes {
  double upload{};    ///< textures pushed to GL
  double draw{};      ///< mjv_updateScene + mjr_render
  double readback{};  ///< mjr_readPixels and the row flip
  RenderTimes& operator+=(const RenderTimes& o) {
    upload += o.upload;
    draw += o.draw;
    readback += o.readback;
    return *this;
  }
};

/// Fills `scene` (made by mjv_makeScene for `m`) with what fixed camera
/// `camera_id` sees at the state in `d`, with MuJoCo's default visual options:
/// the CPU half of render(), which needs no GL context. Throws RuntimeFailure
/// for a camera the model does not have.
void update_scene(const mjModel* m, mjData* d, int camera_id, mjvScene& scene);

/// Owns one OSMesa context and MuJoCo's rendering context for one model.
/// Not thread-safe; the context is made current on the calling thread by
/// every call. Frames are deterministic for the same model and state.
class OffscreenRenderer {
 public:
  /// Creates the context (RGBA, 24-bit depth) and mjr_makeContext for `m`.
  /// Throws RuntimeFailure when OSMesa or MuJoCo cannot make it.
  explicit OffscreenRenderer(const mjModel* m, int max_geoms = 4000);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;   ///< offscreen width [px] (model's offwidth)
  int height() const;  ///< offscreen height [px] (model's offheight)

  /// Renders fixed camera `camera_id` of the model at the state in `d`
  /// (d must have been through mj_forward or mj_step) into `frame`, at
  /// width x height pixels (each at most the offscreen size; <= 0: full size).
  void render(const mjModel* m, mjData* d, int camera_id, RgbFrame& frame, int width = 0, int height = 0);

  /// Draws a scene made by update_scene (for any model this renderer's
  /// context was made from) into `frame`, as render() does. The scene is
  /// only read; it may have been filled on another thread.
  void draw(mjvScene& scene, RgbFrame& frame, int width = 0, int height = 0);

  /// Pushes texture `texid` of `m` (m->tex_rgb changed) to the GL context.
  void upload_texture(const mjModel* m, int texid);
  /// Pushes texels [x0, x1) x [y0, y1) of 2D texture `texid` (column x, row y
  /// of m->tex_rgb) and rebuilds its mipmaps: the same texture as
  /// upload_texture when only that region changed. The region is clipped to
  /// the texture. Throws RuntimeFailure when `texid` is not a 2D texture.
  void upload_texture_region(const mjModel* m, int texid, int x0, int y0, int x1, int y1);

  /// Pushes texels [x0, x1) x [y0, y1) of 2D texture `texid` from `rgb`, the
  /// region's first texel (column x0, row y0), whose rows are `row_texels`
  /// apart (>= x1 - x0: the region's own rows, or a whole texture's).
  /// The region must lie inside the texture.
  void upload_texels(int texid, int x0, int y0, int x1, int y1, const unsigned char* rgb, int row_texels);

  /// Where this renderer's time went so far.
  const RenderTimes& times() const;

 private:
  void read_rgb(const mjrRect& viewport, RgbFrame& frame);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sfrida::sim
