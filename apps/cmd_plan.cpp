// `sfrida plan`: plans a painting (FRIDA's optimiser) from a target image
// and/or guidance inputs; writes DIR/plan.json, DIR/planned.png, DIR/report.json.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "cli_common.hpp"
#include "commands.hpp"
#include "guidance_options.hpp"
#include "sfrida/planner/atomic_file.hpp"
#include "sfrida/planner/brush_model.hpp"
#include "sfrida/planner/error.hpp"
#include "sfrida/planner/image_losses.hpp"
#include "sfrida/planner/optimize.hpp"
#include "sfrida/planner/palette.hpp"
#include "sfrida/planner/plan.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct PlanCli {
  std::string target, out, palette_file, brush_model_file;
  long long strokes{400}, iterations{400}, palette_size{12}, width{256}, threads{0};
  std::uint64_t seed{0};
  double w_target{1.0}, w_structure{0.02}, lr_scale{0.2};
  bool quiet{false};
};

// nlohmann reports some malformed numbers (1e999) as out_of_range rather
// than parse_error, which parse_json_file lets through: turn every JSON
// library error of an input file into an InputError that names the file.
template <class Read>
auto read_json_input(const std::string& file, Read&& read) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", std::string("not valid JSON (") + e.what() + ")");
  }
}

void require(bool ok, const std::string& option, const std::string& value, const std::string& reason) {
  if (!ok) throw InputError("sfrida plan", option + " = " + value, reason);
}

