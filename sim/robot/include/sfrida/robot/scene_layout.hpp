#pragma once
/// Where things stand around the robot (`sfrida.scene` v1, models/scene.json):
/// the canvas pose, the table, the palette wells, the water cup, the rag, and
/// each robot's home configuration. Every position is in the world frame W
/// (the robot base frame, z up) unless its name says otherwise.
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "sfrida/core/canvas.hpp"

namespace sfrida::sim {

/// The canvas frame C in W. C: origin at the lower-left corner seen from
/// above, x along the width, y along the height, z out of the painted face.
/// This is the only place that converts between C and W.
struct CanvasPose {
  CanvasSize size{};                                ///< [m]
  Eigen::Vector3d origin_W{0.3, 0.127, 0.005};      ///< C's origin in W [m]
  Eigen::Vector3d rpy{0.0, 0.0, -std::numbers::pi / 2};  ///< C's orientation in W: roll, pitch, yaw (URDF convention) [rad]
  bool operator==(const CanvasPose&) const = default;

  /// Pose of C in W.
  Eigen::Isometry3d X_WC() const;
  /// A point in C [m] -> W [m].
  Eigen::Vector3d to_world(const Eigen::Vector3d& p_C) const;
  /// A point in W [m] -> C [m].
  Eigen::Vector3d to_canvas(const Eigen::Vector3d& p_W) const;
  /// C's +z (out of the painted face) in W; the brush points along its negative.
  Eigen::Vector3d normal_W() const;
  /// The canvas's centre in W [m].
  Eigen::Vector3d center_W() const;
};

/// The table top the robot and the canvas stand on.
struct Table {
  double top_z{0.0};                         ///< height of the top in W [m]
  Eigen::Vector2d center{0.3, 0.0};          ///< centre of the top, W x y [m]
  Eigen::Vector2d size{1.2, 1.0};            ///< extent along W x, y [m]
  double thickness{0.03};                    ///< [m]
  bool operator==(const Table&) const = default;
};

/// Paint wells in a row beside the canvas.
struct Palette {
  double well_diameter{0.018};                ///< [m]
  double well_depth{0.008};                   ///< [m]
  std::vector<Eigen::Vector3d> wells{};      ///< centre of each well's paint surface in W [m]; 12 by default
  bool operator==(const Palette&) const = default;
};

/// Water cup for cleaning the brush.
struct WaterCup {
  Eigen::Vector3d position{0.33, 0.22, 0.05}; ///< centre of the water surface in W [m]
  double diameter{0.07};                     ///< [m]
  double depth{0.04};                        ///< water depth below the surface [m]
  bool operator==(const WaterCup&) const = default;
};

/// Rag the brush is wiped on.
struct Rag {
  Eigen::Vector3d position{0.47, 0.22, 0.006};  ///< centre of its top surface in W [m]
  Eigen::Vector2d size{0.1, 0.08};            ///< extent along W x, y [m]
  bool operator==(const Rag&) const = default;
};

/// The whole layout.
struct SceneLayout {
  CanvasPose canvas{};
  Table table{};
  Palette palette{};
  WaterCup water{};
  Rag rag{};
  /// Home joint configuration per robot name ("xarm7", "xarm6") [rad].
  std::map<std::string, std::vector<double>> home{};
  bool operator==(const SceneLayout&) const = default;

  /// Home of `robot`; throws InputError(file "scene", "home.<robot>") when absent.
  const std::vector<double>& home_of(std::string_view robot) const;
};

nlohmann::json to_json(const SceneLayout& scene);
/// Strict reader of `sfrida.scene` v1; errors name `file`, the field and the value.
SceneLayout scene_layout_from_json(const nlohmann::json& j, const std::string& file);
SceneLayout read_scene_layout(const std::filesystem::path& path);
void write_scene_layout(const std::filesystem::path& path, const SceneLayout& scene);

}  // namespace sfrida::sim
