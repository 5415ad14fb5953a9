#include "sfrida/robot/brush_spec.hpp"

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::sim {
namespace {
constexpr const char* kFormat = "sfrida.brush";
constexpr int kVersion = 1;
}  // namespace

Eigen::Isometry3d BrushSpec::X_FT() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, 0.0, tcp_offset());
  return X;
}

nlohmann::json to_json(const BrushSpec& b) {
  nlohmann::json j = nlohmann::json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["name"] = b.name;
  j["ferrule_length"] = b.ferrule_length;
  j["ferrule_diameter"] = b.ferrule_diameter;
  j["tuft_length"] = b.tuft_length;
  j["tuft_diameter"] = b.tuft_diameter;
  j["bristle_count"] = b.bristle_count;
  j["bristle_diameter"] = b.bristle_diameter;
  j["segments_per_bristle"] = b.segments_per_bristle;
  j["bristle_stiffness"] = b.bristle_stiffness;
  j["bristle_damping"] = b.bristle_damping;
  j["tuft_mass"] = b.tuft_mass;
  j["press_range"] = b.press_range;
  j["paint_capacity"] = b.paint_capacity;
  j["drag_trail_scale"] = b.drag_trail_scale;
  if (b.point_length > 0.0) j["point_length"] = b.point_length;
  return j;
}

BrushSpec brush_spec_from_json(const nlohmann::json& j, const std::string& file) {
  JsonObjectReader r(j, file, "");
  r.expect_format(kFormat, kVersion);
  BrushSpec b;
  b.name = r.string("name");
  if (b.name.empty()) r.fail("name", "must not be empty");
  b.ferrule_length = r.number("ferrule_length", 0.0, 0.3, "m");
  b.ferrule_diameter = r.number("ferrule_diameter", 0.001, 0.05, "m");
  b.tuft_length = r.number("tuft_length", 0.002, 0.1, "m");
  b.tuft_diameter = r.number("tuft_diameter", 0.0005, 0.05, "m");
  b.bristle_count = static_cast<int>(r.integer("bristle_count", 1, 1000));
  b.bristle_diameter = r.number("bristle_diameter", 1e-5, 0.01, "m");
  if (b.bristle_diameter > b.tuft_diameter) r.fail("bristle_diameter", "must not exceed tuft_diameter");
  b.segments_per_bristle = static_cast<int>(r.integer("segments_per_bristle", 1, 32));
  b.bristle_stiffness = r.number("bristle_stiffness", 1e-7, 10.0, "N m/rad");
  b.bristle_damping = r.number("bristle_damping", 0.0, 1.0, "N m s/rad");
  b.tuft_mass = r.number("tuft_mass", 1e-6, 0.1, "kg");
  b.press_range = r.number("press_range", 0.0, 0.05, "m");
  if (b.press_range > b.tuft_length) r.fail("press_range", "must not exceed tuft_length");
  b.paint_capacity = r.number("paint_capacity", 0.0, 1e-5, "m^3");
  // Optional, so files written before it existed stay valid and keep the
  // drag lead they were painted with.
  b.drag_trail_scale = r.number_or("drag_trail_scale", kDragTrailScaleUnmeasured, 0.0, 2.0);
  b.point_length = r.number_or("point_length", 0.0, 0.0, 0.05);
  if (b.point_length > 0.5 * b.tuft_length) r.fail("point_length", "must not exceed half the tuft_length");
  r.finish();
  return b;
}

BrushSpec read_brush_spec(const std::filesystem::path& path) {
  return brush_spec_from_json(parse_json_file(path), path.string());
}

void write_brush_spec(const std::filesystem::path& path, const BrushSpec& brush) {
  write_json_atomic(path, to_json(brush));
}

BrushSpec load_brush(const std::filesystem::path& models_dir, std::string_view name) {
  const auto path = models_dir / "brushes" / (std::string(name) + ".json");
  if (name.empty() || name.find('/') != std::string_view::npos || !std::filesystem::exists(path))
    throw InputError(path.string(), "", "no brush spec named '" + std::string(name) + "'");
  BrushSpec b = read_brush_spec(path);
  if (b.name != name)
    throw InputError(path.string(), "name = \"" + b.name + "\"", "must equal the file name '" + std::string(name) + "'");
  return b;
}

}  // namespace sfrida::sim
