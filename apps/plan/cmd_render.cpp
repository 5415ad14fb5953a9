// `sfrida render`: renders a plan with the planner's stroke model to a PNG.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <string>

#include "common/cli_common.hpp"
#include "common/commands.hpp"
#include "sfrida/core/atomic_file.hpp"
#include "sfrida/stroke/brush_model.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/optimize/optimize.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/stroke/render.hpp"

namespace sfrida::app {
namespace {

namespace fs = std::filesystem;

struct RenderCli {
  std::string plan, out, brush_model_file;
  long long width{256}, threads{0};
  bool quiet{false};  // render prints nothing; taken so that every command takes --quiet
};

void run_render(const RenderCli& cli) {
  require_integer_in_range(cli.width, planner::PlanLimits::width_px, "sfrida render", "--width");
  require_integer_in_range(cli.threads, planner::PlanLimits::threads, "sfrida render", "--threads");
  const fs::path out = cli.out;
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png") throw InputError("sfrida render", "--out = " + cli.out, "must name a .png file");
  const planner::Plan plan = read_json_input(cli.plan, [&] { return planner::read_plan(cli.plan); });
  const planner::BrushModel model = cli.brush_model_file.empty()
                               ? planner::BrushModel{}
                               : read_json_input(cli.brush_model_file,
                                                 [&] { return planner::read_brush_model(cli.brush_model_file); });
  const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(out.string(), "", "the output folder " + folder.string() + " does not exist");
  if (fs::is_directory(out, ec)) throw InputError(out.string(), "", "is a folder");
  const auto raster = CanvasRaster::with_width(plan.canvas, static_cast<int>(cli.width));
  const planner::StrokeRenderer renderer(raster, model, planner::RenderOptions{static_cast<int>(cli.threads)});
  const Image background(raster.width_px, raster.height_px, Rgb{1.0, 1.0, 1.0});
  write_png(out, renderer.render(plan.strokes, background));
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto cli = std::make_shared<RenderCli>();
  auto* cmd = app.add_subcommand(
      "render",
      "Render a plan (sfrida.plan v1) with the planner's stroke model onto a white canvas, as PNG.\n"
      "Example: sfrida render --plan runs/sunset/plan.json --out sunset.png --width 512");
  cmd->add_option("--plan", cli->plan, "plan file (sfrida.plan v1)")->required();
  cmd->add_option("--out", cli->out, "output image (.png), written atomically")->required();
  cmd->add_option("--width", cli->width, "image width in pixels, " + planner::PlanLimits::width_px.help())->capture_default_str();
  cmd->add_option("--brush-model", cli->brush_model_file,
                  "stroke model (sfrida.brush_model v1); default: the built-in model = models/brush_model.json");
  cmd->add_option("--threads", cli->threads,
                  "renderer threads, 0 = all, " + planner::PlanLimits::threads.help() + " (the image does not depend on it)")
      ->capture_default_str();
  add_quiet_flag(cmd, cli->quiet);
  cmd->callback([cli] { run_render(*cli); });
}

}  // namespace sfrida::app
