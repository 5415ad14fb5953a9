#pragma once
/// The painting routine as one joint trajectory: home -> strokes in plan
/// order, with a dip into the stroke's palette well every `dip_every` strokes
/// and on a color change, water + rag cleaning on a color change or every
/// `clean_every` strokes (FRIDA's defaults) -> home. What the brush does (the
/// wells, the schedule, the stroke and tool paths) is one; how the arm moves
/// is the `motion` option:
///  - Motion::joint_otg (the default): travel moves are OTG joint moves at a
///    safe height; strokes and tool actions are Cartesian paths solved by IK
///    (brush along the canvas's -z) and timed within the joint limits.
///  - Motion::cartesian_min_jerk (the twin's simple routine, `--routine twin`):
///    every move is a straight Cartesian line with minimum-jerk timing
///    (travel included, no safe height), solved by IK at every sample.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sfrida/motion/brush_path.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/motion/joint_trajectory.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"
#include "sfrida/motion/twin_trajectory.hpp"

namespace sfrida::sim {

/// Leading the brush against its drag (docs/trajectory.md, "Bristle drag"): a
/// pressed tuft dragged over the canvas trails its contact patch behind the
/// tip point, by about the horizontal reach of a bristle of length L pivoting
/// at its root with its tip pressed down by p, times the brush's measured
/// scale: trail(p) = brush.drag_trail_scale * sqrt(2 L p - p²).
/// The routine moves the tip point so that the patch, not the tip point,
/// follows the planned centreline and press profile.
struct DragLead {
  bool enabled{true};            ///< false: the tip point follows the centreline (the patch trails)
  std::optional<double> scale{}; ///< overrides the brush's drag_trail_scale (>= 0); unset: the brush's value
};

/// Trail of the contact patch behind the tip point at press `press` [m] (>= 0) [m]:
/// (lead.scale or brush.drag_trail_scale) * sqrt(2 L p - p²), p clamped to [0, L].
double bristle_trail(const BrushSpec& brush, double press, const DragLead& lead);

/// The paint piece of `stroke` led against the drag, tip points in frame C [m]
/// (z = tip height), consecutive points at most `spacing` apart: first the
/// tip moves ahead by trail(p0) at the first press depth (the patch stays at
/// the start while the bristles bend back), then the patch position s runs
/// over [0, arc length L] with the tip ahead of centreline point c(s) along
/// its tangent by min(trail(p(s)), trail(p(L)) + L - s), at the press depth
/// p(s) (a dragged patch moves towards the tip, like a trailer); the tip
/// never moves backwards. Without `lead.enabled`: the centreline at the press
/// profile (stroke_brush_path's paint piece).
std::vector<Eigen::Vector3d> drag_led_paint_points(const planner::Stroke& stroke, const BrushSpec& brush, const DragLead& lead,
                                                   double spacing);

/// How the arm moves through the routine (see the top of this file).
enum class Motion { joint_otg, cartesian_min_jerk };

/// Timing of Motion::cartesian_min_jerk (the twin's simple routine).
struct MinJerkTiming {
  double sample_period{kTwinSamplePeriod};  ///< IK sample period [s]
  double travel_speed{0.25};    ///< mean speed of moves between points [m/s] (half of it going down or up)
  double min_move_time{0.15};   ///< shortest move [s]
  double press_speed{0.05};     ///< approach height -> first press depth [m/s]
  double min_press_time{0.12};  ///< [s]
  double stroke_speed{0.04};    ///< mean brush speed along a stroke's paint piece [m/s]
  double wipe_speed{0.1};       ///< mean speed of moves inside the water or on the rag [m/s]
  double dwell{0.25};           ///< time held in a well or the water [s]
};

/// Settings of the routine (in-class defaults are the project's defaults).
struct PaintingRoutineOptions {
  Motion motion{Motion::joint_otg};  ///< how the arm moves
  int dip_every{4};                  ///< reload paint every N strokes (and on a color change)
  int clean_every{12};               ///< water + rag every N strokes (and on a color change)
  double max_brush_speed{0.05};      ///< TCP speed while pressing a stroke [m/s]
  double max_tool_speed{0.25};       ///< TCP speed of Cartesian moves out of contact [m/s]
  double joint_acceleration{20.0};   ///< every joint [rad/s²]
  double joint_jerk{500.0};          ///< every joint [rad/s³]
  double velocity_scale{0.9};        ///< fraction of the URDF joint speed limits used
  double safe_height{0.06};          ///< travel height above the highest of canvas, wells, cup rim, rag [m]
  double stroke_clearance{0.010};    ///< least tip height over the canvas during canvas-to-canvas travel [m]
  double dip_depth{0.004};           ///< tip below a well's paint surface [m]
  double water_depth{0.02};          ///< tip below the water surface [m]
  double rag_press{0.002};           ///< tip below the rag's top [m]
  double rag_wipe{0.03};             ///< wipe length along W x [m]
  double tool_approach{0.02};        ///< tip above a well's surface, the water or the rag before going in [m]
  double free_spacing{0.002};        ///< sample spacing of Cartesian paths out of contact [m]
  /// Motion::joint_otg: the paint piece's corners (the press profile's knees)
  /// are blended over this distance either side (blend_corners) [m]; 0 = none.
  double paint_blend_radius{0.0015};
  BrushPathOptions path{};           ///< stroke path heights and contact sampling
  DragLead drag{};                   ///< lead the tip against the bristles' drag
  MinJerkTiming min_jerk{};          ///< Motion::cartesian_min_jerk only
};

/// The routine and its counts.
struct PaintingRoutine {
  /// Motion::cartesian_min_jerk: one SampledPath piece per segment, at
  /// min_jerk.sample_period (sample_for_twin at that period gives back its samples).
  JointTrajectory trajectory;
  int strokes{}, dips{}, cleanings{};
  /// Per stroke: the [start, end] times [s] of its paint piece (brush on the centreline).
  std::vector<std::pair<double, double>> paint_times;
};

/// Well colors for a plan: its palette, or else its distinct stroke colors
/// in plan order; at most `wells` of them (what the twin fills its wells with).
std::vector<Rgb> plan_well_colors(const planner::Plan& plan, std::size_t wells);

/// Well index of a stroke: its palette_index, else the plan palette color
/// nearest to its color in CIELAB, modulo the scene's wells. Without a
/// palette: the nearest (CIELAB) of plan_well_colors(plan, wells), which is
/// the stroke's own color when the plan has at most `wells` colors.
int well_of_stroke(const planner::Plan& plan, const planner::Stroke& stroke, int wells);

/// Builds the routine. `robot` must have the brush attached (attach_brush);
/// `home` has robot.dof() joint values. Throws InputError (file "plan", path
/// strokes[k]) when a stroke cannot be reached by IK, and InputError naming
/// the scene for a scene without paint wells or a wrong-sized home.
PaintingRoutine build_painting_routine(const planner::Plan& plan, const RobotModel& robot, const SceneLayout& scene,
                                       const BrushSpec& brush, const JointVector& home,
                                       const PaintingRoutineOptions& options = {});

}  // namespace sfrida::sim
