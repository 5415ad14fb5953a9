// The calibration pipeline without the twin: the calibration set painted by
// the planner's renderer with a known "true" brush model, photographed by a
// tilted pinhole camera, registered, cut out and fitted. The fit must recover
// the model well enough to beat the default model on held-out strokes.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sfrida/core/error.hpp"
#include "sfrida/calibration/calibrate.hpp"
#include "sfrida/calibration/calibrate_strokes.hpp"

namespace sfrida::sim {
namespace {

planner::BrushModel truth_model() {
  planner::BrushModel m;
  m.width_min = 0.0022;
  m.width_max = 0.0065;
  m.width_gamma = 1.6;
  m.edge_softness = 0.0003;
  m.opacity = 0.8;
  m.depletion = 8.0;
  m.length_gain = 1.1;
  m.length_offset = 0.002;
  m.bend_gain = 0.8;
  m.start_offset = -0.001;  // paint lands 1 mm behind the planned start
  m.start_depth = 0.5;      // and wide: the tuft lands splayed
  return m;
}

TEST(CalibrationStrokes, DefaultGridFitsWithoutOverlaps) {
  const planner::Plan plan = make_calibration_plan({});
  // The 4 x 3 x 4 grid of `sfrida calibrate --grid-size 4x3x4` is the default one.
  EXPECT_EQ(make_calibration_plan(calibration_grid_of_size(4, 3, 4)), plan);
  EXPECT_THROW((void)calibration_grid_of_size(9, 3, 4), InputError);
  EXPECT_THROW((void)calibration_grid_of_size(4, 0, 4), InputError);
  EXPECT_EQ(plan.strokes.size(), 48u);
  EXPECT_NO_THROW(check_calibration_layout(plan, 0.0055, {}, "grid"));
  for (const auto& s : plan.strokes) {
    EXPECT_GE(s.x, 0.0);
    EXPECT_LE(s.x + s.length, plan.canvas.width);
  }
  CalibrationGrid too_many;
  too_many.lengths = {0.09, 0.095, 0.1};
  too_many.depths = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  EXPECT_THROW((void)make_calibration_plan(too_many), InputError);
  planner::Plan overlapping = plan;
  overlapping.strokes[1] = overlapping.strokes[0];
  EXPECT_THROW(check_calibration_layout(overlapping, 0.0055, {}, "grid"), InputError);
}

TEST(CalibrationOptions, OutsideTheirRangesAreInputErrors) {
  EXPECT_NO_THROW(validate(CalibrationOptions{}));
  CalibrationOptions o;
  o.fit.heldout_fraction = 1.0;
  EXPECT_THROW(validate(o), InputError);
  o = {};
  o.batch_size = 0;
  EXPECT_THROW(validate(o), InputError);
  o = {};
  o.width_px = 4096;
  EXPECT_THROW(validate(o), InputError);
}

TEST(CalibrationFit, RecoversAKnownModelThroughATiltedCamera) {
  CalibrationGrid grid;
  grid.lengths = {0.015, 0.03, 0.045};
  grid.depths = {0.2, 0.5, 0.8, 0.95};
  const planner::Plan plan = make_calibration_plan(grid);
  PinholeCamera cam;
  cam.centre_C = {0.16, 0.07, 0.36};
  cam.focal_px = 900.0;
  cam.width = 1000;
  cam.height = 800;
  ModelPainter painter(plan.canvas, truth_model(), cam, 1016, 0.01, 3);
  CalibrationOptions opt;
  opt.width_px = 512;
  opt.batch_size = 12;
  const CalibrationRun run = run_calibration(painter, plan, planner::BrushModel{}, opt);
  const auto& f = run.fit;
  std::printf("model painter: held-out IoU default %.3f -> fitted %.3f, SSIM %.3f -> %.3f, loss %.5f -> %.5f, %d it\n",
              f.mean_iou_before, f.mean_iou_after, f.mean_ssim_before, f.mean_ssim_after, f.loss_before, f.loss_after,
              f.iterations);
  std::printf("fitted: wmin %.4f wmax %.4f gamma %.2f edge %.5f opacity %.3f depletion %.2f lgain %.3f loff %.4f bend %.2f"
              " start offset %.4f start depth %.2f end depth %.2f\n",
              f.model.width_min, f.model.width_max, f.model.width_gamma, f.model.edge_softness, f.model.opacity,
              f.model.depletion, f.model.length_gain, f.model.length_offset, f.model.bend_gain, f.model.start_offset,
              f.model.start_depth, f.model.end_depth);
  EXPECT_EQ(f.heldout.size(), 9u);
  EXPECT_LT(f.loss_after, f.loss_before);
  EXPECT_GT(f.mean_iou_after, f.mean_iou_before + 0.05);
  EXPECT_GT(f.mean_iou_after, 0.85);
  EXPECT_NEAR(f.model.width_max, truth_model().width_max, 0.1 * truth_model().width_max);
  EXPECT_NEAR(f.model.opacity, truth_model().opacity, 0.08);
  // Measured: -1.0 mm and 0.50.
  EXPECT_NEAR(f.model.start_offset, truth_model().start_offset, 0.25e-3);
  EXPECT_NEAR(f.model.start_depth, truth_model().start_depth, 0.05);
  for (double rms : run.registration_rms) EXPECT_LT(rms, 0.3e-3);
  // Placement: the truth's footprint starts 1 mm early (and differs in width
  // and press), so the default model's lies ahead of the paint; the fitted
  // one's on it. Measured 0.692 -> 0.023 mm, along -0.237 mm before.
  double along_before = 0.0;
  for (const auto& s : f.heldout_before) along_before += s.offset_along / static_cast<double>(f.heldout_before.size());
  std::printf("held-out placement mean %.3f -> %.3f mm (along %.3f mm before)\n", f.mean_offset_before * 1e3,
              f.mean_offset_after * 1e3, along_before * 1e3);
  EXPECT_LT(along_before, -0.1e-3);
  EXPECT_GT(f.mean_offset_before, 0.4e-3);
  EXPECT_LT(f.mean_offset_after, 0.1e-3);
}

TEST(CalibrationFit, ModelVersionThreeRecoversTheDragThatVersionTwoCannotFit) {
  // A truth model with the version 3 terms: a drag that fills the inside of
  // short bent strokes and a blob at touch-down. Version 3 fits them; version
  // 2 leaves them neutral and matches the held-out strokes less well.
  planner::BrushModel truth = truth_model();
  truth.trail_length = 0.006;
  truth.touchdown_width = 1.3;
  truth.touchdown_length = 0.004;
  CalibrationGrid grid;
  grid.lengths = {0.015, 0.03, 0.045};
  grid.depths = {0.2, 0.5, 0.8, 0.95};
  const planner::Plan plan = make_calibration_plan(grid);
  PinholeCamera cam;
  cam.centre_C = {0.127, 0.1016, 0.36};
  cam.focal_px = 900.0;
  cam.width = 1000;
  cam.height = 800;
  ModelPainter painter(plan.canvas, truth, cam, 1016, 0.01, 3);
  CalibrationOptions opt;
  opt.width_px = 512;
  opt.batch_size = 12;
  opt.fit.model_version = 2;
  const BrushFitResult v2 = run_calibration(painter, plan, planner::BrushModel{}, opt).fit;
  opt.fit.model_version = 3;
  const BrushFitResult v3 = run_calibration(painter, plan, planner::BrushModel{}, opt).fit;
  std::printf("drag truth: held-out soft IoU version 2 %.3f (%d parameters), version 3 %.3f (%d); fitted trail %.4f m, "
              "touch-down %.2f over %.4f m, bend limit %.4f m\n",
              v2.mean_soft_iou_after, v2.fitted_parameters, v3.mean_soft_iou_after, v3.fitted_parameters,
              v3.model.trail_length, v3.model.touchdown_width, v3.model.touchdown_length, v3.model.trail_bend_limit);
  EXPECT_EQ(v2.fitted_parameters, 13);
  EXPECT_EQ(v3.fitted_parameters, 18);
  // Version 2 keeps the version 3 terms where they start.
  EXPECT_EQ(v2.model.trail_length, 0.0);
  EXPECT_EQ(v2.model.touchdown_width, 1.0);
  // The drag is kept at the set's largest bend.
  EXPECT_EQ(v3.model.trail_bend_limit, 0.006);
  EXPECT_NEAR(v3.model.trail_length, truth.trail_length, 0.5e-3);  // measured 6.0 mm
  EXPECT_GT(v3.mean_soft_iou_after, v2.mean_soft_iou_after + 0.015);  // measured 0.935 -> 0.971
}

}  // namespace
}  // namespace sfrida::sim
