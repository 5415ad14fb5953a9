#include "sfrida/optimize/optimize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "rmsprop.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/stroke/palette.hpp"
#include "sfrida/stroke/render.hpp"
#include "stroke_init.hpp"

namespace sfrida::planner {
namespace {

// The optimized parameters of one stroke, in FRIDA's normalised units.
enum Param : std::size_t { kX, kY, kAngle, kLength, kBend, kZ, kR, kG, kB, kParams };

// One stroke and its RMSprop state; they move together when the order changes.
struct Slot {
  Stroke stroke;
  std::array<double, kParams> sq_avg{};
};

// When the schedule's events happen, for a run of `n` iterations.
struct Schedule {
  int iterations{};
  int shuffle_until{};   // reshuffle the order every 3 iterations before this (30 %)
  int palette_from{};    // cluster and snap colors every 10 iterations from here (50 %)
  int freeze_at{};       // last clustering, sort by color, colors fixed (90 %)
  static constexpr int shuffle_every = 3;
  static constexpr int palette_every = 10;

  explicit Schedule(int n)
      : iterations(n), shuffle_until(static_cast<int>(0.3 * n)), palette_from(n / 2),
        freeze_at(static_cast<int>(0.9 * n)) {}
};

// How many times the initial strokes' footprints would cover the canvas.
constexpr double kInitialCoverage = 2.0;

// Loss curve spacing: about 50 points whatever the run length.
int curve_stride(int iterations) { return std::max(1, iterations / 50); }

constexpr const char* kOptionsName = "plan options";

std::vector<Stroke> strokes_of(const std::vector<Slot>& slots) {
  std::vector<Stroke> out;
  out.reserve(slots.size());
  for (const auto& s : slots) out.push_back(s.stroke);
  return out;
}

std::vector<ObjectiveRecord> records_of(const Objective& objective) {
  std::vector<ObjectiveRecord> out;
  for (const auto& e : objective.entries()) out.push_back({e.term->name(), e.weight, e.input});
  return out;
}

class Optimizer {
 public:
  Optimizer(const Objective& objective, const PlanOptions& options, const BrushModel& model, const Image& background,
            std::vector<Rgb> fixed_palette, const PlanProgress& progress)
      : objective_(objective), options_(options), model_(model), background_(background),
        raster_(CanvasRaster::with_width(options.canvas, options.width_px)),
        renderer_(raster_, model, RenderOptions{options.threads}), fixed_palette_(std::move(fixed_palette)),
        progress_(progress), workspace_(objective.make_workspace(options.threads)), order_rng_(options.seed ^ 0x6a09e667f3bcc909ULL),
        grad_image_(3 * static_cast<std::size_t>(raster_.width_px) * raster_.height_px) {
    if (background.width != raster_.width_px || background.height != raster_.height_px)
      throw InputError(kOptionsName, "background",
                       "is " + std::to_string(background.width) + " x " + std::to_string(background.height) +
                           " px, the planner raster is " + std::to_string(raster_.width_px) + " x " +
                           std::to_string(raster_.height_px) + " px");
    if (objective.empty()) throw InputError(kOptionsName, "objective", "has no terms: give at least one input");
  }

  PlanResult run(std::vector<Stroke> strokes, int iterations) {
    slots_.clear();
    for (const auto& s : strokes) slots_.push_back(Slot{s, {}});
    grad_strokes_.assign(slots_.size(), StrokeGradient{});
    const Schedule sched(iterations);
    PlanResult result;

    // The initial grid, before any event of the schedule.
    evaluate(result.curve, 0, result.initial);
    const int stride = curve_stride(iterations);
    for (int it = 0; it < iterations; ++it) {
      apply_events(it, sched);
      std::vector<double> terms;
      const auto current = strokes_of(slots_);
      const Image& painting = renderer_.forward(current, background_);
      const double loss = objective_.evaluate(painting, current, grad_image_, grad_strokes_, workspace_, &terms);
      if (!std::isfinite(loss))
        throw RuntimeFailure("planner: the loss became " + format_number(loss) + " at iteration " +
                             std::to_string(it));
      if (it > 0 && it % stride == 0) result.curve.push_back({it, loss, terms});
      const auto grads = renderer_.backward(grad_image_);
      step(grads, detail::triangular_factor(it, iterations));
      if (progress_) progress_(it + 1, iterations, loss);
    }
    if (!frozen_) freeze();
    evaluate(result.curve, iterations, result.planned);

    result.plan.canvas = options_.canvas;
    result.plan.brush = options_.brush;
    result.plan.palette = palette_;
    result.plan.strokes = strokes_of(slots_);
    result.plan.seed = options_.seed;
    result.plan.objectives = records_of(objective_);
    return result;
  }

