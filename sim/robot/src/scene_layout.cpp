#include "sfrida/robot/scene_layout.hpp"

#include <cmath>
#include <numbers>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::sim {
namespace {
constexpr const char* kFormat = "sfrida.scene";
constexpr int kVersion = 1;

Eigen::Vector3d vec3(JsonObjectReader& r, std::string_view key, double lo, double hi) {
  const auto v = r.numbers(key, 3, lo, hi);
  return {v[0], v[1], v[2]};
}
Eigen::Vector2d vec2(JsonObjectReader& r, std::string_view key, double lo, double hi) {
  const auto v = r.numbers(key, 2, lo, hi);
  return {v[0], v[1]};
}
nlohmann::json arr(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
nlohmann::json arr(const Eigen::Vector2d& v) { return nlohmann::json::array({v.x(), v.y()}); }

}  // namespace

Eigen::Isometry3d CanvasPose::X_WC() const {
  // URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = origin_W;
  return X;
}

Eigen::Vector3d CanvasPose::to_world(const Eigen::Vector3d& p_C) const { return X_WC() * p_C; }

Eigen::Vector3d CanvasPose::to_canvas(const Eigen::Vector3d& p_W) const { return X_WC().inverse() * p_W; }

Eigen::Vector3d CanvasPose::normal_W() const { return X_WC().linear().col(2); }

Eigen::Vector3d CanvasPose::center_W() const {
  return to_world(Eigen::Vector3d(0.5 * size.width, 0.5 * size.height, 0.0));
}

const std::vector<double>& SceneLayout::home_of(std::string_view robot) const {
  const auto it = home.find(std::string(robot));
  if (it == home.end()) throw InputError("scene", "home." + std::string(robot), "no home configuration for this robot");
  return it->second;
}

nlohmann::json to_json(const SceneLayout& s) {
  nlohmann::json j = nlohmann::json::object();
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["canvas"] = {{"width", s.canvas.size.width},
                 {"height", s.canvas.size.height},
                 {"origin", arr(s.canvas.origin_W)},
                 {"rpy", arr(s.canvas.rpy)}};
  j["table"] = {{"top_z", s.table.top_z},
                {"center", arr(s.table.center)},
                {"size", arr(s.table.size)},
                {"thickness", s.table.thickness}};
  nlohmann::json wells = nlohmann::json::array();
  for (const auto& w : s.palette.wells) wells.push_back(arr(w));
  j["palette"] = {{"well_diameter", s.palette.well_diameter}, {"well_depth", s.palette.well_depth}, {"wells", wells}};
  j["water"] = {{"position", arr(s.water.position)}, {"diameter", s.water.diameter}, {"depth", s.water.depth}};
  j["rag"] = {{"position", arr(s.rag.position)}, {"size", arr(s.rag.size)}};
  nlohmann::json home = nlohmann::json::object();
  for (const auto& [name, q] : s.home) home[name] = q;
  j["home"] = home;
  return j;
}

SceneLayout scene_layout_from_json(const nlohmann::json& j, const std::string& file) {
  JsonObjectReader r(j, file, "");
  r.expect_format(kFormat, kVersion);
  SceneLayout s;
  {
    auto c = r.object("canvas");
    s.canvas.size.width = c.number("width", 0.01, 2.0, "m");
    s.canvas.size.height = c.number("height", 0.01, 2.0, "m");
    s.canvas.origin_W = vec3(c, "origin", -5.0, 5.0);
    s.canvas.rpy = vec3(c, "rpy", -2.0 * std::numbers::pi, 2.0 * std::numbers::pi);
    c.finish();
  }
  {
    auto t = r.object("table");
    s.table.top_z = t.number("top_z", -5.0, 5.0, "m");
    s.table.center = vec2(t, "center", -5.0, 5.0);
    s.table.size = vec2(t, "size", 0.01, 10.0);
    s.table.thickness = t.number("thickness", 0.001, 1.0, "m");
    t.finish();
  }
  {
    auto p = r.object("palette");
    s.palette.well_diameter = p.number("well_diameter", 0.002, 0.2, "m");
    s.palette.well_depth = p.number("well_depth", 0.0, 0.1, "m");
    const auto& wells = p.raw("wells");
    if (!wells.is_array() || wells.empty()) p.fail("wells", "must be a non-empty array of [x, y, z] positions");
    for (std::size_t i = 0; i < wells.size(); ++i) {
      const auto& w = wells[i];
      const std::string where = p.path_of("wells") + "[" + std::to_string(i) + "]";
      if (!w.is_array() || w.size() != 3) throw InputError(file, where + " = " + w.dump(), "must be [x, y, z] in m");
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) {
        if (!w[static_cast<std::size_t>(k)].is_number()) throw InputError(file, where + " = " + w.dump(), "must be numbers");
        v[k] = w[static_cast<std::size_t>(k)].get<double>();
        if (!std::isfinite(v[k]) || std::abs(v[k]) > 5.0)
          throw InputError(file, where + " = " + w.dump(), "must be in [-5, 5] m");
      }
      s.palette.wells.push_back(v);
    }
    p.finish();
  }
  {
    auto w = r.object("water");
    s.water.position = vec3(w, "position", -5.0, 5.0);
    s.water.diameter = w.number("diameter", 0.005, 0.5, "m");
    s.water.depth = w.number("depth", 0.0, 0.5, "m");
    w.finish();
  }
  {
    auto g = r.object("rag");
    s.rag.position = vec3(g, "position", -5.0, 5.0);
    s.rag.size = vec2(g, "size", 0.005, 1.0);
    g.finish();
  }
  {
    const auto& home = r.raw("home");
    if (!home.is_object()) r.fail("home", "must be an object {robot: [q1, ...]}");
    for (const auto& [name, q] : home.items()) {
      const std::string where = "home." + name;
      if (!q.is_array() || q.empty()) throw InputError(file, where, "must be a non-empty array of joint positions [rad]");
      std::vector<double> v;
      for (const auto& x : q) {
        if (!x.is_number() || !std::isfinite(x.get<double>()) || std::abs(x.get<double>()) > 2.0 * std::numbers::pi)
          throw InputError(file, where + " = " + q.dump(), "must be numbers in [-2 pi, 2 pi] rad");
        v.push_back(x.get<double>());
      }
      s.home[name] = std::move(v);
    }
  }
  r.finish();
  return s;
}

SceneLayout read_scene_layout(const std::filesystem::path& path) {
  return scene_layout_from_json(parse_json_file(path), path.string());
}

void write_scene_layout(const std::filesystem::path& path, const SceneLayout& scene) {
  write_json_atomic(path, to_json(scene));
}

}  // namespace sfrida::sim
