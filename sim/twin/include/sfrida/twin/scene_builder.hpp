#pragma once
/// The MJCF world of the twin, built from one description: the URDF (parsed
/// with urdfdom, the same file the kinematics read) + the brush spec + the
/// scene layout. Nothing about the robot is written by hand a second time.
#include <filesystem>
#include <string>
#include <vector>

#include "sfrida/core/color.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/twin/brush_tuft.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"

namespace sfrida::sim {

/// Simulation and rendering settings of the generated scene.
struct SceneOptions {
  double timestep{0.001};           ///< physics step [s]
  std::string integrator{"implicit"};  ///< "implicit" or "Euler" (2.2.2 has no implicitfast)
  int solver_iterations{20};        ///< Newton iterations per step
  int nconmax{600};                 ///< contact buffer size (full = error)
  int njmax{3000};                  ///< constraint rows
  int offscreen_width{1024};        ///< <visual><global offwidth> [px]
  int offscreen_height{832};        ///< <visual><global offheight> [px]
  int texture_width{1016};          ///< canvas paint texture [texels]
  int texture_height{813};
  double kp_per_effort{160.0};      ///< position gain = effort * this [N m/rad per N m] (stiff like the xArm's servos: the tip yields ~0.15 mm under a 5 N brush load)
  double kv_per_effort{4.0};        ///< velocity gain = effort * this [N m s/rad per N m] (about critical damping with kp)
  double arm_armature{0.1};         ///< reflected motor inertia per arm joint [kg m^2]
  double arm_damping{0.5};          ///< arm joint damping when the URDF gives none [N m s/rad]
  double top_camera_margin{1.08};   ///< top photo frames the canvas with this margin (>= 1)
  double top_camera_height{0.45};   ///< above the canvas [m]
  int multisamples{4};              ///< <quality offsamples>: anti-aliasing of the photos
  /// Anti-aliasing of the video frames (their own context): none, as at
  /// 1280 x 720 it cost half the frame rate (docs/twin.md#video).
  int video_multisamples{0};
  /// How finely the video context draws capsules, spheres and cylinders
  /// (<quality numslices, numstacks>, whose defaults 28 x 16 the photos
  /// keep): 16 x 8 draws a frame in 0.71x the time, most of it the
  /// tuft's bristles, which are a few pixels across (docs/twin.md#video).
  int video_slices{16};
  int video_stacks{8};
  /// A neutral backdrop for the overview camera (docs/twin.md#video): a grey
  /// floor under the table and a light grey gradient sky, instead of black.
  /// Visual only (no contacts); the top camera sees the table alone.
  bool backdrop{true};
  TuftOptions tuft{};
};

/// Names the twin looks up in the compiled model.
struct SceneNames {
  static constexpr const char* canvas = "canvas";
  static constexpr const char* table = "table";
  static constexpr const char* water = "water";
  static constexpr const char* rag = "rag";
  static constexpr const char* overview_camera = "overview";
  static constexpr const char* top_camera = "top";
  static constexpr const char* paint_texture = "paint";
  /// "well<i>"
  static std::string well(int i) { return "well" + std::to_string(i); }
  /// "pos_<joint>" and "vel_<joint>"
  static std::string position_actuator(const std::string& joint) { return "pos_" + joint; }
  static std::string velocity_actuator(const std::string& joint) { return "vel_" + joint; }
};

/// MJCF text of the whole scene. `well_colors` paints the wells (missing:
/// grey); `home` is the arm's initial configuration (the keyframe "home").
/// Throws InputError naming the URDF when its links cannot be read.
std::string build_scene_xml(const RobotModel& robot, const BrushSpec& brush, const SceneLayout& layout,
                            const std::vector<Rgb>& well_colors, const std::vector<double>& home,
                            const SceneOptions& options = {});

}  // namespace sfrida::sim