 private:
  // Loss of the current strokes, appended to the curve as `iteration`; the
  // painting is copied to `painting_out`.
  void evaluate(std::vector<LossSample>& curve, int iteration, Image& painting_out) {
    std::vector<double> terms;
    const auto current = strokes_of(slots_);
    const Image& painting = renderer_.forward(current, background_);
    const double loss = objective_.evaluate(painting, current, grad_image_, grad_strokes_, workspace_, &terms);
    if (!std::isfinite(loss)) throw RuntimeFailure("planner: the loss is " + format_number(loss));
    curve.push_back({iteration, loss, terms});
    painting_out = painting;
  }

  void apply_events(int it, const Schedule& sched) {
    // Early reshuffles give strokes hidden under others a turn on top (FRIDA).
    if (it > 0 && it < sched.shuffle_until && it % Schedule::shuffle_every == 0)
      detail::shuffle_in_place(slots_, order_rng_);
    if (!frozen_ && it >= sched.freeze_at) {
      freeze();
    } else if (!frozen_ && it >= sched.palette_from && (it - sched.palette_from) % Schedule::palette_every == 0) {
      refresh_palette();
      // Colors stay free between snaps: they are optimized and re-snapped.
      for (auto& s : slots_) s.stroke.palette_index.reset();
    }
  }

  // K-means of the strokes' colors (weighted by painted area), or the fixed
  // palette, and every color snapped to it by CIEDE2000.
  void refresh_palette() {
    if (!fixed_palette_.empty()) {
      palette_ = fixed_palette_;
    } else {
      std::vector<Rgb> colors;
      std::vector<double> area;
      for (const auto& s : slots_) {
        colors.push_back(s.stroke.color);
        area.push_back(s.stroke.length * model_.width_at(s.stroke.z));
      }
      const KMeansOptions km{.k = options_.palette_size,
                             .seed = options_.seed + 0x9e3779b97f4a7c15ULL * (++palette_draws_)};
      palette_ = kmeans_palette(colors, km, area);
    }
    std::vector<Stroke> strokes = strokes_of(slots_);
    snap_to_palette(strokes, palette_);
    for (std::size_t i = 0; i < slots_.size(); ++i) slots_[i].stroke = strokes[i];
  }

  // The last clustering: colors snap for good, and the order is sorted by
  // palette color (stable, so the layering within a color stays), so the
  // twin changes paint as rarely as possible. The remaining iterations adjust
  // the geometry to that order.
  void freeze() {
    refresh_palette();
    std::stable_sort(slots_.begin(), slots_.end(),
                     [](const Slot& a, const Slot& b) { return *a.stroke.palette_index < *b.stroke.palette_index; });
    frozen_ = true;
  }

  void step(const std::vector<StrokeGradient>& grads, double factor) {
    const auto& lr = options_.learning_rates;
    const double s = options_.lr_scale * factor;
    const double W = options_.canvas.width, H = options_.canvas.height;
    const double color_lr = frozen_ ? 0.0 : lr.color * s;
    const std::array<double, kParams> rates{lr.position * s, lr.position * s, lr.rotation * s, lr.length * s,
                                            lr.bend * s,     lr.z * s,        color_lr,        color_lr,
                                            color_lr};
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      Stroke& st = slots_[i].stroke;
      const StrokeGradient& g = grads[i];
      const StrokeGradient& h = grad_strokes_[i];
      // Parameters and gradients in FRIDA's units: the start point in [-1, 1]
      // across the canvas (u = 2 x / W - 1, so d/du = W/2 d/dx), angle in
      // rad, length and bend in metres, z and color as they are.
      std::array<double, kParams> p{2.0 * st.x / W - 1.0, 2.0 * st.y / H - 1.0, st.angle,   st.length, st.bend,
                                    st.z,                 st.color.r,           st.color.g, st.color.b};
      const std::array<double, kParams> d{(g.x + h.x) * 0.5 * W,
                                          (g.y + h.y) * 0.5 * H,
                                          g.angle + h.angle,
                                          g.length + h.length,
                                          g.bend + h.bend,
                                          g.z + h.z,
                                          frozen_ ? 0.0 : g.color.r + h.color.r,
                                          frozen_ ? 0.0 : g.color.g + h.color.g,
                                          frozen_ ? 0.0 : g.color.b + h.color.b};
      detail::rmsprop_step(p, d, slots_[i].sq_avg, rates);
      st.x = std::clamp(0.5 * (p[kX] + 1.0) * W, 0.0, W);
      st.y = std::clamp(0.5 * (p[kY] + 1.0) * H, 0.0, H);
      st.angle = std::remainder(p[kAngle], 2.0 * std::numbers::pi);
      st.length = p[kLength];
      st.bend = p[kBend];
      st.z = p[kZ];
      if (!frozen_) st.color = {p[kR], p[kG], p[kB]};
      clamp_to_valid(st);
      st.bend = std::clamp(st.bend, -options_.max_bend, options_.max_bend);
    }
  }

