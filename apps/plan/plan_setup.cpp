// The planner options and run shared by `sfrida plan` and `sfrida paint`.
#include "plan/plan_setup.hpp"

#include "common/stop_signal.hpp"

#include <chrono>
#include <cmath>
#include <map>

#include "common/cli_common.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/core/report.hpp"
#include "sfrida/objective/image_losses.hpp"
#include "sfrida/stroke/palette.hpp"
#include "sfrida/stroke/plan.hpp"

namespace sfrida::app {
namespace {

using Clock = std::chrono::steady_clock;

// Term names keyed in report objects; a repeated name gets a "#2" suffix.
std::vector<std::string> term_keys(const planner::Objective& objective) {
  std::vector<std::string> keys;
  std::map<std::string, int> seen;
  for (const auto& e : objective.entries()) {
    const std::string n = e.term->name();
    const int count = ++seen[n];
    keys.push_back(count == 1 ? n : n + "#" + std::to_string(count));
  }
  return keys;
}

nlohmann::json sample_json(const planner::LossSample& s, const std::vector<std::string>& keys) {
  nlohmann::json terms = nlohmann::json::object();
  for (std::size_t i = 0; i < keys.size() && i < s.terms.size(); ++i) terms[keys[i]] = s.terms[i];
  return {{"iteration", s.iteration}, {"total", s.total}, {"terms", terms}};
}

}  // namespace

BendLimit max_bend_for(const PlanCli& cli, const planner::BrushModel& model) {
  if (cli.max_bend_mm) return {*cli.max_bend_mm * 1e-3, "--max-bend"};
  // A calibrated model was fitted on bends up to trail_bend_limit; past them
  // it extrapolates, and the twin's strongly bent strokes do not follow it
  // (docs/planner.md#the-strokes-the-model-knows).
  if (model.calibration)
    return {std::min(model.trail_bend_limit, planner::StrokeLimits::max_bend), "the calibrated stroke model's bends"};
  return {planner::StrokeLimits::max_bend, "the stroke limits"};
}

std::shared_ptr<PlanCli> add_plan_options(CLI::App* cmd) {
  auto cli = std::make_shared<PlanCli>();
  cmd->add_option("--target", cli->target, "target image (PNG, JPEG, ...), resized to the planner raster");
  using L = planner::PlanLimits;
  cmd->add_option("--strokes", cli->strokes, "number of strokes, " + L::strokes.help())->capture_default_str();
  cmd->add_option("--iters", cli->iterations, "optimization iterations, " + L::iterations.help())
      ->capture_default_str();
  auto* k = cmd->add_option("--palette-size", cli->palette_size, "colors of the k-means palette, " +
                                                                     L::palette_size.help())
                ->capture_default_str();
  auto* pf = cmd->add_option("--palette", cli->palette_file, "fixed palette file (sfrida.palette v1)");
  k->excludes(pf);
  cmd->add_option("--seed", cli->seed, "random seed (same seed, same plan)")->capture_default_str();
  cmd->add_option("--width", cli->width, "planner raster width in pixels, " + L::width_px.help())
      ->capture_default_str();
  cmd->add_option("--brush-model", cli->brush_model_file,
                  "stroke model (sfrida.brush_model v1, e.g. DIR/brush_model.json of sfrida calibrate); "
                  "default: the built-in model = models/brush_model.json");
  cmd->add_option("--w-target", cli->w_target, "weight of the target's L2 term, " + planner::ObjectiveLimits::weight.help())
      ->capture_default_str();
  cmd->add_option("--w-structure", cli->w_structure,
                  "weight of the target's multi-scale SSIM term, " + planner::ObjectiveLimits::weight.help())
      ->capture_default_str();
  cmd->add_option("--lr-scale", cli->lr_scale, "factor on every learning rate (FRIDA's 0.2), " + L::lr_scale.help())
      ->capture_default_str();
  cmd->add_option("--max-bend", cli->max_bend_mm,
                  "largest |bend| of a planned stroke [mm], 0..30 (and at most its length); default: the largest bend "
                  "a calibrated --brush-model was fitted on, else 30")
      ->check(CLI::Range(0.0, 1e3 * planner::StrokeLimits::max_bend));
  cmd->add_option("--threads", cli->threads, "renderer threads, 0 = all (results do not depend on it)")
      ->capture_default_str();
  cli->guidance = add_guidance_options(cmd);
  return cli;
}

PlanSetup prepare_plan(const PlanCli& cli, const std::string& command) {
  const auto t_start = Clock::now();
  // 1. Every option, before reading anything.
  using L = planner::PlanLimits;
  const std::string who = "sfrida " + command;
  require_integer_in_range(cli.strokes, L::strokes, who, "--strokes");
  require_integer_in_range(cli.iterations, L::iterations, who, "--iters");
  require_integer_in_range(cli.palette_size, L::palette_size, who, "--palette-size");
  require_integer_in_range(cli.width, L::width_px, who, "--width");
  require_integer_in_range(cli.threads, L::threads, who, "--threads");
  require_in_range(cli.w_target, planner::ObjectiveLimits::weight, who, "--w-target");
  require_in_range(cli.w_structure, planner::ObjectiveLimits::weight, who, "--w-structure");
  require_in_range(cli.lr_scale, L::lr_scale, who, "--lr-scale");
  const bool guided = has_guidance(*cli.guidance);
  if (cli.target.empty() && !guided)
    throw InputError(who, "inputs", "give --target IMAGE or at least one guidance input");

  PlanSetup s;
  s.options.strokes = static_cast<int>(cli.strokes);
  s.options.iterations = static_cast<int>(cli.iterations);
  s.options.palette_size = static_cast<int>(cli.palette_size);
  s.options.seed = cli.seed;
  s.options.width_px = static_cast<int>(cli.width);
  s.options.threads = static_cast<int>(cli.threads);
  s.options.lr_scale = cli.lr_scale;
  s.raster = CanvasRaster::with_width(s.options.canvas, s.options.width_px);

  // 2. Every input file.
  if (!cli.brush_model_file.empty())
    s.model = read_json_input(cli.brush_model_file, [&] { return planner::read_brush_model(cli.brush_model_file); });
  s.options.brush = s.model.brush;
  s.bend_limit = max_bend_for(cli, s.model);
  s.options.max_bend = s.bend_limit.max_bend;
  if (!cli.palette_file.empty())
    s.options.fixed_palette = read_json_input(cli.palette_file, [&] { return planner::read_palette(cli.palette_file); });
  if (!cli.target.empty()) {
    s.target = read_image(cli.target, s.raster.width_px, s.raster.height_px);
    s.options.color_source = *s.target;
    if (cli.w_target > 0.0) s.objective.add(std::make_shared<planner::TargetL2Term>(*s.target), cli.w_target, cli.target);
    if (cli.w_structure > 0.0)
      s.objective.add(std::make_shared<planner::TargetStructureTerm>(*s.target), cli.w_structure, cli.target);
  }
  s.guidance = add_guidance_terms(*cli.guidance, s.raster, s.options.seed, s.objective, who);
  if (s.objective.empty())
    throw InputError(who, "--w-target = 0", "every objective weight is 0: nothing to optimize");
  s.background = initial_canvas(*cli.guidance, s.raster, s.guidance);
  validate(s.options);
  s.read_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  return s;
}

planner::PlanResult run_planner(const PlanSetup& setup, bool quiet) {
  ProgressBar bar("plan", setup.options.iterations, progress_wanted(quiet));
  planner::PlanResult result = planner::optimize_plan(setup.objective, setup.options, setup.model, setup.background,
                                    [&](int done, int, double loss) {
                                      throw_if_stopped("while planning, at iteration " + std::to_string(done) +
                                                       " (no plan written)");
                                      bar.update(done, "loss " + format_number(std::round(loss * 1e6) / 1e6));
                                    });
  bar.finish();
  return result;
}

nlohmann::json image_metrics(const Image& a, const Image& target) {
  return {{"ssim", planner::ssim(a, target)}, {"l1", planner::mean_l1(a, target)}};
}

nlohmann::json plan_report(const PlanCli& cli, const PlanSetup& setup, const planner::PlanResult& result) {
  const planner::PlanOptions& opt = setup.options;
  const auto keys = term_keys(setup.objective);
  nlohmann::json report = report_header("plan");
  report["seed"] = opt.seed;
  report["inputs"] = {{"target", cli.target},
                      {"palette", cli.palette_file},
                      {"brush_model", cli.brush_model_file.empty() ? "(built-in default = models/brush_model.json)"
                                                                   : cli.brush_model_file},
                      {"guidance", has_guidance(*cli.guidance)}};
  if (!setup.guidance.init.empty())
    report["inputs"]["init"] = {{"file", setup.guidance.init},
                                {"registered", setup.guidance.init_markers > 0},
                                {"markers", setup.guidance.init_markers},
                                {"registration_rms_m", setup.guidance.init_rms_m}};
  report["options"] = {{"strokes", opt.strokes},       {"iterations", opt.iterations},
                       {"palette_size", opt.palette_size}, {"fixed_palette", !opt.fixed_palette.empty()},
                       {"width_px", setup.raster.width_px}, {"height_px", setup.raster.height_px},
                       {"lr_scale", opt.lr_scale},     {"threads", opt.threads},
                       {"max_bend_m", opt.max_bend},   {"max_bend_from", setup.bend_limit.from},
                       {"w_target", cli.w_target},     {"w_structure", cli.w_structure}};
  auto objectives = nlohmann::json::array();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto& e = setup.objective.entries()[i];
    objectives.push_back({{"term", keys[i]}, {"weight", e.weight}, {"input", e.input}});
  }
  report["objective"] = objectives;
  auto curve = nlohmann::json::array();
  for (const auto& s : result.curve) curve.push_back(sample_json(s, keys));
  report["loss"] = {{"initial", sample_json(result.curve.front(), keys)},
                    {"final", sample_json(result.curve.back(), keys)},
                    {"curve", curve}};
  if (setup.target) {
    report["metrics"] = {{"planned_vs_target", image_metrics(result.planned, *setup.target)},
                         {"initial_vs_target", image_metrics(result.initial, *setup.target)}};
  }
  auto palette = nlohmann::json::array();
  for (const auto& c : result.plan.palette) palette.push_back({c.r, c.g, c.b});
  report["palette"] = palette;
  return report;
}

void write_plan_files(const std::filesystem::path& out, const planner::PlanResult& result) {
  planner::write_plan(out / "plan.json", result.plan);
  write_png(out / "planned.png", result.planned);
}

}  // namespace sfrida::app
