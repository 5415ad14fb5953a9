// `sfrida render`: renders a plan with the planner's stroke model to a PNG.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "common/canvas_metrics.hpp"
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
  std::string plan, out, brush_model_file, compare;
  long long width{256}, threads{0};
  bool quiet{false};  // render prints nothing; taken so that every command takes --quiet
};

// A photo or canvas of another shape is not a picture of this plan's canvas.
void require_canvas_aspect(const Image& other, const Image& rendered, const std::string& file) {
  const double aspect = static_cast<double>(other.width) / other.height;
  const double expected = static_cast<double>(rendered.width) / rendered.height;
  if (std::abs(aspect / expected - 1.0) > 0.02)
    throw InputError(file, "", "is " + std::to_string(other.width) + " x " + std::to_string(other.height) +
                                   " px, not the shape of the plan's canvas (" + std::to_string(rendered.width) +
                                   " x " + std::to_string(rendered.height) + " at --width)");
}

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
  const Image rendered = renderer.render(plan.strokes, background);
  // Read before anything is written: a bad --compare image leaves no output.
  const std::optional<Image> other = cli.compare.empty() ? std::nullopt : std::optional(read_image(cli.compare));
  if (other) require_canvas_aspect(*other, rendered, cli.compare);
  write_png(out, rendered);
  if (other) {
    nlohmann::json line = canvas_metrics(rendered, resize_area(*other, rendered.width, rendered.height));
    line["compare"] = cli.compare;
    line["width"] = rendered.width;
    line["height"] = rendered.height;
    std::cout << line.dump() << "\n";
  }
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto cli = std::make_shared<RenderCli>();
  auto* cmd = app.add_subcommand(
      "render",
      "Render a plan (sfrida.plan v1) with the planner's stroke model onto a white canvas, as PNG.\n"
      "Example: sfrida render --plan runs/sunset/plan.json --out sunset.png --width 512\n"
      "         sfrida render --plan runs/p/plan.json --brush-model cal/brush_model.json --out p.png --compare runs/p/canvas.png");
  cmd->add_option("--plan", cli->plan, "plan file (sfrida.plan v1)")->required();
  cmd->add_option("--out", cli->out, "output image (.png), written atomically")->required();
  cmd->add_option("--width", cli->width, "image width in pixels, " + planner::PlanLimits::width_px.help())->capture_default_str();
  cmd->add_option("--brush-model", cli->brush_model_file,
                  "stroke model (sfrida.brush_model v1); default: the built-in model = models/brush_model.json");
  cmd->add_option("--threads", cli->threads,
                  "renderer threads, 0 = all, " + planner::PlanLimits::threads.help() + " (the image does not depend on it)")
      ->capture_default_str();
  cmd->add_option("--compare", cli->compare,
                  "an image of the same canvas (e.g. a run's canvas.png or painted.png): prints, as one JSON line, "
                  "the render against it, area-resized to the render's size: SSIM, mean L1, mean CIEDE2000 "
                  "(the figures of `sfrida paint`); shows how well a stroke model predicts what was painted");
  add_quiet_flag(cmd, cli->quiet);
  cmd->callback([cli] { run_render(*cli); });
}

}  // namespace sfrida::app
