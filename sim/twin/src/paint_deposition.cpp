#include "sfrida/twin/paint_deposition.hpp"

#include <algorithm>

#include "sfrida/core/stopwatch.hpp"
#include "sfrida/twin/paint_transfer.hpp"

namespace sfrida::sim {

void TuftContacts::clear(std::size_t bristles) {
  f_canvas.assign(bristles, 0.0);
  p_canvas.assign(bristles, Eigen::Vector2d::Zero());
  in_well.assign(bristles, -1);
  in_water.assign(bristles, 0);
  on_rag.assign(bristles, 0);
  touch_points.clear();
}

PaintDeposition::PaintDeposition(PaintBuffer& paint, BrushLoad& load, const PaintParams& params,
                                 std::vector<KsColor> well_ks, double patch_margin)
    : paint_(paint),
      load_(load),
      params_(params),
      well_ks_(std::move(well_ks)),
      patch_margin_(patch_margin),
      touched_(static_cast<std::size_t>(load.size()), 0),
      centroid_(static_cast<std::size_t>(load.size()), Eigen::Vector2d::Zero()) {}

double PaintDeposition::tuft_slide(const TuftContacts& c) {
  // How far the touching bristles slid over the canvas this step: the mean
  // displacement of the force centroids of the bristles that touched in both
  // steps (a bristle that sticks while the tip moves on slides 0).
  double sum = 0.0;
  int sliding = 0;
  for (std::size_t k = 0; k < c.f_canvas.size(); ++k) {
    const bool touching = c.f_canvas[k] > 0.0;
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    if (touching) p = c.p_canvas[k] / c.f_canvas[k];
    if (touching && touched_[k]) {
      sum += (p - centroid_[k]).norm();
      ++sliding;
    }
    touched_[k] = touching ? 1 : 0;
    centroid_[k] = p;
  }
  return sliding > 0 ? sum / sliding : 0.0;
}

void PaintDeposition::step(const TuftContacts& c, double h, double now, double pass_start, SegmentPaint& segment) {
  auto started = SteadyClock::now();
  double total_force = 0.0;
  for (std::size_t k = 0; k < c.f_canvas.size(); ++k) {
    const int bristle = static_cast<int>(k);
    total_force += c.f_canvas[k];
    if (c.in_well[k] >= 0 && static_cast<std::size_t>(c.in_well[k]) < well_ks_.size())
      load_.reload(bristle, well_ks_[static_cast<std::size_t>(c.in_well[k])], h);
    if (c.in_water[k]) load_.rinse(bristle, h);
    if (c.on_rag[k]) load_.wipe(bristle, h);
  }
  const double slide = tuft_slide(c);
  if (!c.touch_points.empty()) {
    ++segment.contact_steps;
    segment.max_force = std::max(segment.max_force, total_force);
    const ContactPatch patch(c.touch_points, patch_margin_);
    patch.texels(paint_.raster(), patch_texels_);
    const TransferAmounts moved =
        transfer_paint(patch_texels_, transfer_exposure(slide, h, params_), now, pass_start, params_, paint_, load_);
    segment.deposited += moved.deposited;
    segment.picked_up += moved.picked_up;
  }
  lap(started, segment.seconds);
}

}  // namespace sfrida::sim