  const Objective& objective_;
  const PlanOptions& options_;
  const BrushModel& model_;
  const Image& background_;
  CanvasRaster raster_;
  StrokeRenderer renderer_;
  std::vector<Rgb> fixed_palette_;
  const PlanProgress& progress_;
  ObjectiveWorkspace workspace_;  // the terms' buffers, reused every iteration
  std::mt19937_64 order_rng_;
  std::vector<double> grad_image_;
  std::vector<StrokeGradient> grad_strokes_;
  std::vector<Slot> slots_;
  std::vector<Rgb> palette_;
  std::uint64_t palette_draws_{0};
  bool frozen_{false};
};

}  // namespace

void validate(const PlanOptions& o) {
  using L = PlanLimits;
  require_integer_in_range(o.strokes, L::strokes, kOptionsName, "strokes");
  require_integer_in_range(o.iterations, L::iterations, kOptionsName, "iterations");
  require_integer_in_range(o.width_px, L::width_px, kOptionsName, "width_px", " px");
  if (o.fixed_palette.empty()) require_integer_in_range(o.palette_size, L::palette_size, kOptionsName, "palette_size");
  require_integer_in_range(static_cast<long long>(o.fixed_palette.size()), L::fixed_palette_size, kOptionsName,
                           "fixed_palette size");
  require_in_range(o.lr_scale, L::lr_scale, kOptionsName, "lr_scale");
  const auto& lr = o.learning_rates;
  for (double r : {lr.position, lr.rotation, lr.color, lr.bend, lr.length, lr.z})
    require_in_range(r, L::learning_rate, kOptionsName, "learning_rates");
  require_in_range(o.canvas.width, L::canvas_side, kOptionsName, "canvas.width", " m");
  require_in_range(o.canvas.height, L::canvas_side, kOptionsName, "canvas.height", " m");
  require_integer_in_range(o.threads, L::threads, kOptionsName, "threads");
  require_in_range(o.max_bend, L::max_bend, kOptionsName, "max_bend", " m");
  if (o.brush.empty()) throw InputError(kOptionsName, "brush", "must not be empty");
}

PlanResult optimize_plan(const Objective& objective, const PlanOptions& options, const BrushModel& model,
                         const Image& background, const PlanProgress& progress) {
  validate(options);
  const auto raster = CanvasRaster::with_width(options.canvas, options.width_px);
  if (options.color_source.width > 0 &&
      (options.color_source.width != raster.width_px || options.color_source.height != raster.height_px))
    throw InputError(kOptionsName, "color_source", "must have the planner raster's size");
  std::mt19937_64 init_rng(options.seed);
  auto strokes = detail::initial_grid(options.strokes, raster, model, options.color_source, kInitialCoverage, init_rng);
  for (Stroke& s : strokes) s.bend = std::clamp(s.bend, -options.max_bend, options.max_bend);
  Optimizer opt(objective, options, model, background, options.fixed_palette, progress);
  return opt.run(std::move(strokes), options.iterations);
}

PlanResult replan_remaining(const Objective& objective, const Plan& plan, std::size_t first, int iterations,
                            const PlanOptions& options, const BrushModel& model, const Image& photographed,
                            const PlanProgress& progress) {
  validate(options);
  if (first >= plan.strokes.size())
    throw InputError("plan", "first = " + std::to_string(first),
                     "no strokes left to re-plan (the plan has " + std::to_string(plan.strokes.size()) + ")");
  require_integer_in_range(iterations, PlanLimits::iterations, kOptionsName, "iterations");
  PlanOptions o = options;
  o.canvas = plan.canvas;
  o.brush = plan.brush;
  // The wells are mixed already: a plan with a palette keeps it.
  std::vector<Rgb> palette = plan.palette.empty() ? options.fixed_palette : plan.palette;
  std::vector<Stroke> rest(plan.strokes.begin() + static_cast<std::ptrdiff_t>(first), plan.strokes.end());
  Optimizer opt(objective, o, model, photographed, std::move(palette), progress);
  PlanResult r = opt.run(std::move(rest), iterations);
  std::vector<Stroke> all(plan.strokes.begin(), plan.strokes.begin() + static_cast<std::ptrdiff_t>(first));
  all.insert(all.end(), r.plan.strokes.begin(), r.plan.strokes.end());
  r.plan.strokes = std::move(all);
  r.plan.seed = plan.seed;
  return r;
}

}  // namespace sfrida::planner
