#pragma once
/// The planner as `sfrida plan` and `sfrida paint` share it: the plan options,
/// the objective built from them (target terms + guidance terms), the
/// optimization with its progress bar, and plan.json / planned.png / report.json.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "plan/guidance_options.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/objective/objective.hpp"
#include "sfrida/optimize/optimize.hpp"

namespace sfrida::app {

/// Option values of the planner (everything of `sfrida plan` but --out).
struct PlanCli {
  std::string target, palette_file, brush_model_file;
  long long strokes{400}, iterations{400}, palette_size{12}, width{256}, threads{0};
  std::uint64_t seed{0};
  double w_target{1.0}, w_structure{0.02}, lr_scale{0.2};
  std::optional<double> max_bend_mm;  ///< --max-bend; unset: the stroke model's fitted bends
  std::shared_ptr<GuidanceCli> guidance;
};

/// The largest |bend| the planner may give a stroke [m], and where it comes
/// from: --max-bend, else a calibrated model's fitted range
/// (BrushModel::trail_bend_limit), else StrokeLimits::max_bend.
struct BendLimit {
  double max_bend{planner::StrokeLimits::max_bend};
  std::string from{"the stroke limits"};
};
BendLimit max_bend_for(const PlanCli& cli, const planner::BrushModel& model);

/// Adds the planner options (and the guidance options) to `cmd`.
std::shared_ptr<PlanCli> add_plan_options(CLI::App* cmd);

/// Everything the optimizer needs, read and checked.
struct PlanSetup {
  planner::PlanOptions options;
  planner::BrushModel model;
  planner::Objective objective;
  std::optional<Image> target;  ///< at the raster size, when --target was given
  Image background;             ///< --init or white
  CanvasRaster raster;
  GuidanceRecord guidance;      ///< what the guidance inputs were (for report.html)
  BendLimit bend_limit;         ///< options.max_bend and where it comes from
  double read_seconds{};        ///< time to read and check the inputs
};

/// Checks every option and reads every input (InputError naming the bad one);
/// writes nothing. `command` names the subcommand in messages.
PlanSetup prepare_plan(const PlanCli& cli, const std::string& command);

/// Runs the optimizer with a progress bar (unless quiet).
planner::PlanResult run_planner(const PlanSetup& setup, bool quiet);

/// The planner's part of report.json: inputs, options, objective, loss
/// (each term at the start and end), metrics against the target, palette.
nlohmann::json plan_report(const PlanCli& cli, const PlanSetup& setup, const planner::PlanResult& result);

/// Writes DIR/plan.json and DIR/planned.png.
void write_plan_files(const std::filesystem::path& out, const planner::PlanResult& result);

/// SSIM and mean L1 of `a` against `target` (same size).
nlohmann::json image_metrics(const Image& a, const Image& target);

}  // namespace sfrida::app