void check_int(long long v, long long lo, long long hi, const std::string& option) {
  require(v >= lo && v <= hi, option, std::to_string(v),
          "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void check_weight(double w, const std::string& option) {
  require(std::isfinite(w) && w >= 0.0 && w <= 1e6, option, format_number(w), "must be in [0, 1e6]");
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Term names keyed in report objects; a repeated name gets a "#2" suffix.
std::vector<std::string> term_keys(const Objective& objective) {
  std::vector<std::string> keys;
  std::map<std::string, int> seen;
  for (const auto& e : objective.entries()) {
    const std::string n = e.term->name();
    const int count = ++seen[n];
    keys.push_back(count == 1 ? n : n + "#" + std::to_string(count));
  }
  return keys;
}

nlohmann::json sample_json(const LossSample& s, const std::vector<std::string>& keys) {
  nlohmann::json terms = nlohmann::json::object();
  for (std::size_t i = 0; i < keys.size() && i < s.terms.size(); ++i) terms[keys[i]] = s.terms[i];
  return {{"iteration", s.iteration}, {"total", s.total}, {"terms", terms}};
}

nlohmann::json metrics_json(const Image& a, const Image& target) {
  return {{"ssim", ssim(a, target)}, {"l1", mean_l1(a, target)}};
}

void run_plan(const PlanCli& cli, const GuidanceCli& guidance) {
  const auto t_start = Clock::now();
  // 1. Every option, before reading or writing anything.
  check_int(cli.strokes, 1, 5000, "--strokes");
  check_int(cli.iterations, 0, 10000, "--iters");
  check_int(cli.palette_size, 1, kMaxPaletteColors, "--palette-size");
  check_int(cli.width, 16, 2048, "--width");
  check_int(cli.threads, 0, 256, "--threads");
  check_weight(cli.w_target, "--w-target");
  check_weight(cli.w_structure, "--w-structure");
  require(std::isfinite(cli.lr_scale) && cli.lr_scale > 0.0 && cli.lr_scale <= 100.0, "--lr-scale",
          format_number(cli.lr_scale), "must be in (0, 100]");
  require(!cli.out.empty(), "--out", "\"\"", "must name an output folder");
  const bool guided = has_guidance(guidance);
  if (cli.target.empty() && !guided)
    throw InputError("sfrida plan", "inputs", "give --target IMAGE or at least one guidance input");

  PlanOptions opt;
  opt.strokes = static_cast<int>(cli.strokes);
  opt.iterations = static_cast<int>(cli.iterations);
  opt.palette_size = static_cast<int>(cli.palette_size);
  opt.seed = cli.seed;
  opt.width_px = static_cast<int>(cli.width);
  opt.threads = static_cast<int>(cli.threads);
  opt.lr_scale = cli.lr_scale;
  const auto raster = CanvasRaster::with_width(opt.canvas, opt.width_px);

  // 2. Every input file, still before any output.
  BrushModel model{};
  if (!cli.brush_model_file.empty())
    model = read_json_input(cli.brush_model_file, [&] { return read_brush_model(cli.brush_model_file); });
  opt.brush = model.brush;
  if (!cli.palette_file.empty())
    opt.fixed_palette = read_json_input(cli.palette_file, [&] { return read_palette(cli.palette_file); });
  Objective objective;
  std::optional<Image> target;
  if (!cli.target.empty()) {
    target = read_image(cli.target, raster.width_px, raster.height_px);
    opt.color_source = *target;
    if (cli.w_target > 0.0) objective.add(std::make_shared<TargetL2Term>(*target), cli.w_target, cli.target);
    if (cli.w_structure > 0.0)
      objective.add(std::make_shared<TargetStructureTerm>(*target), cli.w_structure, cli.target);
  }
  add_guidance_terms(guidance, raster, objective);
  if (objective.empty())
    throw InputError("sfrida plan", "--w-target = 0", "every objective weight is 0: nothing to optimise");
  const Image background = initial_canvas(guidance, raster);
  validate(opt);
  const double t_inputs = seconds_since(t_start);

  // 3. Only now the output folder.
  const fs::path out = cli.out;
  ensure_output_dir(out);

  ProgressBar bar("plan", opt.iterations, progress_wanted(cli.quiet));
  const auto t_opt = Clock::now();
  const PlanResult result = optimize_plan(objective, opt, model, background, [&](int done, int, double loss) {
    bar.update(done, "loss " + format_number(std::round(loss * 1e6) / 1e6));
  });
  bar.finish();
  const double t_optimize = seconds_since(t_opt);

  const auto t_write = Clock::now();
  write_plan(out / "plan.json", result.plan);
  write_png(out / "planned.png", result.planned);

  const auto keys = term_keys(objective);
  nlohmann::json report = nlohmann::json::object();
  report["format"] = "sfrida.report";
  report["version"] = 1;
  report["command"] = "plan";
  report["sfrida_version"] = SFRIDA_VERSION;
  report["seed"] = opt.seed;
  report["inputs"] = {{"target", cli.target},
                      {"palette", cli.palette_file},
                      {"brush_model", cli.brush_model_file.empty() ? "(built-in default = models/brush_model.json)"
                                                                   : cli.brush_model_file},
                      {"guidance", guided}};
  report["options"] = {{"strokes", opt.strokes},       {"iterations", opt.iterations},
                       {"palette_size", opt.palette_size}, {"fixed_palette", !opt.fixed_palette.empty()},
                       {"width_px", raster.width_px},  {"height_px", raster.height_px},
                       {"lr_scale", opt.lr_scale},     {"threads", opt.threads},
                       {"w_target", cli.w_target},     {"w_structure", cli.w_structure}};
  auto objectives = nlohmann::json::array();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto& e = objective.entries()[i];
    objectives.push_back({{"term", keys[i]}, {"weight", e.weight}, {"input", e.input}});
  }
  report["objective"] = objectives;
  auto curve = nlohmann::json::array();
  for (const auto& s : result.curve) curve.push_back(sample_json(s, keys));
  report["loss"] = {{"initial", sample_json(result.curve.front(), keys)},
                    {"final", sample_json(result.curve.back(), keys)},
                    {"curve", curve}};
  if (target) {
    report["metrics"] = {{"planned_vs_target", metrics_json(result.planned, *target)},
                         {"initial_vs_target", metrics_json(result.initial, *target)}};
  }
  auto palette = nlohmann::json::array();
  for (const auto& c : result.plan.palette) palette.push_back({c.r, c.g, c.b});
  report["palette"] = palette;
  report["outputs"] = {{"plan", "plan.json"}, {"planned", "planned.png"}, {"report", "report.json"}};
  report["timings_s"] = {{"read_inputs", t_inputs},
                         {"optimize", t_optimize},
                         {"per_iteration", opt.iterations > 0 ? t_optimize / opt.iterations : 0.0},
                         {"write_outputs", seconds_since(t_write)},
                         {"total", seconds_since(t_start)}};
  write_json_atomic(out / "report.json", report);
  if (!cli.quiet)
    std::cout << "plan: " << result.plan.strokes.size() << " strokes, " << result.plan.palette.size()
              << " colours, loss " << format_number(result.curve.front().total) << " -> "
              << format_number(result.curve.back().total) << "; wrote " << (out / "plan.json").string() << ", "
              << (out / "planned.png").string() << ", " << (out / "report.json").string() << "\n";
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto cli = std::make_shared<PlanCli>();
  auto* cmd = app.add_subcommand(
      "plan",
      "Plan a painting: optimise brush strokes (FRIDA's planner: RMSprop through the differentiable\n"
      "stroke model, shuffled grid start, k-means palette snapped by CIEDE2000) so the painting\n"
      "matches a target image and/or guidance inputs. Writes DIR/plan.json, DIR/planned.png and\n"
      "DIR/report.json. Example: sfrida plan --target assets/targets/sunset.png --out runs/sunset");
  cmd->add_option("--target", cli->target, "target image (PNG, JPEG, ...), resized to the planner raster");
  cmd->add_option("--out", cli->out, "output folder (created)")->required();
  cmd->add_option("--strokes", cli->strokes, "number of strokes, 1..5000")->capture_default_str();
  cmd->add_option("--iters", cli->iterations, "optimisation iterations, 0..10000")->capture_default_str();
  auto* k = cmd->add_option("--palette-size", cli->palette_size, "colours of the k-means palette, 1..64")
                ->capture_default_str();
  auto* pf = cmd->add_option("--palette", cli->palette_file, "fixed palette file (sfrida.palette v1)");
  k->excludes(pf);
  cmd->add_option("--seed", cli->seed, "random seed (same seed, same plan)")->capture_default_str();
  cmd->add_option("--width", cli->width, "planner raster width in pixels, 16..2048")->capture_default_str();
  cmd->add_option("--brush-model", cli->brush_model_file,
                  "stroke model (sfrida.brush_model v1); default: the built-in model = models/brush_model.json");
  cmd->add_option("--w-target", cli->w_target, "weight of the target's L2 term, 0..1e6")->capture_default_str();
  cmd->add_option("--w-structure", cli->w_structure, "weight of the target's multi-scale SSIM term, 0..1e6")
      ->capture_default_str();
  cmd->add_option("--lr-scale", cli->lr_scale, "factor on every learning rate (FRIDA's 0.2), (0, 100]")
      ->capture_default_str();
  cmd->add_option("--threads", cli->threads, "renderer threads, 0 = all (results do not depend on it)")
      ->capture_default_str();
  cmd->add_flag("--quiet", cli->quiet, "no progress bar and no summary line");
  auto guidance = add_guidance_options(cmd);
  cmd->callback([cli, guidance] { run_plan(*cli, *guidance); });
}

}  // namespace sfrida::app
