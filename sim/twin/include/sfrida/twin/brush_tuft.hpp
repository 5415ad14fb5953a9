#pragma once
/// The compliant brush of the twin: a rigid ferrule and a tuft of bristle
/// chains (capsules joined by two spring-damper hinges each), written as an
/// MJCF body that hangs on the flange (docs/twin.md, "Brush").
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sfrida/robot/brush_spec.hpp"

namespace sfrida::sim {

/// Numbers of the MuJoCo brush that the spec does not fix.
struct TuftOptions {
  double armature{4e-8};    ///< rotor-like inertia added to each bristle hinge [kg m^2]; keeps 1-2 ms steps stable
  double friction{0.35};    ///< sliding friction of a bristle on wet paint (the canvas uses it too)
  double solref_time{0.004};  ///< contact time constant [s] (>= 2 timesteps)
  double max_bend{1.4};     ///< hinge range +- [rad] per joint
};

/// Root of bristle k in the brush frame (the flange frame, z along the tool),
/// a sunflower (Vogel) pattern inside the tuft disc; size bristle_count.
std::vector<Eigen::Vector2d> bristle_roots(const BrushSpec& brush);

/// Geom name of segment s (0 at the root) of bristle k: "bristle<k>_<s>".
std::string bristle_geom_name(int k, int s);

/// MJCF text of body "brush" (ferrule + tuft), to place inside the flange
/// body. Bristle geoms: contype 1, conaffinity 0 (they touch only geoms with
/// conaffinity bit 1: canvas, wells, water, rag). The ferrule has contype 2.
std::string brush_mjcf(const BrushSpec& brush, const TuftOptions& options = {});

}  // namespace sfrida::sim
