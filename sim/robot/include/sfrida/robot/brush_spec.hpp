#pragma once
/// A paint brush: its rigid ferrule, its tuft of bristles, and the numbers the
/// twin and the kinematics need (`sfrida.brush` v1 in models/brushes/NAME.json).
#include <filesystem>
#include <string>
#include <string_view>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace sfrida::sim {

/// drag_trail_scale of a spec file without the field: the one-constant model
/// the drag lead had before the trail was measured per brush (round_8mm's
/// trail with the tip on the centreline), so older files keep their behaviour.
inline constexpr double kDragTrailScaleUnmeasured = 0.78;

/// One brush. Lengths are along the tool axis, the flange's +z.
struct BrushSpec {
  std::string name{"round_8mm"};   ///< file stem in models/brushes/
  double ferrule_length{0.08};     ///< rigid part, flange face to the tuft root (holder + ferrule) [m]
  double ferrule_diameter{0.012};  ///< [m]
  double tuft_length{0.022};       ///< tuft root to the bristle tip at rest [m]
  double tuft_diameter{0.008};     ///< at the root [m]
  int bristle_count{24};           ///< bristle chains the twin builds
  double bristle_diameter{0.0012}; ///< one bristle chain's capsule diameter [m]
  int segments_per_bristle{4};     ///< capsules per chain (joints per chain = segments)
  double bristle_stiffness{0.008}; ///< rotational spring per joint of a chain [N m/rad]
  double bristle_damping{2e-5};    ///< rotational damper per joint of a chain [N m s/rad]
  double tuft_mass{0.002};         ///< whole tuft [kg]
  double press_range{0.008};       ///< tip travel below the canvas at press depth 1 [m]
  double paint_capacity{2e-7};     ///< paint the tuft holds when loaded [m^3]
  /// How much shorter the outermost bristles are than the central ones [m]:
  /// a round brush's point. A bristle at root radius r is tuft_length -
  /// point_length (r / R)^2 long (R the tuft radius), so a light press
  /// touches with the point only and a deep one with the whole splayed tuft
  /// (docs/twin.md#the-pointed-tuft). Optional in the file: absent = 0, flat.
  double point_length{0.004};
  /// Trail of the dragged contact patch behind the tip point over the reach of
  /// a rigid bristle pivoting at its root, sqrt(2 L p - p²) (L tuft_length, p
  /// press) [-], in [0, 2]; measured per brush on the twin (docs/twin.md,
  /// "Drag trail per brush"). Optional in the file: absent = kDragTrailScaleUnmeasured.
  double drag_trail_scale{0.15};
  bool operator==(const BrushSpec&) const = default;

  /// Flange face to the bristle tip: ferrule_length + tuft_length [m].
  double tcp_offset() const { return ferrule_length + tuft_length; }
  /// The TCP in the flange frame: a translation of tcp_offset() along +z.
  Eigen::Isometry3d X_FT() const;
  /// Tip height over the canvas (C's z) for press depth z in [0, 1]: -z * press_range [m].
  double tip_height(double press_depth) const { return -press_depth * press_range; }
};

nlohmann::json to_json(const BrushSpec& brush);
/// Strict reader: format "sfrida.brush" v1, every field required, ranges
/// checked, unknown fields rejected; errors name `file`, the field and the value.
BrushSpec brush_spec_from_json(const nlohmann::json& j, const std::string& file);
BrushSpec read_brush_spec(const std::filesystem::path& path);
void write_brush_spec(const std::filesystem::path& path, const BrushSpec& brush);
/// models_dir/brushes/<name>.json; the file's "name" must equal `name`.
BrushSpec load_brush(const std::filesystem::path& models_dir, std::string_view name);

}  // namespace sfrida::sim
