#pragma once
/// What the tuft's contacts do to the paint in one simulation step
/// (docs/twin.md#paint-transfer): bristles in a well, the water or on the rag
/// reload, rinse or wipe; the bristles on the canvas wet their contact patch
/// and exchange paint with it by how far the tuft slid. Reads only the
/// contacts it is given, so it can run beside the physics (PaintThread).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "sfrida/twin/contact_patch.hpp"
#include "sfrida/twin/paint_buffer.hpp"
#include "sfrida/twin/paint_load.hpp"

namespace sfrida::sim {

/// The tuft's contacts in one step, per bristle, from MuJoCo's contact list.
struct TuftContacts {
  std::vector<double> f_canvas;               ///< normal force on the canvas [N]
  std::vector<Eigen::Vector2d> p_canvas;      ///< force-weighted sum of its contact points in C [N m]
  std::vector<int> in_well;                   ///< well index or -1
  std::vector<char> in_water, on_rag;         ///< 1 where the bristle touches them
  std::vector<Eigen::Vector2d> touch_points;  ///< every bristle-canvas contact point in C [m]
  /// Sized for `bristles`, nothing touching.
  void clear(std::size_t bristles);
};

/// What the paint did over the steps of a segment.
struct SegmentPaint {
  long contact_steps{};  ///< steps with at least one bristle on the canvas
  double max_force{};    ///< largest total normal force on the canvas [N]
  double deposited{};    ///< [coat·m²]
  double picked_up{};    ///< [coat·m²]
  double seconds{};      ///< wall time the steps took
};

class PaintDeposition {
 public:
  /// `paint` and `load` are the twin's; they must outlive this.
  PaintDeposition(PaintBuffer& paint, BrushLoad& load, const PaintParams& params, std::vector<KsColor> well_ks,
                  double patch_margin);
  PaintDeposition(const PaintDeposition&) = delete;
  PaintDeposition& operator=(const PaintDeposition&) = delete;

  /// One step of length `h` [s] that ended at sim time `now`, in a pass over
  /// the canvas that started at `pass_start`; adds to `segment`.
  void step(const TuftContacts& contacts, double h, double now, double pass_start, SegmentPaint& segment);

  /// The slide's memory (in checkpoints): per bristle, whether it touched the
  /// canvas in the last step, and its force centroid then [m].
  std::vector<char>& touched() { return touched_; }
  std::vector<Eigen::Vector2d>& centroid() { return centroid_; }
  const std::vector<char>& touched() const { return touched_; }
  const std::vector<Eigen::Vector2d>& centroid() const { return centroid_; }

 private:
  double tuft_slide(const TuftContacts& contacts);
  PaintBuffer& paint_;
  BrushLoad& load_;
  PaintParams params_;
  std::vector<KsColor> well_ks_;
  double patch_margin_;  // [m]
  std::vector<char> touched_;
  std::vector<Eigen::Vector2d> centroid_;
  std::vector<TexelSpan> patch_texels_;  // reused
};

}  // namespace sfrida::sim
