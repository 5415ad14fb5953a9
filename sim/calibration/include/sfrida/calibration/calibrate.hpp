#pragma once
/// Real2Sim2Real calibration (DESIGN): paint the calibration set in batches,
/// photograph and register the canvas after each, cut the strokes out, fit
/// the stroke model, score it on held-out strokes, and write the run folder.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sfrida/core/range.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/calibration/brush_fit.hpp"
#include "sfrida/calibration/drag_trail_fit.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/calibration/calibrate_painter.hpp"
#include "sfrida/capture/registration.hpp"

namespace sfrida::sim {

/// The ranges of the calibration options: validate() checks
/// CalibrationOptions against them, TwinPainter its photo width, and
/// `sfrida calibrate` checks and documents its options with them.
struct CalibrationLimits {
  static constexpr Range width_px{128, 2048};               ///< CalibrationOptions::width_px
  static constexpr Range batch_size{1, 1000};               ///< CalibrationOptions::batch_size
  static constexpr Range iterations{0, 500};                ///< BrushFitOptions::max_iterations
  static constexpr Range heldout_fraction{0.0, 1.0, true, true};  ///< BrushFitOptions::heldout_fraction
  static constexpr Range photo_width_px{200, 4000};         ///< the top camera's photo [px]
};

struct CalibrationOptions {
  int width_px{512};             ///< raster of registration, cut-outs and fit
  int batch_size{16};            ///< strokes painted between two photos (>= 1)
  double region_margin{0.0055};  ///< cut-out region around each stroke [m]
  BrushFitOptions fit{};
  RegistrationOptions registration{};
  std::filesystem::path failed_photo{};  ///< where a photo that cannot be registered is written (empty: nowhere)
};

struct CalibrationRun {
  planner::Plan plan{};                      ///< the calibration strokes as painted
  planner::BrushModel initial{};             ///< the model before the fit
  CalibrationData data{};
  BrushFitResult fit{};
  std::vector<Image> photos{};      ///< blank canvas, then one per batch
  std::vector<Image> registered{};  ///< the same on the raster
  std::vector<double> registration_rms{};  ///< per photo [m]
  std::string painter{};
  double region_margin{};           ///< as in the options [m]
  double seconds_painting{}, seconds_fitting{};
  /// Twin runs: the brush spec painted with, and its drag trail fitted from
  /// this set (written as DIR/brush.json with the fitted scale).
  std::optional<BrushSpec> brush{};
  std::optional<DragTrailFit> drag_trail{};
};

/// Called with a stage name ("paint", "fit") and progress in it.
using CalibrationProgress = std::function<void(const std::string&, int, int)>;

/// Throws InputError ("calibration options", naming the field and value)
/// when an option is outside its CalibrationLimits range.
void validate(const CalibrationOptions& options);

/// Runs the calibration on `painter` (whose canvas must be blank). Throws
/// InputError for bad options (validate), a bad plan (overlapping strokes)
/// or an unregistrable photo.
CalibrationRun run_calibration(CanvasPainter& painter, const planner::Plan& plan, const planner::BrushModel& initial,
                               const CalibrationOptions& options, const CalibrationProgress& progress = {});

/// The run as a `sfrida.report` (kind "calibrate"): per held-out stroke IoU
/// and SSIM before and after, means, the cut-out measurements, the models.
nlohmann::json calibration_report(const CalibrationRun& run);

/// Writes brush_model.json, report.json, plan.json, photos/*.png,
/// planned_default.png, planned_fitted.png, width_vs_depth.png and
/// heldout_error.png into `dir` (created). `report_extra`'s fields are added
/// to report.json (the program's provenance of the run).
void write_calibration_outputs(const std::filesystem::path& dir, const CalibrationRun& run,
                               const nlohmann::json& report_extra = nlohmann::json::object());

}  // namespace sfrida::sim
