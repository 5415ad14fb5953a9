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

  /// Pushes texture `texid` of `m` (m->tex_rgb changed) to the GL context.
  void upload_texture(const mjModel* m, int texid);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sfrida::sim
