// Real2Sim2Real on the MuJoCo twin: for a soft and a stiff brush spec, paint
// a small calibration set, photograph it with the twin's top camera, register,
// cut out and fit; the fitted model must beat the default model on the
// held-out strokes. Both numbers are printed for each brush.
#include <gtest/gtest.h>

#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/calibration/calibrate.hpp"
#include "sfrida/calibration/calibrate_strokes.hpp"
#include "sfrida/calibration/calibrate_twin.hpp"
#include "sfrida/capture/registration.hpp"

namespace sfrida::sim {
namespace {

std::filesystem::path models() { return std::filesystem::path(SFRIDA_SOURCE_DIR) / "models"; }

CalibrationGrid small_grid() {
  CalibrationGrid g;
  g.lengths = {0.015, 0.03, 0.045};
  g.bends = {0.0, 0.006};
  g.depths = {0.2, 0.5, 0.8};
  return g;
}

TEST(CalibrationTwin, TopCameraPhotoOfTheBlankCanvasRegisters) {
  const planner::Plan plan = make_calibration_plan(small_grid());
  TwinPainterOptions o;
  o.models_dir = models();
  TwinPainter painter(models() / "brushes" / "round_8mm.json", plan, o);
  const Image photo = painter.photograph();
  const Registration reg = estimate_registration(photo, plan.canvas);
  EXPECT_EQ(reg.marker_ids.size(), 4u);
  std::printf("twin top camera %dx%d: registration residual %.3f mm over %zu markers\n", photo.width, photo.height,
              reg.rms_residual * 1e3, reg.marker_ids.size());
  EXPECT_LT(reg.rms_residual, 0.5e-3);
}

class CalibrationTwinBrush : public ::testing::TestWithParam<const char*> {};

TEST_P(CalibrationTwinBrush, FittedModelBeatsTheDefaultOnHeldOutStrokes) {
  const auto spec_file = models() / "brushes" / (std::string(GetParam()) + ".json");
  const BrushSpec spec = read_brush_spec(spec_file);
  CalibrationGrid grid = small_grid();
  grid.brush = spec.name;
  const planner::Plan plan = make_calibration_plan(grid);
  TwinPainterOptions o;
  o.models_dir = models();
  TwinPainter painter(spec_file, plan, o);
  planner::BrushModel initial = planner::read_brush_model(models() / "brush_model.json");
  initial.brush = spec.name;
  CalibrationOptions opt;
  opt.batch_size = 9;
  opt.fit.max_iterations = 20;
  const CalibrationRun run = run_calibration(painter, plan, initial, opt);
  const auto& f = run.fit;
  std::printf("%s: held-out mean IoU default %.3f -> fitted %.3f; soft IoU %.3f -> %.3f; SSIM %.3f -> %.3f; "
              "width(0.2) %.2f mm, width(0.8) %.2f mm\n",
              GetParam(), f.mean_iou_before, f.mean_iou_after, f.mean_soft_iou_before, f.mean_soft_iou_after,
              f.mean_ssim_before, f.mean_ssim_after, f.model.width_at(0.2) * 1e3, f.model.width_at(0.8) * 1e3);
  EXPECT_GT(f.mean_iou_after, f.mean_iou_before);
  // The planner's model can represent the twin's strokes (docs/calibration.md#measured-on-the-twin):
  // measured 0.807 (soft tuft, whose touch-down splays) and 0.887 (stiff) on this set
  // with the squares and the checkerboard order (0.768 / 0.889 in row order; 0.688 /
  // 0.880 while the servos rang; 0.700 / 0.876 with version 1's nine parameters).
  EXPECT_GE(f.mean_soft_iou_after, spec.name == "round_8mm_stiff" ? 0.85 : 0.77);
  EXPECT_LT(f.loss_after, f.loss_before);
  // Placement on the held-out strokes (docs/twin.md#stroke-shape): the paint's
  // centroid against the fitted model's, the issue's <= 1 mm on average. Measured
  // 3.05 -> 0.42 mm (soft; largest 1.17) and 0.87 -> 0.29 mm (stiff; largest 0.34).
  std::printf("%s: held-out placement mean %.2f -> %.2f mm, largest %.2f mm\n", GetParam(), f.mean_offset_before * 1e3,
              f.mean_offset_after * 1e3, f.max_offset_after * 1e3);
  EXPECT_LT(f.mean_offset_after, f.mean_offset_before);
  EXPECT_LE(f.mean_offset_after, 1.0e-3);

  // The same photos fitted with the robust loss (docs/calibration.md#the-fit),
  // which sharpens the edges that the squares blur: measured 0.860 (soft)
  // and 0.890 (stiff).
  BrushFitOptions robust = opt.fit;
  robust.loss = FitLoss::robust;
  const BrushFitResult r = fit_brush_model(run.data, initial, robust);
  std::printf("%s: held-out soft IoU with the squares %.3f, robust %.3f\n", GetParam(), f.mean_soft_iou_after,
              r.mean_soft_iou_after);
  EXPECT_GE(r.mean_soft_iou_after, f.mean_soft_iou_after + (spec.name == "round_8mm_soft" ? 0.02 : 0.0));
  int painted = 0;
  for (const auto& c : run.data.cutouts) painted += c.area > 0.0 ? 1 : 0;
  EXPECT_EQ(painted, static_cast<int>(plan.strokes.size())) << "every stroke must leave paint";
}

INSTANTIATE_TEST_SUITE_P(SoftAndStiff, CalibrationTwinBrush, ::testing::Values("round_8mm_soft", "round_8mm_stiff"));

}  // namespace
}  // namespace sfrida::sim
