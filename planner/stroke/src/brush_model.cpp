#include "sfrida/stroke/brush_model.hpp"

#include <algorithm>
#include <cmath>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::planner {
namespace {
constexpr const char* kFormat = "sfrida.brush_model";
// 2 added start_offset, start_depth, end_depth, depth_lead; 3 the touch-down
// and lift-off tapers and the tuft's drag (trail_length, trail_bend_limit).
constexpr int kVersion = 3;
}  // namespace

double BrushModel::width_at(double z) const {
  return width_min + (width_max - width_min) * std::pow(std::max(z, 0.0), width_gamma);
}

double BrushModel::depth_at(double z, double t) const {
  t = std::clamp(t, 0.0, 1.0);
  if (t < 1.0 / 3.0) return start_depth + (z - start_depth) * (3.0 * t);
  if (t <= 2.0 / 3.0) return z;
  return z + (end_depth - z) * (3.0 * t - 2.0);
}

EndTaper end_taper(double distance, double width_share, double length) {
  const double u = distance / length;
  if (!(u < 1.0)) return {};
  const double uc = std::max(u, 0.0);
  return {width_share + (1.0 - width_share) * uc * (2.0 - uc), (1.0 - width_share) * (2.0 - 2.0 * uc) / length};
}

nlohmann::json to_json(const BrushModel& m) {
  nlohmann::json j = nlohmann::json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["brush"] = m.brush;
  j["width_min"] = m.width_min;
  j["width_max"] = m.width_max;
  j["width_gamma"] = m.width_gamma;
  j["edge_softness"] = m.edge_softness;
  j["opacity"] = m.opacity;
  j["depletion"] = m.depletion;
  j["length_gain"] = m.length_gain;
  j["length_offset"] = m.length_offset;
  j["bend_gain"] = m.bend_gain;
  j["start_offset"] = m.start_offset;
  j["start_depth"] = m.start_depth;
  j["end_depth"] = m.end_depth;
  j["depth_lead"] = m.depth_lead;
  j["touchdown_width"] = m.touchdown_width;
  j["touchdown_length"] = m.touchdown_length;
  j["liftoff_width"] = m.liftoff_width;
  j["liftoff_length"] = m.liftoff_length;
  j["trail_length"] = m.trail_length;
  j["trail_bend_limit"] = m.trail_bend_limit;
  if (m.calibration) {
    const auto& c = *m.calibration;
    j["calibration"] = {{"run", c.run},
                        {"fitted_strokes", c.fitted_strokes},
                        {"heldout_strokes", c.heldout_strokes},
                        {"heldout_iou_before", c.heldout_iou_before},
                        {"heldout_iou_after", c.heldout_iou_after}};
  }
  return j;
}

BrushModel brush_model_from_json(const nlohmann::json& j, const std::string& file) {
  JsonObjectReader r(j, file, "");
  const int version = r.expect_format(kFormat, 1, kVersion);
  BrushModel m;
  m.brush = r.string("brush");
  m.width_min = r.number("width_min", 1e-4, 0.05, "m");
  m.width_max = r.number("width_max", 1e-4, 0.05, "m");
  if (m.width_max < m.width_min) r.fail("width_max", "must be at least width_min");
  m.width_gamma = r.number("width_gamma", 0.2, 5.0);
  m.edge_softness = r.number("edge_softness", 1e-5, 0.01, "m");
  m.opacity = r.number("opacity", 0.01, 1.0);
  m.depletion = r.number("depletion", 0.0, 100.0, "1/m");
  m.length_gain = r.number("length_gain", 0.2, 5.0);
  m.length_offset = r.number("length_offset", -0.05, 0.05, "m");
  m.bend_gain = r.number("bend_gain", -5.0, 5.0);
  if (version >= 2) {
    m.start_offset = r.number("start_offset", -0.02, 0.02, "m");
    m.start_depth = r.number("start_depth", 0.0, 1.0);
    m.end_depth = r.number("end_depth", 0.0, 1.0);
    m.depth_lead = r.number("depth_lead", -0.02, 0.02, "m");
  }
  if (version >= 3) {
    m.touchdown_width = r.number("touchdown_width", 0.0, 2.0);
    m.touchdown_length = r.number("touchdown_length", 5e-4, 0.03, "m");
    m.liftoff_width = r.number("liftoff_width", 0.0, 2.0);
    m.liftoff_length = r.number("liftoff_length", 5e-4, 0.03, "m");
    m.trail_length = r.number("trail_length", -0.03, 0.03, "m");
    m.trail_bend_limit = r.number("trail_bend_limit", 0.0, 0.2, "m");
  }
  if (r.has("calibration")) {
    auto c = r.object("calibration");
    BrushCalibration cal;
    cal.run = c.string("run");
    cal.fitted_strokes = static_cast<int>(c.integer("fitted_strokes", 0, 1000000));
    cal.heldout_strokes = static_cast<int>(c.integer("heldout_strokes", 0, 1000000));
    cal.heldout_iou_before = c.number("heldout_iou_before", 0.0, 1.0);
    cal.heldout_iou_after = c.number("heldout_iou_after", 0.0, 1.0);
    c.finish();
    m.calibration = cal;
  }
  r.finish();
  return m;
}

BrushModel read_brush_model(const std::filesystem::path& path) {
  return brush_model_from_json(parse_json_file(path), path.string());
}

void write_brush_model(const std::filesystem::path& path, const BrushModel& model) {
  write_json_atomic(path, to_json(model));
}

void validate(const BrushModel& model, const std::string& file) {
  (void)brush_model_from_json(to_json(model), file);
}

}  // namespace sfrida::planner
