#pragma once
/// The painting routine as the twin executes it: for each stroke (reload
/// every few strokes, water and rag on a colour change), a TCP path of
/// hover -> approach -> press profile along the stroke -> lift, then IK at
/// every sample. This is the twin's own routine builder; a joint trajectory
/// from the trajectory part can be executed instead (TwinTrajectory).
#include <vector>

#include "sfrida/stroke/plan.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/motion/painting_routine.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/robot/scene_layout.hpp"
#include "sfrida/motion/twin_trajectory.hpp"

namespace sfrida::sim {

/// Motion settings (FRIDA's hover 30 mm, approach 5 mm, lift 40 mm; reload every
/// 4 strokes, water + rag on a colour change or every 12: see
/// docs/trajectory.md#clearances-and-the-paint-schedule).
struct RoutineOptions {
  double sample_period{0.004};  ///< [s]
  double hover{0.03}, approach{0.005}, lift{0.04};  ///< [m]
  double stroke_speed{0.04};    ///< brush speed along a stroke [m/s]
  double travel_speed{0.25};    ///< mean speed of moves between points [m/s]
  double min_move_time{0.15};   ///< [s]
  int reload_every{4};
  int clean_every{12};
  double dip_depth{0.006};      ///< below a well's paint surface [m]
  double water_depth{0.008};    ///< below the water surface [m]
  double rag_depth{0.004};      ///< below the rag's top [m]
  double dwell{0.25};           ///< time in a well or the water [s]
  DragLead drag{};              ///< lead the tip against the bristles' drag (as the painting routine)
};

/// Well colours for a plan: its palette, or else its distinct stroke colours
/// (at most the number of wells).
std::vector<Rgb> plan_well_colors(const Plan& plan, std::size_t wells);
/// Well of stroke k: its palette_index, or the nearest well colour.
int stroke_well(const Plan& plan, const std::vector<Rgb>& wells, std::size_t k);

/// The whole routine for strokes [0, plan.strokes.size()), starting and ending
/// at `home`. Throws InputError("plan", "strokes[k]", ...) for a stroke whose
/// path the IK cannot reach.
TwinTrajectory build_routine(const Plan& plan, const RobotModel& robot, const BrushSpec& brush,
                             const SceneLayout& layout, const std::vector<double>& home,
                             const RoutineOptions& options = {});

}  // namespace sfrida::sim
